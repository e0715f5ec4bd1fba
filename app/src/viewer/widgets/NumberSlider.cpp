#include "viewer/widgets/NumberSlider.hpp"

#include <algorithm>
#include <cmath>

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QSignalBlocker>
#include <QSlider>

namespace bauvox::app {

namespace {
constexpr int kSliderSteps = 1000;
}

NumberSlider::NumberSlider(QWidget* parent) : QWidget(parent) {
    slider_ = new QSlider(Qt::Horizontal, this);
    slider_->setRange(0, kSliderSteps);
    spin_ = new QDoubleSpinBox(this);
    spin_->setKeyboardTracking(false);
    spin_->setMinimumWidth(90);
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(slider_, 1);
    layout->addWidget(spin_);

    connect(slider_, &QSlider::valueChanged, this, [this](int position) {
        if (updating_) return;
        const double v = minimum() + (maximum() - minimum()) * position / kSliderSteps;
        {
            const QSignalBlocker block(spin_);
            spin_->setValue(v);
        }
        emit valueEdited(spin_->value(), slider_->isSliderDown());
    });
    connect(slider_, &QSlider::sliderReleased, this, [this] {
        emit valueEdited(spin_->value(), false);
        emit editingFinished();
    });
    connect(spin_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (updating_) return;
        showOnSlider(v);
        emit valueEdited(v, false);
    });
    connect(spin_, &QDoubleSpinBox::editingFinished, this, &NumberSlider::editingFinished);
}

void NumberSlider::setRange(double min, double max) {
    updating_ = true;
    spin_->setRange(min, max);
    showOnSlider(spin_->value());
    updating_ = false;
}

void NumberSlider::setSpan(double min, double max, const QString& suffix) {
    const double span = std::max(max - min, 1e-12);
    setDecimals(std::clamp(static_cast<int>(std::ceil(3.0 - std::log10(span))), 0, 8));
    setRange(min, max);
    setSingleStep(span / 100.0);
    setSuffix(suffix);
}

QString unitSuffix(const std::string& unit) { return unit.empty() ? QString() : QStringLiteral(" ") + QString::fromStdString(unit); }

void NumberSlider::setDecimals(int decimals) { spin_->setDecimals(decimals); }
void NumberSlider::setSingleStep(double step) { spin_->setSingleStep(step); }
void NumberSlider::setSuffix(const QString& suffix) { spin_->setSuffix(suffix); }
double NumberSlider::value() const { return spin_->value(); }
double NumberSlider::minimum() const { return spin_->minimum(); }
double NumberSlider::maximum() const { return spin_->maximum(); }

void NumberSlider::setValue(double value) {
    updating_ = true;
    spin_->setValue(value);
    if (!slider_->isSliderDown()) showOnSlider(value);
    updating_ = false;
}

void NumberSlider::showOnSlider(double value) {
    const double span = maximum() - minimum();
    const int position = span > 0.0 ? static_cast<int>(std::lround((value - minimum()) / span * kSliderSteps)) : 0;
    const bool wasUpdating = updating_;
    updating_ = true;
    slider_->setValue(std::clamp(position, 0, kSliderSteps));
    updating_ = wasUpdating;
}

}  // namespace bauvox::app
