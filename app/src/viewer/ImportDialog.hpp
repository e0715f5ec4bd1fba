#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <QDialog>

#include "bauvox/core/RenderMode.hpp"
#include "bauvox/importers/FileKind.hpp"
#include "bauvox/importers/MeasurementImport.hpp"
#include "bauvox/importers/MeshImporter.hpp"

class QCheckBox;
class QComboBox;
class QDialogButtonBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QStackedWidget;

namespace bauvox::app {

/// What the user asked to import.
struct ImportRequest {
    /// A volume file; a measurement that becomes a volume (point cloud, GPR survey or profile);
    /// a building model: the importers' uses of a file.
    using Kind = importers::FileUse;
    Kind kind = Kind::Volume;
    std::filesystem::path file;
    /// Volumes: the grid/dataset/array to read (empty: the file's first). Volumes and
    /// measurements: the new layer's name and mode.
    std::string grid;
    std::string layerName;
    RenderMode mode = RenderMode::Maximum;
    /// Measurements: how to resample or build the volume (importMeasurement; its progress is set
    /// by the import), and the .vdb file the volume is written to (scenes name files).
    importers::MeasurementImportOptions measurement;
    std::filesystem::path output;
    /// Building models: the file's up axis (nullopt: by format).
    std::optional<importers::UpAxis> upAxis;
};

/// The open-file dialog's filter: every extension the importers read, then one entry per use
/// (importers::extensionsFor).
QString importFileFilter();

/// A filter of the files that allow @p use only ("Building models (*.ifc ...);;All files (*)").
QString fileFilterFor(ImportRequest::Kind use);

/// What importing @p file does by default: the primary use of its kind (importers::surveyFile);
/// Volume for a file of no kind or one that cannot be read (the volume read then says why).
ImportRequest::Kind guessImportKind(const std::filesystem::path& file);

/// The importer options dialog: the file, whether it is a volume or a building model, and the
/// options of each (grid and layer name and mode; up axis). The work itself is done by the main
/// window in the background.
class ImportDialog : public QDialog {
    Q_OBJECT
public:
    /// @p existingNames: layer names already in the scene (the proposed name avoids them);
    /// @p outputDirectory: where a measurement's volume is written unless the user says otherwise
    /// (empty: beside the input file).
    ImportDialog(const std::vector<std::string>& existingNames, std::filesystem::path outputDirectory = {},
                 QWidget* parent = nullptr);

    /// Fills in @p file and guesses the kind and the options from it.
    void setFile(const std::filesystem::path& file);
    void setKind(ImportRequest::Kind kind);
    ImportRequest request() const;

    QLineEdit* fileEdit() const noexcept { return file_; }
    QComboBox* kindCombo() const noexcept { return kind_; }
    QComboBox* gridCombo() const noexcept { return grid_; }
    /// What the dialog says about the file (its parts, or why it cannot be read).
    QLabel* infoLabel() const noexcept { return info_; }
    QLineEdit* nameEdit() const noexcept { return name_; }
    QLineEdit* outputEdit() const noexcept { return output_; }
    QDoubleSpinBox* voxelSizeBox() const noexcept { return voxelSize_; }

private:
    void fileChanged();
    std::string uniqueName(const std::string& base) const;

    std::vector<std::string> existing_;
    std::filesystem::path outputDirectory_;
    QLineEdit* file_;
    QComboBox* kind_;
    QStackedWidget* options_;
    QComboBox* grid_;
    QLabel* gridLabel_;
    QLineEdit* name_;
    QComboBox* mode_;
    QComboBox* upAxis_;
    QLineEdit* field_;
    QLineEdit* columns_;
    QDoubleSpinBox* voxelSize_;
    QDoubleSpinBox* radius_;
    QComboBox* kernel_;
    QDoubleSpinBox* velocity_;
    QCheckBox* envelope_;
    QLineEdit* output_;
    QLabel* info_;
    QDialogButtonBox* buttons_;
};

}  // namespace bauvox::app
