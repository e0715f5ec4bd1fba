#pragma once

#include <optional>
#include <vector>

#include <QTimer>

#include "bauvox/core/Box3.hpp"
#include "bauvox/core/Scene.hpp"

#include "viewer/panels/ScenePanel.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;
class QTreeWidget;
class QTreeWidgetItem;

namespace bauvox::app {

class ColourButton;
class NumberSlider;

/// The part patterns (hidden_parts, xray_parts) that select exactly the parts of @p mesh flagged
/// in @p flagged (one flag per part): an IFC class name where every part of that class is
/// flagged, the part ids of the rest. Entries of @p previous that match no part of the mesh are
/// kept (they may name parts of another version of the model).
std::vector<std::string> partPatterns(const Mesh& mesh, const std::vector<bool>& flagged,
                                      const std::vector<std::string>& previous);

/// The clip box that shows layers only inside room @p part: the room's bounds, keeping the inside,
/// cutting every layer and not the model (the walls around the room stay). A box, so an L-shaped
/// room shows its bounding box; nullopt for a part without triangles.
std::optional<ClipBox> roomClipBox(const Mesh& mesh, std::size_t part);

/// What the model says about @p part, one "label: value" line each (class and predefined type,
/// name, long name, GlobalId, storey, object type, materials, then every property and quantity
/// set): the details shown under the tree for the selected part.
QString describePart(const MeshPart& part);

/// "Model": the building model's file and its parts in a tree — the IFC spatial structure
/// (project > site > building > storey > class) or by IFC class —
/// with a check box each: unchecking hides a part (it neither draws nor ends rays), so a storey or
/// the roof can be taken away to look inside (the cutaway of the seed's daylight example); and the
/// model's material (its shading, optionally one colour for the whole model).
class ModelPanel : public ScenePanel {
    Q_OBJECT
public:
    explicit ModelPanel(SceneDocument& document, QWidget* parent = nullptr);

    QTreeWidget* tree() const noexcept { return tree_; }
    /// 0: the spatial tree (project > site > building > storey > class), 1: by class.
    QComboBox* grouping() const noexcept { return groupBy_; }
    /// The details of the selected part (describePart).
    QLabel* details() const noexcept { return details_; }

    // What the tree's context menu does (public for tests and shortcuts); part indices into the mesh.
    /// Hides every part but @p parts (rooms stay as they are: hidden unless shown).
    void isolate(const std::vector<std::size_t>& parts);
    /// Draws @p parts see-through (x-ray, the scene's xray_parts) or solid again; rooms are skipped.
    void setXray(const std::vector<std::size_t>& parts, bool on);
    /// Whether part @p part is x-rayed by the scene's xray_parts.
    bool isXrayed(std::size_t part) const;
    /// Sets the scene's clip box to roomClipBox of @p part; false if the part is not a room or empty.
    bool showLayersOnlyInRoom(std::size_t part);
    /// Emits frameBoxRequested with the bounds of @p parts; false when they have no triangles.
    bool frameParts(const std::vector<std::size_t>& parts);
    /// Selects part @p part in the tree (scrolled to, its details shown); nullopt or an index
    /// without an item clears the selection. False when nothing was selected.
    bool selectPart(std::optional<std::size_t> part);

signals:
    /// The "Load model…" button was pressed.
    void loadModelRequested();
    /// "Frame" in the context menu: the view should show @p box.
    void frameBoxRequested(const bauvox::Box3& box);

protected:
    void showValues() override;

private:
    void rebuildTree();
    void updateChecks();
    void commitChecks();
    void showDetails(QTreeWidgetItem* item);
    void showContextMenu(const QPoint& position);
    /// The parts under @p item: itself, or a group's children.
    std::vector<std::size_t> partsOf(QTreeWidgetItem* item) const;

    QLabel* file_;
    QComboBox* groupBy_;
    QTreeWidget* tree_;
    QLabel* summary_;
    QLabel* details_;
    QCheckBox* overrideColour_;
    ColourButton* colour_;
    NumberSlider* material_[4];
    const Mesh* shownMesh_ = nullptr;
    int shownGrouping_ = -1;
    bool updatingTree_ = false;
    QTimer commitTimer_;
};

}  // namespace bauvox::app
