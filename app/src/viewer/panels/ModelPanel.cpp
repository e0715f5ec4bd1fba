#include "viewer/panels/ModelPanel.hpp"

#include <algorithm>
#include <map>
#include <set>

#include <QComboBox>
#include <QFont>
#include <QCheckBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QPushButton>
#include <QTreeWidget>
#include <QTreeWidgetItemIterator>

#include "viewer/SceneDocument.hpp"
#include "viewer/widgets/ColourButton.hpp"
#include "viewer/widgets/NumberSlider.hpp"

namespace bauvox::app {

namespace {
/// An item's part index into the mesh, -1 for a group.
constexpr int kPartIndexRole = Qt::UserRole + 1;
/// A group's GroupLevel::Kind.
constexpr int kGroupKindRole = Qt::UserRole + 2;
}

std::vector<std::string> partPatterns(const Mesh& mesh, const std::vector<bool>& hidden,
                                            const std::vector<std::string>& previous) {
    std::vector<std::string> patterns;
    // Patterns that match nothing in this mesh stay (they are not ours to drop).
    for (const std::string& p : previous) {
        const bool matchesSome = std::any_of(mesh.parts.begin(), mesh.parts.end(), [&](const MeshPart& part) { return partMatches(part, p); });
        if (!matchesSome) patterns.push_back(p);
    }
    std::map<std::string, std::pair<std::size_t, std::size_t>> byType;  // type -> (parts, hidden parts)
    for (std::size_t i = 0; i < mesh.parts.size(); ++i) {
        if (mesh.parts[i].type.empty()) continue;
        auto& counts = byType[mesh.parts[i].type];
        ++counts.first;
        if (i < hidden.size() && hidden[i]) ++counts.second;
    }
    std::set<std::string> wholeTypes;
    for (const auto& [type, counts] : byType) {
        // A class pattern only when it hides exactly the class (no name or id elsewhere equals it).
        if (counts.first == 0 || counts.first != counts.second) continue;
        bool exact = true;
        for (std::size_t i = 0; i < mesh.parts.size() && exact; ++i) {
            if (partMatches(mesh.parts[i], type) && mesh.parts[i].type != type) exact = false;
        }
        if (exact) wholeTypes.insert(type);
    }
    for (const std::string& type : wholeTypes) patterns.push_back(type);
    for (std::size_t i = 0; i < mesh.parts.size(); ++i) {
        if (i < hidden.size() && hidden[i] && !wholeTypes.count(mesh.parts[i].type)) patterns.push_back(mesh.parts[i].id);
    }
    return patterns;
}

std::optional<ClipBox> roomClipBox(const Mesh& mesh, std::size_t part) {
    const Box3 bounds = mesh.partBounds(part);
    if (bounds.empty()) return std::nullopt;
    ClipBox box;
    box.min = bounds.min;
    box.max = bounds.max;
    box.removeInside = false;
    box.clipsModel = false;
    box.layers = {"*"};
    return box;
}

QString describePart(const MeshPart& part) {
    QStringList lines;
    const auto add = [&](const QString& label, const std::string& value) {
        if (!value.empty()) lines << label + QStringLiteral(": ") + QString::fromStdString(value);
    };
    add(ModelPanel::tr("Class"), part.type + (part.predefinedType.empty() ? std::string() : " (" + part.predefinedType + ")"));
    add(ModelPanel::tr("Name"), part.name);
    add(ModelPanel::tr("Long name"), part.longName);
    add(part.type.empty() ? ModelPanel::tr("Node") : ModelPanel::tr("GlobalId"), part.id);
    add(ModelPanel::tr("Storey"), part.storey);
    add(ModelPanel::tr("Type"), part.objectType);
    std::string materials;
    for (const std::string& m : part.materials) materials += (materials.empty() ? "" : ", ") + m;
    add(ModelPanel::tr("Materials"), materials);
    for (const auto* sets : {&part.propertySets, &part.quantitySets}) {
        for (const MeshPropertySet& set : *sets) {
            lines << QString::fromStdString(set.name);
            for (const MeshProperty& p : set.properties) {
                lines << QStringLiteral("    ") + QString::fromStdString(p.name) + QStringLiteral(" = ") + QString::fromStdString(p.value) +
                             (p.unit.empty() ? QString() : QStringLiteral(" ") + QString::fromStdString(p.unit));
            }
        }
    }
    return lines.join(QLatin1Char('\n'));
}

ModelPanel::ModelPanel(SceneDocument& document, QWidget* parent) : ScenePanel(document, ParameterGroup::Model, parent) {
    auto* form = new QFormLayout;
    content()->addLayout(form);
    file_ = new QLabel(this);
    file_->setWordWrap(true);
    file_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* load = new QPushButton(tr("Load model…"), this);
    form->addRow(tr("File"), file_);
    form->addRow(QString(), load);
    connect(load, &QPushButton::clicked, this, &ModelPanel::loadModelRequested);

    groupBy_ = new QComboBox(this);
    groupBy_->addItems({tr("spatial tree"), tr("by class")});
    form->addRow(tr("Parts"), groupBy_);
    connect(groupBy_, &QComboBox::currentIndexChanged, this, [this] { rebuildTree(); });

    tree_ = new QTreeWidget(this);
    tree_->setHeaderHidden(true);
    tree_->setMinimumHeight(220);
    tree_->setUniformRowHeights(true);
    tree_->setContextMenuPolicy(Qt::CustomContextMenu);
    tree_->setSelectionMode(QAbstractItemView::ExtendedSelection);
    content()->addWidget(tree_, 1);
    connect(tree_, &QTreeWidget::customContextMenuRequested, this, &ModelPanel::showContextMenu);
    connect(tree_, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* item) { showDetails(item); });
    connect(tree_, &QTreeWidget::itemChanged, this, [this] {
        if (!updatingTree_) commitTimer_.start();
    });
    // Checking a storey changes every part under it: one edit for all of them.
    commitTimer_.setSingleShot(true);
    commitTimer_.setInterval(0);
    connect(&commitTimer_, &QTimer::timeout, this, &ModelPanel::commitChecks);

