#pragma once

#include <cstddef>
#include <optional>

#include <QTreeWidget>

#include "viewer/ParameterGroup.hpp"

namespace bauvox::app {

class SceneDocument;

/// The tree at the top of the control area: the scene's global groups, the building model, and
/// each volume layer ("Shader × name", checkable to show or hide it) with its parameter groups,
/// working like a folder tree. Selecting an item announces its group; the panel below follows.
/// The context menu of a layer moves, duplicates or removes it.
class SceneTree : public QTreeWidget {
    Q_OBJECT
public:
    explicit SceneTree(SceneDocument& document, QWidget* parent = nullptr);

    /// Selects the item of @p group (of layer @p layer for layer groups); false if there is none.
    bool selectGroup(ParameterGroup group, std::size_t layer = 0);
    /// The selected group and layer.
    std::optional<std::pair<ParameterGroup, std::size_t>> selectedGroup() const;
    /// The item of @p group / @p layer, or null.
    QTreeWidgetItem* itemFor(ParameterGroup group, std::size_t layer = 0) const;

    /// Removes / moves / duplicates layer @p index as one undo step each.
    void removeLayer(std::size_t index);
    void moveLayer(std::size_t index, int delta);
    void duplicateLayer(std::size_t index);
    /// Adds a derived layer after layer @p index whose expression is that layer ("speed derived" =
    /// speed), shown like it, and selects its Shader panel, where the expression is edited.
    void addDerivedLayer(std::size_t index);

signals:
    void groupSelected(ParameterGroup group, std::size_t layer);
    /// "Frame this layer" was chosen in layer @p index's context menu.
    void frameLayerRequested(std::size_t index);

private:
    void rebuild();
    void updateItems();
    QTreeWidgetItem* addGroup(QTreeWidgetItem* parent, ParameterGroup group, std::size_t layer);
    void showContextMenu(const QPoint& pos);

    SceneDocument& document_;
    bool updating_ = false;
    /// What the tree was built for: layer names and whether there is a model.
    std::vector<std::string> builtLayers_;
    bool builtModel_ = false;
};

}  // namespace bauvox::app
