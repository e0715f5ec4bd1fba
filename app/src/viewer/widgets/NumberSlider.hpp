#pragma once

#include <string>

#include <QWidget>

class QDoubleSpinBox;
class QSlider;

namespace bauvox::app {

/// A number with a slider beside its spin box: the slider for dragging (those changes are flagged
/// as interactive, so the view renders them at reduced quality), the box for exact values. Setting
/// the value from code emits nothing, and never moves the slider under the user's mouse.
class NumberSlider : public QWidget {
    Q_OBJECT
public:
    explicit NumberSlider(QWidget* parent = nullptr);

    /// The slider spans [min, max]; the spin box accepts the same range.
    void setRange(double min, double max);
    /// setRange(@p min, @p max) with decimals for about four significant digits of the span, a step
    /// of a hundredth of it, and @p suffix (" m", " m/s"): how a panel shows a quantity whose range
    /// comes from the data.
    void setSpan(double min, double max, const QString& suffix);
    void setDecimals(int decimals);
    void setSingleStep(double step);
    void setSuffix(const QString& suffix);
    /// Shows @p value without emitting valueEdited.
    void setValue(double value);
    double value() const;
    double minimum() const;
    double maximum() const;

    QDoubleSpinBox* spinBox() const noexcept { return spin_; }
    QSlider* slider() const noexcept { return slider_; }

signals:
    /// The user changed the value; @p dragging while the slider is held.
    void valueEdited(double value, bool dragging);
    /// The user let go of the slider or finished typing.
    void editingFinished();

private:
    void showOnSlider(double value);

    QSlider* slider_;
    QDoubleSpinBox* spin_;
    bool updating_ = false;
};

/// " unit" for a spin box suffix, or nothing for an empty unit.
QString unitSuffix(const std::string& unit);

}  // namespace bauvox::app
