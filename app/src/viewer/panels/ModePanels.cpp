#include "viewer/panels/ModePanels.hpp"

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include "viewer/SceneDocument.hpp"
#include "viewer/panels/LayerPanels.hpp"
#include "viewer/widgets/ContourEditor.hpp"
#include "viewer/widgets/NumberSlider.hpp"
#include "viewer/widgets/SurfaceEditor.hpp"

namespace bauvox::app {

namespace {

const char* const kAxisNames[3] = {"X", "Y", "Z"};

/// Shows layer @p index's contours in @p editor, with the scene's layers to choose the source from.
void showContours(ContourEditor* editor, const SceneDocument& document, std::size_t index) {
    const auto& volumes = document.scene().volumes;
    std::vector<std::string> names;
    for (const VolumeLayer& v : volumes) names.push_back(v.name);
    editor->setContours(volumes[index].contours, volumes[index].name, names, [&document](const std::string& name) {
        const auto& layers = document.scene().volumes;
        for (std::size_t i = 0; i < layers.size(); ++i) {
            if (layers[i].name == name) return document.layerValueRange(i);
        }
        return std::array<double, 2>{0.0, 1.0};
    });
}

}  // namespace

// ------------------------------------------------------------------ Surface

SurfacePanel::SurfacePanel(SceneDocument& document, QWidget* parent) : ScenePanel(document, ParameterGroup::Surface, parent) {
    note_ = addNote(QString());
    switchMode_ = new QPushButton(tr("Switch to the boundary mode"), this);
    content()->addWidget(switchMode_);
    connect(switchMode_, &QPushButton::clicked, this,
            [this] { editLayer(tr("Render mode"), [](VolumeLayer& v) { v.mode = RenderMode::Boundary; }); });
    surface_ = new SurfaceEditor(tr("Surface"), kAutomaticSurfaceFraction, true, this);
    opaque_ = new SurfaceEditor(tr("Opaque surface"), kAutomaticOpaqueSurfaceFraction, false, this);
    content()->addWidget(surface_);
    content()->addWidget(opaque_);
    connect(surface_, &SurfaceEditor::edited, this, [this](const SurfaceSettings& s, bool dragging) {
        editLayer(tr("Surface"), [&](VolumeLayer& v) { v.surface = s; }, QStringLiteral("surface"), dragging);
    });
    connect(opaque_, &SurfaceEditor::edited, this, [this](const SurfaceSettings& s, bool dragging) {
        editLayer(tr("Opaque surface"), [&](VolumeLayer& v) { v.opaqueSurface = s; }, QStringLiteral("opaque-surface"), dragging);
    });
    auto* form = new QFormLayout;
    maxHits_ = new QSpinBox(this);
    maxHits_->setRange(static_cast<int>(schema::kMaxHits.min), static_cast<int>(schema::kMaxHits.max));
    maxHits_->setKeyboardTracking(false);
    maxHitsLabel_ = new QLabel(tr("Most surfaces per ray"), this);
    form->addRow(maxHitsLabel_, maxHits_);
    content()->addLayout(form);
    connect(maxHits_, &QSpinBox::valueChanged, this,
            [this](int n) { editLayer(tr("Most surfaces per ray"), [&](VolumeLayer& v) { v.maxHits = n; }); });
    contours_ = new ContourEditor(this);
    content()->addWidget(contours_);
    connect(contours_, &ContourEditor::edited, this, [this](const std::optional<ContourSettings>& c) {
        editLayer(tr("Contours"), [&](VolumeLayer& v) { v.contours = c; });
    });
}

void SurfacePanel::showValues() {
    const VolumeLayer* l = layer();
    setEnabled(l != nullptr);
    if (!l) return;
    const auto range = document_.layerValueRange(layerIndex());
    const auto thresholds = resolveSurfaceThresholds(*l, range);
    const auto grid = document_.layerGrid(layerIndex());
    const std::string unit = grid ? grid->unit : std::string();
    const RenderModeTraits& mode = traits(l->mode);
    const bool boundary = mode.uses(kSettingSurfaceThreshold);
    const bool transparent = mode.uses(kSettingSurfaceOpacity);
    surface_->setSurface(l->surface, range, unit, thresholds[0]);
    opaque_->setSurface(l->opaqueSurface, range, unit, thresholds[1]);
    surface_->setTitle(mode.uses(kSettingOpaqueSurface) ? tr("Transparent surface") : tr("Surface"));
    surface_->setOpacityShown(transparent);
    opaque_->setVisible(mode.uses(kSettingOpaqueSurface));
    maxHits_->setValue(l->maxHits);
    maxHits_->setVisible(mode.uses(kSettingMaxHits));
    maxHitsLabel_->setVisible(mode.uses(kSettingMaxHits));
    showContours(contours_, document_, layerIndex());
    contours_->setVisible(boundary);
    if (boundary) {
        note_->setText(tr("Where the value crosses the threshold, the surface is lit with this material."));
    } else if (mode.uses(kSettingSurfaceMaterial)) {
        note_->setText(tr("The %1 mode lights its samples with this material (ambient, diffuse, specular).").arg(renderModeLabel(l->mode)));
    } else {
        note_->setText(tr("Surfaces are drawn by the boundary modes; this layer is shown as %1.").arg(renderModeLabel(l->mode)));
    }
    switchMode_->setVisible(!mode.uses(kSettingSurfaceMaterial));
}

// ------------------------------------------------------------------ Cuts

CutsPanel::CutsPanel(SceneDocument& document, QWidget* parent) : ScenePanel(document, ParameterGroup::Cuts, parent) {
    note_ = addNote(QString());
    switchMode_ = new QPushButton(tr("Switch to the cross-section mode"), this);
    content()->addWidget(switchMode_);
    connect(switchMode_, &QPushButton::clicked, this,
            [this] { editLayer(tr("Render mode"), [](VolumeLayer& v) { v.mode = RenderMode::CrossSection; }); });
    auto* grid = new QGridLayout;
    content()->addLayout(grid);
    for (int a = 0; a < 3; ++a) {
        enabled_[a] = new QCheckBox(tr("%1 cut").arg(QString::fromLatin1(kAxisNames[a])), this);
        position_[a] = new NumberSlider(this);
        grid->addWidget(enabled_[a], a, 0);
        grid->addWidget(position_[a], a, 1);
        connect(enabled_[a], &QCheckBox::toggled, this, [this, a](bool on) {
            editLayer(tr("Cut plane"), [&](VolumeLayer& v) { v.cuts[static_cast<std::size_t>(a)].enabled = on; });
        });
        connect(position_[a], &NumberSlider::valueEdited, this, [this, a](double x, bool dragging) {
            editLayer(
                tr("Move the cut"),
                [&](VolumeLayer& v) {
                    v.cuts[static_cast<std::size_t>(a)].position = x;
                    v.cuts[static_cast<std::size_t>(a)].enabled = true;
                },
                QStringLiteral("cut-%1").arg(a), dragging);
        });
    }
    addNote(tr("Positions are in the volume's own frame (metres), as in the scene file. The nearest enabled cut "
               "along each ray shows the colour of the value there."));
    contours_ = new ContourEditor(this);
    content()->addWidget(contours_);
    connect(contours_, &ContourEditor::edited, this, [this](const std::optional<ContourSettings>& c) {
        editLayer(tr("Contours"), [&](VolumeLayer& v) { v.contours = c; });
    });
}

void CutsPanel::showValues() {
    const VolumeLayer* l = layer();
    setEnabled(l != nullptr);
    if (!l) return;
    const auto grid = document_.layerGrid(layerIndex());
    const auto resolved = document_.resolvedLayer(layerIndex());
    const Box3 bounds = grid ? grid->localBounds : Box3{};
    for (int a = 0; a < 3; ++a) {
        const CutPlane& cut = l->cuts[static_cast<std::size_t>(a)];
        const double lo = bounds.empty() ? 0.0 : bounds.min[a], hi = bounds.empty() ? 1.0 : bounds.max[a];
        const double shown = resolved ? resolved->cutPosition[a] : cut.position.value_or(0.5 * (lo + hi));
        position_[a]->setSpan(std::min(lo, shown), std::max(hi > lo ? hi : lo + 1.0, shown), QStringLiteral(" m"));
        position_[a]->setValue(shown);
        enabled_[a]->setChecked(cut.enabled);
    }
    const bool crossSection = traits(l->mode).uses(kSettingCuts);
    QString note = crossSection ? tr("Each enabled cut plane shows the layer's colours where it crosses the volume.")
                                : tr("Cut planes are drawn by the cross-section mode; this layer is shown as %1.").arg(renderModeLabel(l->mode));
    if (crossSection && resolved && resolved->automaticCutAxis) {
        note += tr(" No cut is enabled: the layer is cut through its middle across its thinnest axis (%1).")
                    .arg(QString::fromLatin1(kAxisNames[*resolved->automaticCutAxis]));
    }
    note_->setText(note);
    switchMode_->setVisible(!crossSection);
    showContours(contours_, document_, layerIndex());
    contours_->setVisible(crossSection);
}

// ------------------------------------------------------------------ Min Max

MinMaxPanel::MinMaxPanel(SceneDocument& document, QWidget* parent) : ScenePanel(document, ParameterGroup::MinMax, parent) {
    enabled_ = new QCheckBox(tr("draw only the part inside a box"), this);
    content()->addWidget(enabled_);
    auto* grid = new QGridLayout;
    content()->addLayout(grid);
    for (int i = 0; i < 6; ++i) {
        const int axis = i % 3;
        bounds_[i] = new NumberSlider(this);
        grid->addWidget(new QLabel(QStringLiteral("%1 %2").arg(i < 3 ? tr("min") : tr("max")).arg(QString::fromLatin1(kAxisNames[axis])), this),
                        i, 0);
        grid->addWidget(bounds_[i], i, 1);
        connect(bounds_[i], &NumberSlider::valueEdited, this, [this, i](double, bool dragging) { commit(i, dragging); });
    }
    connect(enabled_, &QCheckBox::toggled, this, [this](bool on) {
        const auto shape = document_.layerGrid(layerIndex());
        editLayer(tr("Subset box"), [&](VolumeLayer& v) {
            if (!on) {
                v.subset.reset();
            } else if (shape) {
                v.subset = SubsetBox{shape->localBounds.min, shape->localBounds.max};
            }
        });
    });
    addNote(tr("The box is in the volume's own frame (metres), as in the scene file."));
}

void MinMaxPanel::commit(int changed, bool dragging) {
    if (refreshing() || !layer() || !layer()->subset) return;
    SubsetBox box = *layer()->subset;
    for (int a = 0; a < 3; ++a) {
        box.min[a] = bounds_[a]->value();
        box.max[a] = bounds_[3 + a]->value();
    }
    // Keep min <= max: the edited side stops at the other.
    const int a = changed % 3;
    if (box.min[a] > box.max[a]) {
        if (changed < 3) box.min[a] = box.max[a];
        else box.max[a] = box.min[a];
    }
    editLayer(tr("Subset box"), [&](VolumeLayer& v) { v.subset = box; }, QStringLiteral("subset"), dragging);
}

void MinMaxPanel::showValues() {
    const VolumeLayer* l = layer();
    setEnabled(l != nullptr);
    if (!l) return;
    const auto grid = document_.layerGrid(layerIndex());
    const Box3 bounds = grid ? grid->localBounds : Box3{};
    enabled_->setChecked(l->subset.has_value());
    enabled_->setEnabled(grid.has_value());
    for (int i = 0; i < 6; ++i) {
        const int a = i % 3;
        const double lo = bounds.empty() ? 0.0 : bounds.min[a], hi = bounds.empty() ? 1.0 : bounds.max[a];
        const double shown = l->subset ? (i < 3 ? l->subset->min[a] : l->subset->max[a]) : (i < 3 ? lo : hi);
        bounds_[i]->setSpan(std::min(lo, shown), std::max(hi > lo ? hi : lo + 1.0, shown), QStringLiteral(" m"));
        bounds_[i]->setValue(shown);
        bounds_[i]->setEnabled(l->subset.has_value());
    }
}

// ------------------------------------------------------------------ Condition

ConditionPanel::ConditionPanel(SceneDocument& document, QWidget* parent) : ScenePanel(document, ParameterGroup::Condition, parent) {
    addNote(tr("The layer is shown only where every condition holds: the other layer's value, sampled at the same "
               "building point, lies in the range (that layer's units)."));
    rowsLayout_ = new QVBoxLayout;
    content()->addLayout(rowsLayout_);
    add_ = new QPushButton(tr("Add a condition"), this);
    content()->addWidget(add_);
    summary_ = addNote(QString());
    connect(add_, &QPushButton::clicked, this, [this] {
        const auto others = otherLayers();
        if (others.empty()) return;
        // Start with the other layer's whole range, so adding changes nothing until narrowed.
        LayerCondition c;
        c.layer = others.front();
        const auto& layers = document_.scene().volumes;
        for (std::size_t i = 0; i < layers.size(); ++i) {
            if (layers[i].name == c.layer) {
                const auto range = document_.layerValueRange(i);
                c.min = range[0];
                c.max = range[1];
            }
        }
        editLayer(tr("Add a condition"), [&](VolumeLayer& v) { v.conditions.push_back(c); });
    });
}

std::vector<std::string> ConditionPanel::otherLayers() const {
    std::vector<std::string> names;
    const VolumeLayer* l = layer();
    for (const VolumeLayer& other : document_.scene().volumes) {
        if (!l || other.name != l->name) names.push_back(other.name);
    }
    return names;
}

void ConditionPanel::editCondition(std::size_t index, const std::function<void(LayerCondition&)>& change, bool dragging) {
    editLayer(
        tr("Condition"),
        [&](VolumeLayer& v) {
            if (index < v.conditions.size()) change(v.conditions[index]);
        },
        QStringLiteral("condition-%1").arg(index), dragging);
}

void ConditionPanel::rebuildRows() {
    for (Row& r : rows_) delete r.box;
    rows_.clear();
    const VolumeLayer* l = layer();
    const auto others = otherLayers();
    for (std::size_t i = 0; l && i < l->conditions.size(); ++i) {
        Row r;
        r.box = new QGroupBox(tr("Condition %1").arg(i + 1), this);
        auto* form = new QFormLayout(r.box);
        r.layer = new QComboBox(r.box);
        for (const std::string& name : others) r.layer->addItem(QString::fromStdString(name));
        r.min = new NumberSlider(r.box);
        r.max = new NumberSlider(r.box);
        r.outside = new QComboBox(r.box);
        r.outside->addItems({tr("hide"), tr("show")});
        auto* remove = new QPushButton(tr("Remove"), r.box);
        form->addRow(tr("Layer"), r.layer);
        form->addRow(tr("from"), r.min);
        form->addRow(tr("to"), r.max);
        form->addRow(tr("Outside its box / no data"), r.outside);
        form->addRow(QString(), remove);
        rowsLayout_->addWidget(r.box);
        connect(r.layer, &QComboBox::activated, this, [this, i, combo = r.layer](int) {
            const std::string name = combo->currentText().toStdString();
            // A new source layer starts with its whole range.
            std::array<double, 2> range{0.0, 1.0};
            const auto& layers = document_.scene().volumes;
            for (std::size_t k = 0; k < layers.size(); ++k) {
                if (layers[k].name == name) range = document_.layerValueRange(k);
            }
            editCondition(i, [&](LayerCondition& c) {
                c.layer = name;
                c.min = range[0];
                c.max = range[1];
            }, false);
        });
        connect(r.min, &NumberSlider::valueEdited, this, [this, i](double v, bool dragging) {
            editCondition(i, [&](LayerCondition& c) { c.min = std::min(v, c.max); }, dragging);
        });
        connect(r.max, &NumberSlider::valueEdited, this, [this, i](double v, bool dragging) {
            editCondition(i, [&](LayerCondition& c) { c.max = std::max(v, c.min); }, dragging);
        });
        connect(r.outside, &QComboBox::activated, this, [this, i](int index) {
            editCondition(i, [&](LayerCondition& c) { c.passOutside = index == 1; }, false);
        });
        connect(remove, &QPushButton::clicked, this, [this, i] {
            editLayer(tr("Remove a condition"), [&](VolumeLayer& v) {
                if (i < v.conditions.size()) v.conditions.erase(v.conditions.begin() + static_cast<std::ptrdiff_t>(i));
            });
        });
        rows_.push_back(r);
    }
    builtLayer_ = layerIndex();
    builtCount_ = l ? l->conditions.size() : 0;
    builtNames_ = others;
}

void ConditionPanel::showValues() {
    const VolumeLayer* l = layer();
    setEnabled(l != nullptr);
    if (!l) return;
    if (builtLayer_ != layerIndex() || builtCount_ != l->conditions.size() || builtNames_ != otherLayers()) rebuildRows();
    const auto& layers = document_.scene().volumes;
    for (std::size_t i = 0; i < rows_.size() && i < l->conditions.size(); ++i) {
        const LayerCondition& c = l->conditions[i];
        Row& r = rows_[i];
        const int at = r.layer->findText(QString::fromStdString(c.layer));
        if (at < 0) {
            // Names a layer that is not in the scene: show it, so the user sees why nothing is drawn.
            r.layer->addItem(QString::fromStdString(c.layer) + tr(" (missing)"));
            r.layer->setCurrentIndex(r.layer->count() - 1);
        } else {
            r.layer->setCurrentIndex(at);
        }
        std::array<double, 2> range{std::min(c.min, 0.0), std::max(c.max, 1.0)};
        std::optional<LayerGridInfo> source;
        for (std::size_t k = 0; k < layers.size(); ++k) {
            if (layers[k].name != c.layer) continue;
            source = document_.layerGrid(k);
            range = document_.layerValueRange(k);
            if (source) {
                const ValueRange dr = document_.layerDataRange(k);
                if (dr.valid()) range = {std::min(range[0], dr.min), std::max(range[1], dr.max)};
            }
        }
        const double lo = std::min({range[0], c.min}), hi = std::max({range[1], c.max, lo + 1e-9});
        for (NumberSlider* s : {r.min, r.max}) s->setSpan(lo, hi, unitSuffix(source ? source->unit : std::string()));
        r.min->setValue(c.min);
        r.max->setValue(c.max);
        r.outside->setCurrentIndex(c.passOutside ? 1 : 0);
    }
    add_->setEnabled(!otherLayers().empty());
    summary_->setText(otherLayers().empty() ? tr("Conditions need a second layer in the scene.")
                      : l->conditions.empty() ? tr("No condition: the layer is shown everywhere.")
                      : l->conditions.size() == 1 ? tr("One condition.")
                                                  : tr("%1 conditions, all must hold.").arg(l->conditions.size()));
}

}  // namespace bauvox::app