    auto* buttons = new QHBoxLayout;
    auto* showAll = new QPushButton(tr("Show all"), this);
    buttons->addWidget(showAll);
    buttons->addStretch(1);
    content()->addLayout(buttons);
    connect(showAll, &QPushButton::clicked, this, [this] {
        editScene(tr("Show all parts"), [](Scene& s) {
            if (s.model) s.model->hiddenParts.clear();
        });
    });
    summary_ = addNote(QString());
    details_ = new QLabel(this);
    details_->setWordWrap(true);
    details_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    details_->setTextFormat(Qt::PlainText);
    content()->addWidget(details_);

    auto* material = new QGroupBox(tr("Material"), this);
    auto* materialForm = new QFormLayout(material);
    overrideColour_ = new QCheckBox(tr("one colour for the whole model"), material);
    colour_ = new ColourButton(material);
    auto* colourRow = new QHBoxLayout;
    colourRow->addWidget(overrideColour_);
    colourRow->addWidget(colour_);
    colourRow->addStretch(1);
    materialForm->addRow(tr("Colour"), colourRow);
    const QString names[4] = {tr("Ambient"), tr("Diffuse"), tr("Specular"), tr("Shininess")};
    for (int i = 0; i < 4; ++i) {
        material_[i] = new NumberSlider(material);
        const schema::NumberField* ranges[4] = {&schema::kMaterialAmbient, &schema::kMaterialDiffuse, &schema::kMaterialSpecular,
                                                &schema::kMaterialShininess};
        material_[i]->setRange(ranges[i]->min, ranges[i]->max);
        material_[i]->setDecimals(i == 3 ? 0 : 2);
        material_[i]->setSingleStep(i == 3 ? 1.0 : 0.05);
        materialForm->addRow(names[i], material_[i]);
        connect(material_[i], &NumberSlider::valueEdited, this, [this, i](double v, bool dragging) {
            editScene(
                tr("Model material"),
                [&](Scene& s) {
                    if (!s.model) return;
                    Material& m = s.model->material;
                    double* fields[4] = {&m.ambient, &m.diffuse, &m.specular, &m.shininess};
                    *fields[i] = v;
                },
                QStringLiteral("model-material-%1").arg(i), dragging);
        });
    }
    content()->addWidget(material);
    connect(overrideColour_, &QCheckBox::toggled, this, [this](bool on) {
        editScene(tr("Model colour"), [&](Scene& s) {
            if (s.model) s.model->overrideColour = on;
        });
    });
    connect(colour_, &ColourButton::colourPicked, this, [this](const QColor& c) {
        editScene(tr("Model colour"), [&](Scene& s) {
            if (!s.model) return;
            s.model->material.colour = {c.redF(), c.greenF(), c.blueF()};
            s.model->overrideColour = true;
        });
    });
}

