#include "viewer/widgets/SurfaceEditor.hpp"

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QFormLayout>
#include <QLabel>

#include "viewer/widgets/ColourButton.hpp"
#include "viewer/widgets/NumberSlider.hpp"

namespace bauvox::app {

SurfaceEditor::SurfaceEditor(const QString& title, double automaticFraction, bool withOpacity, QWidget* parent)
    : QGroupBox(title, parent) {
    auto* form = new QFormLayout(this);
    automatic_ = new QCheckBox(tr("automatic (%1% of the value range)").arg(automaticFraction * 100.0, 0, 'f', 0), this);
    threshold_ = new NumberSlider(this);
    form->addRow(tr("Threshold"), automatic_);
    form->addRow(QString(), threshold_);
    colour_ = new ColourButton(this);
    form->addRow(tr("Colour"), colour_);
    opacity_ = new NumberSlider(this);
    auto* opacityLabel = new QLabel(tr("Opacity"), this);
    opacityLabel_ = opacityLabel;
    form->addRow(opacityLabel, opacity_);
    ambient_ = new NumberSlider(this);
    diffuse_ = new NumberSlider(this);
    specular_ = new NumberSlider(this);
    opacity_->setRange(schema::kMaterialOpacity.min, schema::kMaterialOpacity.max);
    ambient_->setRange(schema::kMaterialAmbient.min, schema::kMaterialAmbient.max);
    diffuse_->setRange(schema::kMaterialDiffuse.min, schema::kMaterialDiffuse.max);
    specular_->setRange(schema::kMaterialSpecular.min, schema::kMaterialSpecular.max);
    for (NumberSlider* s : {opacity_, ambient_, diffuse_, specular_}) {
        s->setDecimals(2);
        s->setSingleStep(0.05);
    }
    shininess_ = new NumberSlider(this);
    shininess_->setRange(schema::kMaterialShininess.min, schema::kMaterialShininess.max);
    shininess_->setDecimals(0);
    shininess_->setSingleStep(1.0);
    form->addRow(tr("Ambient"), ambient_);
    form->addRow(tr("Diffuse"), diffuse_);
    form->addRow(tr("Specular"), specular_);
    form->addRow(tr("Shininess"), shininess_);
    setOpacityShown(withOpacity);

    connect(automatic_, &QCheckBox::toggled, this, [this](bool automatic) {
        if (updating_) return;
        surface_.threshold = automatic ? std::optional<double>() : std::optional<double>(threshold_->value());
        threshold_->setEnabled(!automatic);
        emit edited(surface_, false);
    });
    connect(threshold_, &NumberSlider::valueEdited, this, [this](double v, bool dragging) {
        if (updating_) return;
        surface_.threshold = v;
        emitEdit(dragging);
    });
    connect(colour_, &ColourButton::colourPicked, this, [this](const QColor& c) {
        surface_.material.colour = {c.redF(), c.greenF(), c.blueF()};
        emitEdit(false);
    });
    const auto bind = [this](NumberSlider* s, double Material::*field) {
        connect(s, &NumberSlider::valueEdited, this, [this, field](double v, bool dragging) {
            if (updating_) return;
            surface_.material.*field = v;
            emitEdit(dragging);
        });
    };
    bind(opacity_, &Material::opacity);
    bind(ambient_, &Material::ambient);
    bind(diffuse_, &Material::diffuse);
    bind(specular_, &Material::specular);
    bind(shininess_, &Material::shininess);
}

void SurfaceEditor::setOpacityShown(bool shown) {
    opacity_->setVisible(shown);
    opacityLabel_->setVisible(shown);
}

void SurfaceEditor::emitEdit(bool dragging) {
    if (!updating_) emit edited(surface_, dragging);
}

void SurfaceEditor::setSurface(const SurfaceSettings& surface, const std::array<double, 2>& range, const std::string& unit,
                               double automaticThreshold) {
    updating_ = true;
    surface_ = surface;
    range_ = range;
    const double shown = surface.threshold.value_or(automaticThreshold);
    threshold_->setSpan(std::min(range[0], shown), std::max(range[1], shown), unitSuffix(unit));
    threshold_->setValue(shown);
    threshold_->setEnabled(surface.threshold.has_value());
    automatic_->setChecked(!surface.threshold.has_value());
    const glm::dvec3& c = surface.material.colour;
    colour_->setColour(QColor::fromRgbF(static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b)));
    opacity_->setValue(surface.material.opacity);
    ambient_->setValue(surface.material.ambient);
    diffuse_->setValue(surface.material.diffuse);
    specular_->setValue(surface.material.specular);
    shininess_->setValue(surface.material.shininess);
    updating_ = false;
}

}  // namespace bauvox::app
