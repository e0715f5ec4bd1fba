#include "viewer/SceneTree.hpp"

#include <algorithm>

#include <QHeaderView>
#include <QMenu>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/Expression.hpp"
#include "viewer/SceneDocument.hpp"

namespace bauvox::app {

namespace {

constexpr int kGroupRole = Qt::UserRole + 1;
constexpr int kLayerRole = Qt::UserRole + 2;

/// The groups under each layer, in the seed's order.
constexpr ParameterGroup kLayerChildren[] = {ParameterGroup::MinMax,   ParameterGroup::Surface,   ParameterGroup::Cuts,
                                             ParameterGroup::Location, ParameterGroup::Colour,    ParameterGroup::Condition,
                                             ParameterGroup::Registration};

}  // namespace

SceneTree::SceneTree(SceneDocument& document, QWidget* parent) : QTreeWidget(parent), document_(document) {
    setHeaderHidden(true);
    setColumnCount(1);
    setUniformRowHeights(true);
    setContextMenuPolicy(Qt::CustomContextMenu);
    connect(this, &QTreeWidget::customContextMenuRequested, this, &SceneTree::showContextMenu);
    connect(this, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* item) {
        if (updating_ || !item) return;
        emit groupSelected(static_cast<ParameterGroup>(item->data(0, kGroupRole).toInt()),
                           static_cast<std::size_t>(item->data(0, kLayerRole).toULongLong()));
    });
    connect(this, &QTreeWidget::itemChanged, this, [this](QTreeWidgetItem* item) {
        if (updating_ || static_cast<ParameterGroup>(item->data(0, kGroupRole).toInt()) != ParameterGroup::Shader) return;
        const auto index = static_cast<std::size_t>(item->data(0, kLayerRole).toULongLong());
        const bool on = item->checkState(0) == Qt::Checked;
        document_.editLayer(index, on ? tr("Show layer") : tr("Hide layer"), [&](VolumeLayer& v) { v.visible = on; });
    });
    connect(&document_, &SceneDocument::sceneChanged, this, [this] { rebuild(); });
    connect(&document_, &SceneDocument::dataChanged, this, [this] { updateItems(); });
    rebuild();
}

QTreeWidgetItem* SceneTree::addGroup(QTreeWidgetItem* parent, ParameterGroup group, std::size_t layer) {
    auto* item = parent ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(this);
    item->setData(0, kGroupRole, static_cast<int>(group));
    item->setData(0, kLayerRole, static_cast<qulonglong>(layer));
    item->setText(0, groupTitle(group));
    return item;
}

void SceneTree::rebuild() {
    const Scene& scene = document_.scene();
    std::vector<std::string> names;
    for (const VolumeLayer& l : scene.volumes) names.push_back(l.name);
    if (topLevelItemCount() > 0 && names == builtLayers_ && scene.model.has_value() == builtModel_) {
        updateItems();
        return;
    }
    const auto selected = selectedGroup();
    updating_ = true;
    clear();
    addGroup(nullptr, ParameterGroup::VolumeRendering, 0);
    addGroup(nullptr, ParameterGroup::Light, 0);
    QTreeWidgetItem* model = addGroup(nullptr, ParameterGroup::Model, 0);
    addGroup(model, ParameterGroup::ModelClipping, 0);
    for (std::size_t i = 0; i < scene.volumes.size(); ++i) {
        QTreeWidgetItem* layer = addGroup(nullptr, ParameterGroup::Shader, i);
        layer->setFlags(layer->flags() | Qt::ItemIsUserCheckable);
        for (ParameterGroup g : kLayerChildren) addGroup(layer, g, i);
    }
    builtLayers_ = std::move(names);
    builtModel_ = scene.model.has_value();
    expandToDepth(0);
    updating_ = false;
    updateItems();
    // Keep the selection on the same group where it still exists (a removed layer selects the scene).
    updating_ = true;
    if (!(selected && selectGroup(selected->first, selected->second))) selectGroup(ParameterGroup::VolumeRendering);
    updating_ = false;
    if (const auto now = selectedGroup()) emit groupSelected(now->first, now->second);
}

void SceneTree::updateItems() {
    const Scene& scene = document_.scene();
    updating_ = true;
    for (int t = 0; t < topLevelItemCount(); ++t) {
        QTreeWidgetItem* item = topLevelItem(t);
        const auto group = static_cast<ParameterGroup>(item->data(0, kGroupRole).toInt());
        const auto index = static_cast<std::size_t>(item->data(0, kLayerRole).toULongLong());
        if (group == ParameterGroup::Model) {
            QString text = groupTitle(group);
            if (scene.model) text += QStringLiteral(" — ") + QString::fromStdString(scene.model->file.filename().string());
            else text += tr(" (none)");
            item->setText(0, text);
            item->setToolTip(0, document_.meshError());
        }
        if (group == ParameterGroup::Shader && index < scene.volumes.size()) {
            const VolumeLayer& layer = scene.volumes[index];
            QString text = groupTitle(group, layer.name);
            const QString error = document_.layerError(index);
            if (!error.isEmpty()) text += document_.layerBricks(index) ? tr(" (not drawn)") : tr(" (failed to load)");
            item->setText(0, text);
            item->setToolTip(0, !error.isEmpty() ? error
                                : layer.derived() ? QString::fromStdString("= " + layer.expression)
                                                  : QString::fromStdString(layer.file.string()));
            item->setCheckState(0, layer.visible ? Qt::Checked : Qt::Unchecked);
        }
    }
    updating_ = false;
}