void ModelPanel::showValues() {
    const Scene& scene = document_.scene();
    if (!scene.model) {
        file_->setText(tr("no building model"));
    } else {
        QString text = QString::fromStdString(scene.model->file.filename().string());
        if (const QString error = document_.meshError(); !error.isEmpty()) text += QStringLiteral("\n") + error;
        else if (!document_.mesh()) text += tr(" (loading…)");
        file_->setText(text);
        file_->setToolTip(QString::fromStdString(scene.model->file.string()));
    }
    if (document_.mesh().get() != shownMesh_ || groupBy_->currentIndex() != shownGrouping_) rebuildTree();
    else updateChecks();
    const Material m = scene.model ? scene.model->material : ModelSettings{}.material;
    overrideColour_->setChecked(scene.model && scene.model->overrideColour);
    colour_->setColour(QColor::fromRgbF(static_cast<float>(m.colour.r), static_cast<float>(m.colour.g), static_cast<float>(m.colour.b)));
    const double values[4] = {m.ambient, m.diffuse, m.specular, m.shininess};
    for (int i = 0; i < 4; ++i) {
        material_[i]->setValue(values[i]);
        material_[i]->setEnabled(scene.model.has_value());
    }
}

namespace {

/// One level of a part's place in the tree: the group's name and what kind of group it is.
struct GroupLevel {
    enum class Kind { Project, Site, Building, Storey, Class };
    std::string name;
    Kind kind;
};

QString describeGroupKind(GroupLevel::Kind kind) {
    switch (kind) {
    case GroupLevel::Kind::Project: return ModelPanel::tr("Project (IfcProject)");
    case GroupLevel::Kind::Site: return ModelPanel::tr("Site (IfcSite)");
    case GroupLevel::Kind::Building: return ModelPanel::tr("Building (IfcBuilding)");
    case GroupLevel::Kind::Storey: return ModelPanel::tr("Storey (IfcBuildingStorey)");
    case GroupLevel::Kind::Class: return ModelPanel::tr("IFC class");
    }
    return {};
}

/// The groups above @p part in the tree, outermost first. The spatial tree is
/// project > site > building > storey > class; levels a model does not have are left out (an OBJ
/// has no project), except the storey, so every element sits in one.
std::vector<GroupLevel> groupLevelsOf(const MeshPart& part, bool spatial) {
    std::vector<GroupLevel> levels;
    if (!spatial) {
        levels.push_back({part.type.empty() ? ModelPanel::tr("(no class)").toStdString() : part.type, GroupLevel::Kind::Class});
        return levels;
    }
    if (!part.project.empty()) levels.push_back({part.project, GroupLevel::Kind::Project});
    if (!part.site.empty()) levels.push_back({part.site, GroupLevel::Kind::Site});
    if (!part.building.empty()) levels.push_back({part.building, GroupLevel::Kind::Building});
    levels.push_back({part.storey.empty() ? ModelPanel::tr("(no storey)").toStdString() : part.storey, GroupLevel::Kind::Storey});
    if (!part.type.empty()) levels.push_back({part.type, GroupLevel::Kind::Class});
    return levels;
}

/// Appends "  [n]" (the parts under it) to every group below @p item; returns its part count.
int labelGroupCounts(QTreeWidgetItem* item) {
    if (item->data(0, kPartIndexRole).toInt() >= 0) return 1;
    int parts = 0;
    for (int c = 0; c < item->childCount(); ++c) parts += labelGroupCounts(item->child(c));
    item->setText(0, item->text(0) + QStringLiteral("  [%1]").arg(parts));
    return parts;
}

/// Calls @p f for every part item (not the groups) of @p tree.
template <typename F>
void forEachPartItem(QTreeWidget* tree, F&& f) {
    for (QTreeWidgetItemIterator it(tree); *it; ++it) {
        if ((*it)->data(0, kPartIndexRole).toInt() >= 0) f(*it, static_cast<std::size_t>((*it)->data(0, kPartIndexRole).toInt()));
    }
}

}  // namespace

