#include "viewer/widgets/ContourEditor.hpp"

#include <algorithm>
#include <cmath>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>

#include "viewer/widgets/ColourButton.hpp"

namespace bauvox::app {

ContourEditor::ContourEditor(QWidget* parent) : QGroupBox(tr("Contours"), parent) {
    setCheckable(true);
    setChecked(false);
    setToolTip(tr("Lines where a layer's value crosses base + k x step, drawn on the cut planes and threshold surfaces"));
    auto* form = new QFormLayout(this);
    layer_ = new QComboBox(this);
    form->addRow(tr("Layer"), layer_);
    step_ = new QDoubleSpinBox(this);
    step_->setDecimals(6);
    step_->setKeyboardTracking(false);
    form->addRow(tr("Step"), step_);
    width_ = new QDoubleSpinBox(this);
    width_->setRange(0.1, schema::kContourWidth.max);
    width_->setDecimals(1);
    width_->setSingleStep(0.5);
    width_->setSuffix(tr(" px"));
    width_->setKeyboardTracking(false);
    form->addRow(tr("Width"), width_);
    colour_ = new ColourButton(this);
    colour_->setAlphaEditable(true);  // a half-transparent line over the surface
    form->addRow(tr("Colour"), colour_);

    connect(this, &QGroupBox::toggled, this, [this](bool on) {
        if (updating_) return;
        emit edited(on ? std::optional<ContourSettings>(settings_) : std::nullopt);
    });
    connect(layer_, &QComboBox::activated, this, [this](int index) {
        if (updating_) return;
        // Entry 0 is this layer (the settings name none); a new source starts with its own step.
        settings_.layer = index <= 0 ? std::string() : layer_->itemText(index).toStdString();
        if (rangeOf_) settings_.step = defaultStep(rangeOf_(sourceName()));
        settings_.base = 0.0;
        emit edited(settings_);
    });
    connect(step_, &QDoubleSpinBox::valueChanged, this, [this](double step) {
        if (updating_ || !(step > 0.0)) return;
        settings_.step = step;
        emit edited(settings_);
    });
    connect(width_, &QDoubleSpinBox::valueChanged, this, [this](double width) {
        if (updating_) return;
        settings_.widthPx = width;
        emit edited(settings_);
    });
    connect(colour_, &ColourButton::colourPicked, this, [this](const QColor& c) {
        if (updating_) return;
        settings_.colour = glm::dvec4(c.redF(), c.greenF(), c.blueF(), c.alphaF());
        emit edited(settings_);
    });
}

double ContourEditor::defaultStep(const std::array<double, 2>& range) {
    const double span = range[1] - range[0];
    if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
    // 1, 2 or 5 times a power of ten, at or just below a tenth of the span.
    const double rough = span / 10.0;
    const double decade = std::pow(10.0, std::floor(std::log10(rough)));
    for (double m : {5.0, 2.0, 1.0}) {
        if (m * decade <= rough) return m * decade;
    }
    return decade;
}

std::string ContourEditor::sourceName() const { return settings_.layer.empty() ? thisLayer_ : settings_.layer; }

void ContourEditor::showStepBounds() {
    // The scene loader refuses more than kMaxContourLevels levels across the source's range.
    const std::array<double, 2> range = rangeOf_ ? rangeOf_(sourceName()) : std::array<double, 2>{0.0, 1.0};
    const double span = range[1] > range[0] ? range[1] - range[0] : 1.0;
    step_->setRange(span / schema::kMaxContourLevels, std::max(span, settings_.step));
    step_->setSingleStep(defaultStep(range) / 5.0);
}

void ContourEditor::setContours(const std::optional<ContourSettings>& contours, const std::string& thisLayer,
                                const std::vector<std::string>& layers, std::function<std::array<double, 2>(const std::string&)> rangeOf) {
    updating_ = true;
    thisLayer_ = thisLayer;
    rangeOf_ = std::move(rangeOf);
    if (contours) {
        settings_ = *contours;
    } else {
        settings_ = ContourSettings{};
        settings_.step = defaultStep(rangeOf_ ? rangeOf_(thisLayer) : std::array<double, 2>{0.0, 1.0});
    }
    setChecked(contours.has_value());
    layer_->clear();
    layer_->addItem(tr("%1 (this layer)").arg(QString::fromStdString(thisLayer)));
    for (const std::string& name : layers) {
        if (name != thisLayer) layer_->addItem(QString::fromStdString(name));
    }
    const int at = settings_.layer.empty() ? 0 : layer_->findText(QString::fromStdString(settings_.layer));
    layer_->setCurrentIndex(std::max(at, 0));
    showStepBounds();
    step_->setValue(settings_.step);
    width_->setValue(settings_.widthPx);
    const glm::dvec4& c = settings_.colour;
    colour_->setColour(QColor::fromRgbF(static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b), static_cast<float>(c.a)));
    updating_ = false;
}

}  // namespace bauvox::app
