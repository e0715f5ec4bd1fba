#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <QDialog>

#include "bauvox/core/RenderMode.hpp"
#include "bauvox/importers/MeshImporter.hpp"

class QComboBox;
class QDialogButtonBox;
class QLabel;
class QLineEdit;
class QStackedWidget;

namespace bauvox::app {

/// What the user asked to import.
struct ImportRequest {
    enum class Kind { Volume, BuildingModel };
    Kind kind = Kind::Volume;
    std::filesystem::path file;
    /// Volumes: the grid/dataset/array to read (empty: the file's first), the new layer's name
    /// and mode.
    std::string grid;
    std::string layerName;
    RenderMode mode = RenderMode::Maximum;
    /// Building models: the file's up axis (nullopt: by format).
    std::optional<importers::UpAxis> upAxis;
};

/// True if @p file looks like a building model (by extension: what Assimp reads) rather than a
/// volume. Ambiguous extensions (.ply) count as models.
bool looksLikeBuildingModel(const std::filesystem::path& file);

/// The importer options dialog: the file, whether it is a volume or a building model, and the
/// options of each (grid and layer name and mode; up axis). The work itself is done by the main
/// window in the background.
class ImportDialog : public QDialog {
    Q_OBJECT
public:
    /// @p existingNames: layer names already in the scene (the proposed name avoids them).
    ImportDialog(const std::vector<std::string>& existingNames, QWidget* parent = nullptr);

    /// Fills in @p file and guesses the kind and the options from it.
    void setFile(const std::filesystem::path& file);
    void setKind(ImportRequest::Kind kind);
    ImportRequest request() const;

    QLineEdit* fileEdit() const noexcept { return file_; }
    QComboBox* kindCombo() const noexcept { return kind_; }
    QComboBox* gridCombo() const noexcept { return grid_; }
    QLineEdit* nameEdit() const noexcept { return name_; }

private:
    void fileChanged();
    std::string uniqueName(const std::string& base) const;

    std::vector<std::string> existing_;
    QLineEdit* file_;
    QComboBox* kind_;
    QStackedWidget* options_;
    QComboBox* grid_;
    QLineEdit* name_;
    QComboBox* mode_;
    QComboBox* upAxis_;
    QLabel* info_;
    QDialogButtonBox* buttons_;
};

}  // namespace bauvox::app