void ModelPanel::rebuildTree() {
    updatingTree_ = true;
    tree_->clear();
    const auto mesh = document_.mesh();
    shownMesh_ = mesh.get();
    shownGrouping_ = groupBy_->currentIndex();
    if (mesh) {
        const bool spatial = shownGrouping_ == 0;
        // Groups by their whole path of kind:name (two storeys of one name in two buildings stay apart).
        std::map<std::vector<std::string>, QTreeWidgetItem*> groups;
        // Rooms get a group of their own, without check boxes: a group's automatic check state is
        // undefined (no box at all) once one child has none, so rooms among a storey's parts would
        // take away the storey's box.
        QTreeWidgetItem* rooms = nullptr;
        for (std::size_t i = 0; i < mesh->parts.size(); ++i) {
            const MeshPart& part = mesh->parts[i];
            QTreeWidgetItem* parent = nullptr;
            if (part.isRoom()) {
                if (!rooms) {
                    rooms = new QTreeWidgetItem(tree_);
                    rooms->setText(0, tr("Rooms"));
                    rooms->setFlags(rooms->flags() & ~Qt::ItemIsUserCheckable);  // (on by default)
                    rooms->setData(0, kPartIndexRole, -1);
                }
                parent = rooms;
            } else {
                std::vector<std::string> path;
                for (const GroupLevel& level : groupLevelsOf(part, spatial)) {
                    path.push_back(std::to_string(static_cast<int>(level.kind)) + ":" + level.name);
                    auto it = groups.find(path);
                    if (it == groups.end()) {
                        auto* group = parent ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(tree_);
                        group->setText(0, QString::fromStdString(level.name));
                        group->setToolTip(0, describeGroupKind(level.kind));
                        group->setData(0, kGroupKindRole, static_cast<int>(level.kind));
                        group->setFlags(group->flags() | Qt::ItemIsUserCheckable | Qt::ItemIsAutoTristate);
                        group->setData(0, kPartIndexRole, -1);
                        it = groups.emplace(path, group).first;
                    }
                    parent = it->second;
                }
            }
            auto* item = new QTreeWidgetItem(parent);
            QString text = QString::fromStdString(part.name.empty() ? part.id : part.name);
            if (part.isRoom() && !part.longName.empty()) text += QStringLiteral(" ") + QString::fromStdString(part.longName);
            // What the groups above do not say already.
            const std::string detail = part.isRoom() || !spatial ? part.storey : std::string();
            if (!detail.empty()) text += QStringLiteral("  (") + QString::fromStdString(detail) + QStringLiteral(")");
            item->setText(0, text);
            item->setData(0, kPartIndexRole, static_cast<int>(i));
            if (part.isRoom()) {
                // Rooms are never drawn (they would hide the layers inside); they clip and frame.
                item->setFlags(item->flags() & ~Qt::ItemIsUserCheckable);
                item->setToolTip(0, tr("%1\nA room: not drawn. Right-click to show layers only in it.").arg(QString::fromStdString(part.id)));
            } else {
                item->setToolTip(0, QString::fromStdString(part.id));
                item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
                item->setCheckState(0, Qt::Checked);
            }
        }
        for (int g = 0; g < tree_->topLevelItemCount(); ++g) labelGroupCounts(tree_->topLevelItem(g));
        // The spatial tree opens down to the storeys: project, site and building are one line each.
        if (spatial) {
            for (QTreeWidgetItemIterator it(tree_); *it; ++it) {
                QTreeWidgetItem* item = *it;
                const QVariant kind = item->data(0, kGroupKindRole);
                if (kind.isValid() && kind.toInt() < static_cast<int>(GroupLevel::Kind::Storey)) item->setExpanded(true);
            }
        }
    }
    updatingTree_ = false;
    updateChecks();
}

