#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <QDialog>

#include "bauvox/core/Box3.hpp"
#include "bauvox/core/Mesh.hpp"
#include "bauvox/core/RenderMode.hpp"
#include "bauvox/importers/FileKind.hpp"
#include "bauvox/importers/MeasurementImport.hpp"
#include "bauvox/importers/MeshImporter.hpp"

class QCheckBox;
class QComboBox;
class QDialogButtonBox;
class QDoubleSpinBox;
class QFormLayout;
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
    /// Point clouds, sensor grids and meshes resampled onto a grid (importers::takesGridBox): the
    /// box sampled, in the data's coordinates (a room's box is in building coordinates); nullopt:
    /// the data's bounds. What `bauvox import --box` / `--room` give.
    std::optional<Box3> gridBox;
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
    /// Offers the rooms (IfcSpace parts with geometry) of @p model, the scene's building model, as
    /// grid boxes beside the data's bounds; nullptr or a model without rooms offers none.
    void setModelRooms(const Mesh* model);

    QLineEdit* fileEdit() const noexcept { return file_; }
    QComboBox* kindCombo() const noexcept { return kind_; }
    QComboBox* gridCombo() const noexcept { return grid_; }
    /// What the dialog says about the file (its parts, or why it cannot be read).
    QLabel* infoLabel() const noexcept { return info_; }
    QLineEdit* nameEdit() const noexcept { return name_; }
    QLineEdit* outputEdit() const noexcept { return output_; }
    QDoubleSpinBox* voxelSizeBox() const noexcept { return voxelSize_; }
    /// "Grid box": the data's bounds, then "room: <name>" per room of the model (setModelRooms);
    /// shown when the file is resampled onto a box and the model has rooms.
    QComboBox* gridBoxCombo() const noexcept { return gridBox_; }
    /// Whether the grid box row is offered (the file takes a box and the model has rooms).
    bool offersGridBox() const noexcept { return gridBoxOffered_; }

private:
    void fileChanged();
    std::string uniqueName(const std::string& base) const;
    /// Shows the grid box row when the file, imported as the chosen kind, takes a box.
    void updateGridBoxRow();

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
    QComboBox* gridBox_;
    /// The box of each gridBox_ entry after the first (the data's bounds).
    std::vector<Box3> roomBoxes_;
    /// The file's kind as fileChanged found it (nullptr: none or unreadable).
    const importers::FileKind* fileKind_ = nullptr;
    bool gridBoxOffered_ = false;
    QFormLayout* form_;
    QLabel* info_;
    QDialogButtonBox* buttons_;
};

}  // namespace bauvox::app
