#pragma once

#include "viewer/panels/ScenePanel.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QMenu;
class QPushButton;
class QSpinBox;
class QTimer;
class QToolButton;

namespace bauvox::app {

class NumberSlider;

/// The label the mode combo shows for @p mode ("Transparent boundary").
QString renderModeLabel(RenderMode mode);

/// "Shader × name": a derived layer's expression, whether the layer is shown, its render mode (all nine listed; those this
/// build's renderer cannot draw are disabled), the value range its transfer function spans, the
/// time step, the accumulation scale, and what the data is.
class ShaderPanel : public ScenePanel {
    Q_OBJECT
public:
    explicit ShaderPanel(SceneDocument& document, QWidget* parent = nullptr);

    QLineEdit* nameEdit() const noexcept { return name_; }
    QComboBox* modeCombo() const noexcept { return mode_; }
    /// What the layer's grid is: file, voxels, data range, whether it is kept only as bricks, errors.
    QLabel* infoLabel() const noexcept { return info_; }
    /// How the layer combines with the layers below it (RgbaOperator); enabled for the modes laid along the ray.
    QComboBox* rgbaOperatorCombo() const noexcept { return rgbaOperator_; }
    NumberSlider* rangeMinSlider() const noexcept { return min_; }
    NumberSlider* rangeMaxSlider() const noexcept { return max_; }
    QCheckBox* dataRangeCheck() const noexcept { return dataRange_; }
    QCheckBox* visibleCheck() const noexcept { return visible_; }
    /// A derived layer's expression (hidden for file layers), and what is wrong with the typed one.
    QLineEdit* expressionEdit() const noexcept { return expression_; }
    QLabel* expressionProblemLabel() const noexcept { return expressionProblem_; }
    /// The "Insert" button's menu of layer names and functions.
    QToolButton* insertButton() const noexcept { return insert_; }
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
    /// What is wrong with the scene if this layer's expression were @p text (findDerivedLayerProblem); empty if nothing.
    QString checkExpression(const QString& text) const;
    void showExpressionProblem(const QString& problem);
    /// Applies the typed expression when it is sound (one undo step); else says why and keeps it.
    void commitExpression();
    void fillInsertMenu(QMenu* menu);

    QFormLayout* form_;
    QLineEdit* name_;
    QLineEdit* expression_;
    QToolButton* insert_;
    QWidget* expressionRowWidget_;
    QLabel* expressionProblem_;
    std::size_t shownExpressionLayer_ = static_cast<std::size_t>(-1);
    QCheckBox* visible_;
    QComboBox* mode_;
    QComboBox* rgbaOperator_;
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
