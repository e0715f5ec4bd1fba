#include "viewer/panels/GlobalPanels.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include "bauvox/core/Error.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "viewer/CameraNavigator.hpp"
#include "viewer/RenderView.hpp"
#include "viewer/SceneDocument.hpp"
#include "viewer/widgets/ColourButton.hpp"
#include "viewer/widgets/NumberSlider.hpp"

namespace bauvox::app {

namespace {

QColor toQColor(const glm::dvec3& c) {
    return QColor::fromRgbF(static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b));
}

}  // namespace

// ------------------------------------------------------------------ Volume Rendering

VolumeRenderingPanel::VolumeRenderingPanel(SceneDocument& document, RenderView* view, QWidget* parent)
    : ScenePanel(document, ParameterGroup::VolumeRendering, parent), view_(view) {
    auto* form = new QFormLayout;
    content()->addLayout(form);

    autoStep_ = new QCheckBox(tr("automatic (half the smallest voxel)"), this);
    step_ = new NumberSlider(this);
    step_->setRange(0.5, 200.0);
    step_->setDecimals(1);
    step_->setSingleStep(0.5);
    step_->setSuffix(tr(" mm"));
    step_->setToolTip(tr("Distance between samples along each ray, in building millimetres"));
    stepNote_ = new QLabel(this);
    form->addRow(tr("Step width"), autoStep_);
    form->addRow(QString(), step_);
    form->addRow(QString(), stepNote_);
    connect(autoStep_, &QCheckBox::toggled, this, [this](bool automatic) {
        const double chosen = step_->value() / 1000.0;
        editScene(tr("Step width"), [&](Scene& s) { s.render.stepSize = automatic ? 0.0 : chosen; });
    });
    connect(step_, &NumberSlider::valueEdited, this, [this](double mm, bool dragging) {
        editScene(tr("Step width"), [&](Scene& s) { s.render.stepSize = mm / 1000.0; }, QStringLiteral("step"), dragging);
    });

    reduced_ = new QCheckBox(tr("reduced while interacting"), this);
    reduced_->setToolTip(tr("Render at lower resolution and with fewer samples while the view or a slider is dragged"));
    reduced_->setChecked(view_ ? view_->reducedWhileInteracting() : true);
    form->addRow(tr("Quality"), reduced_);
    connect(reduced_, &QCheckBox::toggled, this, [this](bool on) {
        if (view_) view_->setReducedWhileInteracting(on);
    });

    compositing_ = new QComboBox(this);
    compositing_->addItems({tr("merge (each layer on its own, order-free)"), tr("interleaved clouds (in depth order)")});
    compositing_->setToolTip(tr("How the layers along a ray are combined; interleaved lets overlapping clouds hide each other"));
    form->addRow(tr("Compositing"), compositing_);
    connect(compositing_, &QComboBox::activated, this, [this](int i) {
        editScene(tr("Compositing"), [&](Scene& s) { s.render.compositing = i == 1 ? Compositing::Interleaved : Compositing::Merge; });
    });

    background_ = new ColourButton(this);
    form->addRow(tr("Background"), background_);
    connect(background_, &ColourButton::colourPicked, this, [this](const QColor& c) {
        editScene(tr("Background colour"), [&](Scene& s) { s.render.background = {c.redF(), c.greenF(), c.blueF()}; });
    });

    width_ = new QSpinBox(this);
    height_ = new QSpinBox(this);
    for (QSpinBox* box : {width_, height_}) {
        box->setRange(static_cast<int>(schema::kRenderWidth.min), static_cast<int>(schema::kRenderWidth.max));
        box->setKeyboardTracking(false);
        box->setSuffix(tr(" px"));
    }
    auto* size = new QHBoxLayout;
    size->addWidget(width_);
    size->addWidget(new QLabel(QStringLiteral("×"), this));
    size->addWidget(height_);
    form->addRow(tr("Image size"), size);
    connect(width_, &QSpinBox::valueChanged, this, [this](int w) { editScene(tr("Image size"), [&](Scene& s) { s.render.width = w; }); });
    connect(height_, &QSpinBox::valueChanged, this, [this](int h) { editScene(tr("Image size"), [&](Scene& s) { s.render.height = h; }); });
    addNote(tr("The image size is what `bauvox render` and File ▸ Snapshot use by default; the view itself follows "
               "the window."));
}