void ModelPanel::updateChecks() {
    const auto mesh = document_.mesh();
    const Scene& scene = document_.scene();
    std::size_t hiddenCount = 0, xrayCount = 0;
    updatingTree_ = true;
    forEachPartItem(tree_, [&](QTreeWidgetItem* item, std::size_t index) {
        const MeshPart& part = mesh->parts[index];
        if (part.isRoom()) return;
        const bool visible = !(scene.model && partMatchesAny(part, scene.model->hiddenParts));
        if (!visible) ++hiddenCount;
        const Qt::CheckState state = visible ? Qt::Checked : Qt::Unchecked;
        if (item->checkState(0) != state) item->setCheckState(0, state);
        // X-rayed parts in italics (drawn see-through, Mesh::kXrayOpacity).
        const bool xray = isXrayed(index);
        if (xray) ++xrayCount;
        if (item->font(0).italic() != xray) {
            QFont font = item->font(0);
            font.setItalic(xray);
            item->setFont(0, font);
        }
    });
    updatingTree_ = false;
    if (mesh) {
        const auto rooms = static_cast<std::size_t>(std::count_if(mesh->parts.begin(), mesh->parts.end(), [](const MeshPart& p) { return p.isRoom(); }));
        QString text = tr("%1 of %2 parts shown. Hidden parts neither draw nor end rays; they are saved as "
                          "\"hidden_parts\" (part ids, or an IFC class when a whole class is hidden).")
                           .arg(mesh->parts.size() - rooms - hiddenCount)
                           .arg(mesh->parts.size() - rooms);
        if (xrayCount > 0) text += tr(" %n part(s) x-rayed (in italics): drawn see-through; right-click for \"Solid again\".", nullptr, static_cast<int>(xrayCount));
        if (rooms > 0) text += tr(" %n room(s), not drawn: right-click one to show layers only in it.", nullptr, static_cast<int>(rooms));
        summary_->setText(text);
    } else {
        summary_->setText(QString());
    }
}

void ModelPanel::commitChecks() {
    const auto mesh = document_.mesh();
    if (!mesh || !document_.scene().model) return;
    std::vector<bool> hidden(mesh->parts.size(), false);
    forEachPartItem(tree_, [&](QTreeWidgetItem* item, std::size_t index) {
        if (!(item->flags() & Qt::ItemIsUserCheckable)) return;  // a room
        hidden[index] = item->checkState(0) != Qt::Checked;
    });
    const auto patterns = partPatterns(*mesh, hidden, document_.scene().model->hiddenParts);
    editScene(tr("Show or hide model parts"), [&](Scene& s) { s.model->hiddenParts = patterns; });
}

std::vector<std::size_t> ModelPanel::partsOf(QTreeWidgetItem* item) const {
    std::vector<std::size_t> parts;
    if (!item) return parts;
    const int index = item->data(0, kPartIndexRole).toInt();
    if (index >= 0) {
        parts.push_back(static_cast<std::size_t>(index));
    } else {
        // A group: every part below it, however deep (a building's storeys and their classes).
        for (int c = 0; c < item->childCount(); ++c) {
            for (std::size_t p : partsOf(item->child(c))) parts.push_back(p);
        }
    }
    return parts;
}

bool ModelPanel::selectPart(std::optional<std::size_t> part) {
    QTreeWidgetItem* found = nullptr;
    for (QTreeWidgetItemIterator it(tree_); part && *it && !found; ++it) {
        if ((*it)->data(0, kPartIndexRole).toInt() == static_cast<int>(*part)) found = *it;
    }
    if (!found) {
        tree_->setCurrentItem(nullptr);
        tree_->clearSelection();
        details_->clear();
        return false;
    }
    tree_->setCurrentItem(found);
    tree_->scrollToItem(found);
    return true;
}

void ModelPanel::showDetails(QTreeWidgetItem* item) {
    const auto mesh = document_.mesh();
    const auto parts = partsOf(item);
    if (!mesh || parts.size() != 1 || item->data(0, kPartIndexRole).toInt() < 0 || parts[0] >= mesh->parts.size()) {
        details_->clear();
        return;
    }
    details_->setText(describePart(mesh->parts[parts[0]]));
}

