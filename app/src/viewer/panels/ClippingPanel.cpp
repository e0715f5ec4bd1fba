#include "viewer/panels/ClippingPanel.hpp"

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSignalBlocker>

#include <glm/geometric.hpp>

#include "bauvox/render/FrameSetup.hpp"
#include "viewer/ClipPlaneTools.hpp"
#include "viewer/RenderView.hpp"
#include "viewer/SceneDocument.hpp"
#include "viewer/widgets/LayerChecklist.hpp"
#include "viewer/widgets/NumberSlider.hpp"

namespace bauvox::app {

namespace {

const glm::dvec3 kOrientations[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

}  // namespace

ClippingPanel::ClippingPanel(SceneDocument& document, RenderView* view, QWidget* parent)
    : ScenePanel(document, ParameterGroup::ModelClipping, parent), view_(view) {
    // ---------------------------------------------------------------- planes
    planes_ = new QListWidget(this);
    planes_->setMaximumHeight(80);
    content()->addWidget(new QLabel(tr("Clip planes (each removes the side its normal points to)"), this));
    content()->addWidget(planes_);
    auto* buttons = new QHBoxLayout;
    addPlane_ = new QPushButton(tr("Add a plane"), this);
    removePlane_ = new QPushButton(tr("Remove"), this);
    buttons->addWidget(addPlane_);
    buttons->addWidget(removePlane_);
    buttons->addStretch(1);
    content()->addLayout(buttons);
    connect(planes_, &QListWidget::currentRowChanged, this, [this] {
        if (!refreshing()) refresh();
    });
    connect(addPlane_, &QPushButton::clicked, this, [this] {
        if (document_.scene().clipping.planes.size() >= static_cast<std::size_t>(render::kMaxClipPlanes)) return;
        // Through the middle of the scene, removing the half towards the camera (a cutaway).
        const Camera camera = view_ ? view_->currentCamera() : document_.scene().camera.value_or(Camera{});
        const ClipPlane plane = clip_tools::facingCamera(document_.bounds(), camera);
        editScene(tr("Add a clip plane"), [&](Scene& s) { s.clipping.planes.push_back(plane); });
        planes_->setCurrentRow(static_cast<int>(document_.scene().clipping.planes.size()) - 1);
    });
    connect(removePlane_, &QPushButton::clicked, this, [this] {
        const int i = selectedPlane();
        if (i < 0) return;
        editScene(tr("Remove a clip plane"), [&](Scene& s) { s.clipping.planes.erase(s.clipping.planes.begin() + i); });
    });

    planeBox_ = new QGroupBox(tr("Plane"), this);
    auto* planeForm = new QFormLayout(planeBox_);
    planeEnabled_ = new QCheckBox(tr("on"), planeBox_);
    planeForm->addRow(tr("Active"), planeEnabled_);
    orientation_ = new QComboBox(planeBox_);
    orientation_->addItems({tr("removes +X"), tr("removes −X"), tr("removes +Y"), tr("removes −Y"), tr("removes +Z (above)"),
                            tr("removes −Z (below)"), tr("oblique")});
    planeForm->addRow(tr("Orientation"), orientation_);
    auto* normalRow = new QHBoxLayout;
    for (int a = 0; a < 3; ++a) {
        normal_[a] = new QDoubleSpinBox(planeBox_);
        normal_[a]->setRange(-1.0, 1.0);
        normal_[a]->setDecimals(3);
        normal_[a]->setSingleStep(0.05);
        normal_[a]->setKeyboardTracking(false);
        normalRow->addWidget(normal_[a]);
        connect(normal_[a], &QDoubleSpinBox::valueChanged, this, [this] {
            glm::dvec3 n{normal_[0]->value(), normal_[1]->value(), normal_[2]->value()};
            if (glm::length(n) < 1e-9) return;
            editPlane([&](ClipPlane& p) { p.normal = glm::normalize(n); }, tr("Clip plane normal"));
        });
    }
    planeForm->addRow(tr("Normal"), normalRow);
    offset_ = new NumberSlider(planeBox_);
    planeForm->addRow(tr("Position"), offset_);
    planeModel_ = new QCheckBox(tr("cuts the building model"), planeBox_);
    planeForm->addRow(QString(), planeModel_);
    planeLayers_ = new LayerChecklist(planeBox_);
    planeForm->addRow(tr("Cuts layers"), planeLayers_);
    content()->addWidget(planeBox_);
    connect(planeEnabled_, &QCheckBox::toggled, this, [this](bool on) { editPlane([&](ClipPlane& p) { p.enabled = on; }, tr("Clip plane on/off")); });
    connect(orientation_, &QComboBox::activated, this, [this](int index) {
        if (index < 0 || index >= 6) return;
        editPlane([&](ClipPlane& p) { p.normal = kOrientations[index]; }, tr("Clip plane orientation"));
    });
    connect(offset_, &NumberSlider::valueEdited, this, [this](double d, bool dragging) {
        editPlane([&](ClipPlane& p) { p = clip_tools::withOffset(p, p.normal, d); }, tr("Move the clip plane"), dragging);
    });
    connect(planeModel_, &QCheckBox::toggled, this, [this](bool on) { editPlane([&](ClipPlane& p) { p.clipsModel = on; }, tr("Clip plane cuts the model")); });
    connect(planeLayers_, &LayerChecklist::selectionEdited, this, [this](const std::vector<std::string>& names) {
        editPlane([&](ClipPlane& p) { p.layers = names; }, tr("Layers the clip plane cuts"));
    });

    // ---------------------------------------------------------------- box
    boxEnabled_ = new QCheckBox(tr("Clip box"), this);
    content()->addWidget(boxEnabled_);
    boxGroup_ = new QGroupBox(tr("Box"), this);
    auto* boxForm = new QFormLayout(boxGroup_);
    boxRemove_ = new QComboBox(boxGroup_);
    boxRemove_->addItems({tr("removes what is inside (cutaway)"), tr("keeps only what is inside")});
    boxForm->addRow(tr("Effect"), boxRemove_);
    auto* grid = new QGridLayout;
    const char* axes[3] = {"x", "y", "z"};
    for (int i = 0; i < 6; ++i) {
        boxBounds_[i] = new NumberSlider(boxGroup_);
        grid->addWidget(new QLabel(QStringLiteral("%1 %2").arg(i < 3 ? tr("min") : tr("max")).arg(QString::fromLatin1(axes[i % 3])), boxGroup_), i, 0);
        grid->addWidget(boxBounds_[i], i, 1);
        connect(boxBounds_[i], &NumberSlider::valueEdited, this, [this, i](double v, bool dragging) {
            editBox(
                [&](ClipBox& b) {
                    const int a = i % 3;
                    if (i < 3) b.min[a] = std::min(v, b.max[a]);
                    else b.max[a] = std::max(v, b.min[a]);
                },
                tr("Move the clip box"), dragging);
        });
    }
    boxForm->addRow(grid);
    boxModel_ = new QCheckBox(tr("cuts the building model"), boxGroup_);
    boxForm->addRow(QString(), boxModel_);
    boxLayers_ = new LayerChecklist(boxGroup_);
    boxForm->addRow(tr("Cuts layers"), boxLayers_);
    content()->addWidget(boxGroup_);
    connect(boxEnabled_, &QCheckBox::toggled, this, [this](bool on) {
        const Box3 bounds = document_.bounds();
        editScene(tr("Clip box on/off"), [&](Scene& s) {
            if (!s.clipping.box) {
                // A first box takes out the upper corner of the scene nearest +X, +Y.
                ClipBox box;
                box.min = bounds.empty() ? glm::dvec3(0.0) : bounds.center();
                box.max = bounds.empty() ? glm::dvec3(1.0) : bounds.max + 0.01 * bounds.size();
                s.clipping.box = box;
            }
            s.clipping.box->enabled = on;
        });
    });
    connect(boxRemove_, &QComboBox::activated, this, [this](int i) { editBox([&](ClipBox& b) { b.removeInside = i == 0; }, tr("Clip box effect")); });
    connect(boxModel_, &QCheckBox::toggled, this, [this](bool on) { editBox([&](ClipBox& b) { b.clipsModel = on; }, tr("Clip box cuts the model")); });
    connect(boxLayers_, &LayerChecklist::selectionEdited, this, [this](const std::vector<std::string>& names) {
        editBox([&](ClipBox& b) { b.layers = names; }, tr("Layers the clip box cuts"));
    });

    addNote(tr("In the view: Shift + drag turns the first plane, Shift + middle drag slides it, Shift + X, Y or Z "
               "aligns it with an axis (again: the other side), Shift + R puts it back through the middle facing you. "
               "Hiding parts in the Model group is another way to look inside."));
}

int ClippingPanel::selectedPlane() const {
    const int row = planes_->currentRow();
    const int count = static_cast<int>(document_.scene().clipping.planes.size());
    return row >= 0 && row < count ? row : (count > 0 ? 0 : -1);
}

std::vector<std::string> ClippingPanel::layerNames() const {
    std::vector<std::string> names;
    for (const VolumeLayer& l : document_.scene().volumes) names.push_back(l.name);
    return names;
}

void ClippingPanel::editPlane(const std::function<void(ClipPlane&)>& change, const QString& text, bool dragging) {
    const int i = selectedPlane();
    if (i < 0) return;
    editScene(text, [&](Scene& s) { change(s.clipping.planes[static_cast<std::size_t>(i)]); }, QStringLiteral("clip-plane-%1").arg(i), dragging);
}

void ClippingPanel::editBox(const std::function<void(ClipBox&)>& change, const QString& text, bool dragging) {
    editScene(
        text,
        [&](Scene& s) {
            if (s.clipping.box) change(*s.clipping.box);
        },
        QStringLiteral("clip-box"), dragging);
}

void ClippingPanel::showValues() {
    const Clipping& clipping = document_.scene().clipping;
    const Box3 bounds = document_.bounds();
    const int selected = selectedPlane();
    {
        const QSignalBlocker block(planes_);
        planes_->clear();
        for (std::size_t i = 0; i < clipping.planes.size(); ++i) {
            const ClipPlane& p = clipping.planes[i];
            planes_->addItem(tr("Plane %1%2").arg(i + 1).arg(p.enabled ? QString() : tr(" (off)")));
        }
        if (selected >= 0) planes_->setCurrentRow(selected);
    }
    addPlane_->setEnabled(clipping.planes.size() < static_cast<std::size_t>(render::kMaxClipPlanes));
    removePlane_->setEnabled(selected >= 0);
    planeBox_->setVisible(selected >= 0);
    if (selected >= 0) {
        const ClipPlane& p = clipping.planes[static_cast<std::size_t>(selected)];
        const glm::dvec3 n = glm::normalize(p.normal);
        planeEnabled_->setChecked(p.enabled);
        int orientation = 6;
        for (int k = 0; k < 6; ++k) {
            if (glm::dot(n, kOrientations[k]) > 0.9999) orientation = k;
        }
        orientation_->setCurrentIndex(orientation);
        for (int a = 0; a < 3; ++a) {
            const QSignalBlocker block(normal_[a]);
            normal_[a]->setValue(n[a]);
        }
        auto [lo, hi] = clip_tools::offsetRange(n, bounds);
        const double d = clip_tools::offset(p);
        offset_->setSpan(std::min(lo, d), std::max(hi, d), QStringLiteral(" m"));
        offset_->setValue(d);
        planeModel_->setChecked(p.clipsModel);
        planeLayers_->setLayers(layerNames(), p.layers);
    }
    boxEnabled_->setChecked(clipping.box && clipping.box->enabled);
    boxGroup_->setVisible(clipping.box && clipping.box->enabled);
    if (clipping.box) {
        const ClipBox& b = *clipping.box;
        for (int i = 0; i < 6; ++i) {
            const int a = i % 3;
            const double v = i < 3 ? b.min[a] : b.max[a];
            const double lo = bounds.empty() ? v - 1.0 : bounds.min[a] - 0.05 * bounds.size()[a];
            const double hi = bounds.empty() ? v + 1.0 : bounds.max[a] + 0.05 * bounds.size()[a];
            boxBounds_[i]->setSpan(std::min(lo, v), std::max(hi, v), QStringLiteral(" m"));
            boxBounds_[i]->setValue(v);
        }
        boxRemove_->setCurrentIndex(b.removeInside ? 0 : 1);
        boxModel_->setChecked(b.clipsModel);
        boxLayers_->setLayers(layerNames(), b.layers);
    }
}

}  // namespace bauvox::app