QTreeWidgetItem* SceneTree::itemFor(ParameterGroup group, std::size_t layer) const {
    QTreeWidgetItemIterator it(const_cast<SceneTree*>(this));
    for (; *it; ++it) {
        QTreeWidgetItem* item = *it;
        if (static_cast<ParameterGroup>(item->data(0, kGroupRole).toInt()) != group) continue;
        if (isLayerGroup(group) && item->data(0, kLayerRole).toULongLong() != layer) continue;
        return item;
    }
    return nullptr;
}

bool SceneTree::selectGroup(ParameterGroup group, std::size_t layer) {
    QTreeWidgetItem* item = itemFor(group, layer);
    if (!item) return false;
    setCurrentItem(item);
    return true;
}

std::optional<std::pair<ParameterGroup, std::size_t>> SceneTree::selectedGroup() const {
    const QTreeWidgetItem* item = currentItem();
    if (!item) return std::nullopt;
    return std::make_pair(static_cast<ParameterGroup>(item->data(0, kGroupRole).toInt()),
                          static_cast<std::size_t>(item->data(0, kLayerRole).toULongLong()));
}

void SceneTree::removeLayer(std::size_t index) {
    if (index >= document_.scene().volumes.size()) return;
    const QString name = QString::fromStdString(document_.scene().volumes[index].name);
    const std::string removed = document_.scene().volumes[index].name;
    document_.edit(tr("Remove layer %1").arg(name), [&](Scene& s) {
        s.volumes.erase(s.volumes.begin() + static_cast<std::ptrdiff_t>(index));
        // Conditions on it and clips naming it would point at nothing.
        for (VolumeLayer& v : s.volumes) std::erase_if(v.conditions, [&](const LayerCondition& c) { return c.layer == removed; });
        for (ClipPlane& p : s.clipping.planes) std::erase(p.layers, removed);
        if (s.clipping.box) std::erase(s.clipping.box->layers, removed);
    });
}

void SceneTree::moveLayer(std::size_t index, int delta) {
    const auto count = document_.scene().volumes.size();
    const auto target = static_cast<std::ptrdiff_t>(index) + delta;
    if (index >= count || target < 0 || target >= static_cast<std::ptrdiff_t>(count)) return;
    document_.edit(tr("Move layer"), [&](Scene& s) { std::swap(s.volumes[index], s.volumes[static_cast<std::size_t>(target)]); });
    selectGroup(ParameterGroup::Shader, static_cast<std::size_t>(target));
}

void SceneTree::duplicateLayer(std::size_t index) {
    if (index >= document_.scene().volumes.size()) return;
    VolumeLayer copy = document_.scene().volumes[index];
    const std::string base = copy.name + " copy";
    copy.name = base;
    const auto& layers = document_.scene().volumes;
    for (int n = 2; std::any_of(layers.begin(), layers.end(), [&](const VolumeLayer& l) { return l.name == copy.name; }); ++n) {
        copy.name = base + " " + std::to_string(n);
    }
    document_.edit(tr("Duplicate layer"), [&](Scene& s) { s.volumes.insert(s.volumes.begin() + static_cast<std::ptrdiff_t>(index) + 1, copy); });
    selectGroup(ParameterGroup::Shader, index + 1);
}

void SceneTree::addDerivedLayer(std::size_t index) {
    const auto& layers = document_.scene().volumes;
    if (index >= layers.size()) return;
    const VolumeLayer& source = layers[index];
    VolumeLayer derived;
    try {
        derived.expression = expressionLayerName(source.name);
    } catch (const Error&) {
        return;  // a name with a '"' cannot be read by an expression (a rename mends it)
    }
    derived.mode = source.mode;
    derived.transferFunction = source.transferFunction;
    derived.surface = source.surface;
    derived.cuts = source.cuts;
    const std::string base = source.name + " derived";
    derived.name = base;
    for (int n = 2; std::any_of(layers.begin(), layers.end(), [&](const VolumeLayer& l) { return l.name == derived.name; }); ++n) {
        derived.name = base + " " + std::to_string(n);
    }
    document_.edit(tr("New derived layer"), [&](Scene& s) { s.volumes.insert(s.volumes.begin() + static_cast<std::ptrdiff_t>(index) + 1, derived); });
    selectGroup(ParameterGroup::Shader, index + 1);
}

void SceneTree::showContextMenu(const QPoint& pos) {
    QTreeWidgetItem* item = itemAt(pos);
    if (!item) return;
    const auto group = static_cast<ParameterGroup>(item->data(0, kGroupRole).toInt());
    if (!isLayerGroup(group)) return;
    const auto index = static_cast<std::size_t>(item->data(0, kLayerRole).toULongLong());
    QMenu menu(this);
    menu.addAction(tr("Frame this layer"), this, [this, index] { emit frameLayerRequested(index); })->setShortcut(Qt::Key_F);
    menu.addSeparator();
    menu.addAction(tr("Move up"), this, [this, index] { moveLayer(index, -1); })->setEnabled(index > 0);
    menu.addAction(tr("Move down"), this, [this, index] { moveLayer(index, +1); })
        ->setEnabled(index + 1 < document_.scene().volumes.size());
    menu.addAction(tr("Duplicate"), this, [this, index] { duplicateLayer(index); });
    menu.addAction(tr("New derived layer from this"), this, [this, index] { addDerivedLayer(index); });
    menu.addSeparator();
    menu.addAction(tr("Remove"), this, [this, index] { removeLayer(index); });
    menu.exec(viewport()->mapToGlobal(pos));
}

}  // namespace bauvox::app
