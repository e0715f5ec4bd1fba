#pragma once

#include "viewer/panels/ScenePanel.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTimer;
class QToolButton;

namespace bauvox::app {

class NumberSlider;

/// The label the mode combo shows for @p mode ("Transparent boundary").
QString renderModeLabel(RenderMode mode);

/// "Shader × name": whether the layer is shown, its render mode (all nine listed; those this
/// build's renderer cannot draw are disabled), the value range its transfer function spans, the
/// time step, the accumulation scale, and what the data is.
class ShaderPanel : public ScenePanel {
    Q_OBJECT
public:
    explicit ShaderPanel(SceneDocument& document, QWidget* parent = nullptr);

    QComboBox* modeCombo() const noexcept { return mode_; }
    NumberSlider* rangeMinSlider() const noexcept { return min_; }
    NumberSlider* rangeMaxSlider() const noexcept { return max_; }
    QCheckBox* dataRangeCheck() const noexcept { return dataRange_; }
    QCheckBox* visibleCheck() const noexcept { return visible_; }
    /// The layer's time offset (added to the scene's time, in the layer's unit).
    QDoubleSpinBox* timeOffsetBox() const noexcept { return timeOffset_; }
    /// Frozen at a step (the step box) instead of following the scene's time.
    QCheckBox* frozenCheck() const noexcept { return frozen_; }
    QSpinBox* frozenStepBox() const noexcept { return frozenStep_; }
    /// Which step the layer shows now, at what time.
    QLabel* timeLabel() const noexcept { return time_; }

protected:
    void showValues() override;

private:
    void editRange(bool dragging);

    QLineEdit* name_;
    QCheckBox* visible_;
    QComboBox* mode_;
    QCheckBox* dataRange_;
    NumberSlider* min_;
    NumberSlider* max_;
    QDoubleSpinBox* timeOffset_;
    QCheckBox* frozen_;
    QSpinBox* frozenStep_;
    QLabel* time_;
    QDoubleSpinBox* scale_;
    QCheckBox* scaleAutomatic_;
    QLabel* scaleLabel_;
    QCheckBox* cloudLighting_;
    QDoubleSpinBox* cloudStep_;
    QLabel* cloudStepLabel_;
    QLabel* info_;
};

/// "Location": the layer's manual placement after its registration — a move, a rotation about the
/// volume's centre and a scale — composed into the layer's transform.
class LocationPanel : public ScenePanel {
    Q_OBJECT
public:
    explicit LocationPanel(SceneDocument& document, QWidget* parent = nullptr);

    /// Spin boxes: 0-2 translation x, y, z; 3-5 rotation; 6-8 scale.
    QDoubleSpinBox* field(int index) const noexcept { return fields_[index]; }

protected:
    void showValues() override;

private:
    glm::dvec3 pivot() const;
    void commit(int changedField);

    QDoubleSpinBox* fields_[9];
    QCheckBox* uniform_;
    QLabel* matrix_;
    QPushButton* reset_;
};

}  // namespace bauvox::app