void VolumeRenderingPanel::showValues() {
    const Scene& scene = document_.scene();
    const bool automatic = scene.render.stepSize <= 0.0;
    autoStep_->setChecked(automatic);
    step_->setEnabled(!automatic);
    // The step the renderers use now (automatic, or widened to keep rays below the sample cap).
    double used = scene.render.stepSize;
    try {
        SceneData sceneData = document_.renderData();
        for (VolumeLayer& l : sceneData.scene.volumes) l.mode = RenderMode::Maximum;
        used = render::prepareFrame(sceneData, 16, 16).stepSize;
    } catch (const Error&) {
    }
    if (automatic) step_->setValue(used * 1000.0);
    else step_->setValue(scene.render.stepSize * 1000.0);
    stepNote_->setText(tr("in use: %1 mm").arg(used * 1000.0, 0, 'f', 1));
    background_->setColour(toQColor(scene.render.background));
    compositing_->setCurrentIndex(scene.render.compositing == Compositing::Interleaved ? 1 : 0);
    width_->setValue(scene.render.width);
    height_->setValue(scene.render.height);
    if (view_) reduced_->setChecked(view_->reducedWhileInteracting());
}

// ------------------------------------------------------------------ Light

LightPanel::LightPanel(SceneDocument& document, QWidget* parent) : ScenePanel(document, ParameterGroup::Light, parent) {
    auto* form = new QFormLayout;
    content()->addLayout(form);
    azimuth_ = new NumberSlider(this);
    azimuth_->setRange(-180.0, 180.0);
    azimuth_->setDecimals(1);
    azimuth_->setSuffix(QStringLiteral("°"));
    azimuth_->setToolTip(tr("Compass direction towards the light, counter-clockwise from +X (east)"));
    elevation_ = new NumberSlider(this);
    elevation_->setRange(-90.0, 90.0);
    elevation_->setDecimals(1);
    elevation_->setSuffix(QStringLiteral("°"));
    elevation_->setToolTip(tr("Height of the light above the horizontal plane"));
    ambient_ = new NumberSlider(this);
    diffuse_ = new NumberSlider(this);
    ambient_->setRange(schema::kLightAmbient.min, schema::kLightAmbient.max);
    diffuse_->setRange(schema::kLightDiffuse.min, schema::kLightDiffuse.max);
    for (NumberSlider* s : {ambient_, diffuse_}) {
        s->setDecimals(2);
        s->setSingleStep(0.05);
    }
    headlight_ = new QCheckBox(tr("headlight (light from the camera)"), this);
    form->addRow(tr("Azimuth"), azimuth_);
    form->addRow(tr("Elevation"), elevation_);
    form->addRow(tr("Ambient"), ambient_);
    form->addRow(tr("Diffuse"), diffuse_);
    form->addRow(QString(), headlight_);
    auto* reset = new QPushButton(tr("Reset light"), this);
    form->addRow(QString(), reset);
    addNote(tr("In the view: hold Ctrl to see the light, Ctrl + drag to turn it."));

    connect(azimuth_, &NumberSlider::valueEdited, this, [this](double, bool dragging) { editDirection(dragging); });
    connect(elevation_, &NumberSlider::valueEdited, this, [this](double, bool dragging) { editDirection(dragging); });
    connect(ambient_, &NumberSlider::valueEdited, this, [this](double v, bool dragging) {
        editScene(tr("Ambient light"), [&](Scene& s) { s.light.ambient = v; }, QStringLiteral("ambient"), dragging);
    });
    connect(diffuse_, &NumberSlider::valueEdited, this, [this](double v, bool dragging) {
        editScene(tr("Diffuse light"), [&](Scene& s) { s.light.diffuse = v; }, QStringLiteral("diffuse"), dragging);
    });
    connect(headlight_, &QCheckBox::toggled, this, [this](bool on) {
        editScene(tr("Headlight"), [&](Scene& s) { s.light.headlight = on; });
    });
    connect(reset, &QPushButton::clicked, this, [this] { editScene(tr("Reset light"), [](Scene& s) { s.light = Light{}; }); });
}

void LightPanel::editDirection(bool dragging) {
    const glm::dvec3 d = navigation::directionFromAngles(azimuth_->value(), elevation_->value());
    editScene(tr("Light direction"), [&](Scene& s) { s.light.direction = d; }, QStringLiteral("light-direction"), dragging);
}

void LightPanel::showValues() {
    const Light& light = document_.scene().light;
    double azimuth = 0.0, elevation = 0.0;
    navigation::anglesFromDirection(light.direction, azimuth, elevation);
    azimuth_->setValue(azimuth);
    elevation_->setValue(elevation);
    ambient_->setValue(light.ambient);
    diffuse_->setValue(light.diffuse);
    headlight_->setChecked(light.headlight);
    azimuth_->setEnabled(!light.headlight);
    elevation_->setEnabled(!light.headlight);
}

}  // namespace bauvox::app
