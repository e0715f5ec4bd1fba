#pragma once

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

}  // namespace bauvox::app