void ModelPanel::isolate(const std::vector<std::size_t>& parts) {
    const auto mesh = document_.mesh();
    if (!mesh || !document_.scene().model) return;
    std::vector<bool> hidden(mesh->parts.size(), true);
    for (std::size_t i = 0; i < mesh->parts.size(); ++i) {
        if (mesh->parts[i].isRoom()) hidden[i] = false;  // not drawn anyway; no pattern needed
    }
    for (std::size_t p : parts) {
        if (p < hidden.size()) hidden[p] = false;
    }
    const auto patterns = partPatterns(*mesh, hidden, document_.scene().model->hiddenParts);
    editScene(tr("Isolate model parts"), [&](Scene& s) { s.model->hiddenParts = patterns; });
}

bool ModelPanel::isXrayed(std::size_t part) const {
    const auto mesh = document_.mesh();
    const Scene& scene = document_.scene();
    if (!mesh || part >= mesh->parts.size() || !scene.model) return false;
    return partMatchesAny(mesh->parts[part], scene.model->xrayParts);
}

void ModelPanel::setXray(const std::vector<std::size_t>& parts, bool on) {
    const auto mesh = document_.mesh();
    if (!mesh || !document_.scene().model) return;
    std::vector<bool> xray(mesh->parts.size(), false);
    for (std::size_t i = 0; i < mesh->parts.size(); ++i) xray[i] = isXrayed(i);
    for (std::size_t p : parts) {
        if (p < xray.size() && !mesh->parts[p].isRoom()) xray[p] = on;
    }
    // The same patterns as hidden parts: a whole IFC class by its name, else the parts' ids.
    const auto patterns = partPatterns(*mesh, xray, document_.scene().model->xrayParts);
    editScene(on ? tr("X-ray model parts") : tr("Model parts solid again"), [&](Scene& s) { s.model->xrayParts = patterns; });
}

bool ModelPanel::showLayersOnlyInRoom(std::size_t part) {
    const auto mesh = document_.mesh();
    if (!mesh || part >= mesh->parts.size() || !mesh->parts[part].isRoom()) return false;
    const auto box = roomClipBox(*mesh, part);
    if (!box) return false;
    const MeshPart& room = mesh->parts[part];
    const std::string name = room.name + (room.longName.empty() ? std::string() : " " + room.longName);
    editScene(tr("Show layers only in %1").arg(QString::fromStdString(name)), [&](Scene& s) { s.clipping.box = *box; });
    return true;
}

bool ModelPanel::frameParts(const std::vector<std::size_t>& parts) {
    const auto mesh = document_.mesh();
    if (!mesh) return false;
    Box3 box;
    for (std::size_t p : parts) box.extend(mesh->partBounds(p));
    if (box.empty()) return false;
    emit frameBoxRequested(box);
    return true;
}

void ModelPanel::showContextMenu(const QPoint& position) {
    QTreeWidgetItem* item = tree_->itemAt(position);
    const auto mesh = document_.mesh();
    if (!item || !mesh) return;
    std::vector<std::size_t> parts;
    // The selection when the click is on it (several parts at once), else the clicked item.
    const auto selected = tree_->selectedItems();
    if (selected.contains(item)) {
        for (QTreeWidgetItem* s : selected) {
            for (std::size_t p : partsOf(s)) parts.push_back(p);
        }
    } else {
        parts = partsOf(item);
    }
    if (parts.empty()) return;
    QMenu menu(this);
    menu.addAction(tr("Frame"), this, [this, parts] { frameParts(parts); });
    menu.addAction(tr("Isolate (hide every other part)"), this, [this, parts] { isolate(parts); });
    const bool allXrayed = std::all_of(parts.begin(), parts.end(), [&](std::size_t p) { return isXrayed(p); });
    menu.addAction(allXrayed ? tr("Solid again (end x-ray)") : tr("X-ray (draw see-through)"), this,
                   [this, parts, allXrayed] { setXray(parts, !allXrayed); });
    if (parts.size() == 1 && parts[0] < mesh->parts.size() && mesh->parts[parts[0]].isRoom()) {
        const std::size_t room = parts[0];
        menu.addAction(tr("Show layers only in this room"), this, [this, room] { showLayersOnlyInRoom(room); });
    }
    if (document_.scene().clipping.box) {
        menu.addAction(tr("Show layers everywhere (remove the clip box)"), this, [this] {
            editScene(tr("Remove the clip box"), [](Scene& s) { s.clipping.box.reset(); });
        });
    }
    menu.exec(tree_->viewport()->mapToGlobal(position));
}

}  // namespace bauvox::app
