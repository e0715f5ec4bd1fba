#pragma once

#include <vector>

#include "viewer/panels/ScenePanel.hpp"

class QCheckBox;
class QComboBox;
class QGroupBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QVBoxLayout;

namespace bauvox::app {

class ContourEditor;
class NumberSlider;
class SurfaceEditor;

/// "Surface": the threshold surface(s) of the boundary modes and their materials: one surface for
/// boundary and transparent boundary (with its opacity), a transparent and an opaque one for
/// transparent-opaque boundary; the most surfaces shaded per ray; contours on the surfaces. The cloud
/// mode's lighting uses the same material.
class SurfacePanel : public ScenePanel {
    Q_OBJECT
public:
    explicit SurfacePanel(SceneDocument& document, QWidget* parent = nullptr);
    SurfaceEditor* surfaceEditor() const noexcept { return surface_; }
    SurfaceEditor* opaqueSurfaceEditor() const noexcept { return opaque_; }
    ContourEditor* contourEditor() const noexcept { return contours_; }

protected:
    void showValues() override;

private:
    QLabel* note_;
    QPushButton* switchMode_;
    SurfaceEditor* surface_;
    SurfaceEditor* opaque_;
    QSpinBox* maxHits_;
    QLabel* maxHitsLabel_;
    ContourEditor* contours_;
};

/// "Cuts": the cross-section mode's X, Y and Z cut planes in the volume's own frame, each on or off
/// with its position (the middle of the volume unless set); contours on the planes.
class CutsPanel : public ScenePanel {
    Q_OBJECT
public:
    explicit CutsPanel(SceneDocument& document, QWidget* parent = nullptr);
    QCheckBox* enabledCheck(int axis) const noexcept { return enabled_[axis]; }
    NumberSlider* positionSlider(int axis) const noexcept { return position_[axis]; }
    ContourEditor* contourEditor() const noexcept { return contours_; }

protected:
    void showValues() override;

private:
    QLabel* note_;
    QPushButton* switchMode_;
    QCheckBox* enabled_[3];
    NumberSlider* position_[3];
    ContourEditor* contours_;
};

/// "Min Max": the layer's subset box in its own frame; only the part inside is drawn.
class MinMaxPanel : public ScenePanel {
    Q_OBJECT
public:
    explicit MinMaxPanel(SceneDocument& document, QWidget* parent = nullptr);
    QCheckBox* enabledCheck() const noexcept { return enabled_; }
    /// 0-2: min x, y, z; 3-5: max x, y, z.
    NumberSlider* boundSlider(int index) const noexcept { return bounds_[index]; }

protected:
    void showValues() override;

private:
    void commit(int changed, bool dragging);
    QCheckBox* enabled_;
    NumberSlider* bounds_[6];
};

/// "Condition": value ranges of other layers that must hold for this layer to be shown (all of
/// them: AND), each with what it says outside that layer's box or where it has no data.
class ConditionPanel : public ScenePanel {
    Q_OBJECT
public:
    explicit ConditionPanel(SceneDocument& document, QWidget* parent = nullptr);

    QPushButton* addButton() const noexcept { return add_; }
    /// Widgets of condition @p index (valid after showValues()).
    QComboBox* layerCombo(int index) const { return rows_.at(static_cast<std::size_t>(index)).layer; }
    NumberSlider* minSlider(int index) const { return rows_.at(static_cast<std::size_t>(index)).min; }
    NumberSlider* maxSlider(int index) const { return rows_.at(static_cast<std::size_t>(index)).max; }

protected:
    void showValues() override;

private:
    struct Row {
        QGroupBox* box = nullptr;
        QComboBox* layer = nullptr;
        NumberSlider* min = nullptr;
        NumberSlider* max = nullptr;
        QComboBox* outside = nullptr;
    };
    void rebuildRows();
    void editCondition(std::size_t index, const std::function<void(LayerCondition&)>& change, bool dragging);
    /// Names of the layers a condition of the bound layer may name (every other layer).
    std::vector<std::string> otherLayers() const;

    QVBoxLayout* rowsLayout_;
    QPushButton* add_;
    QLabel* summary_;
    std::vector<Row> rows_;
    /// What the rows were built for: the bound layer, the conditions' count and the other names.
    std::size_t builtLayer_ = static_cast<std::size_t>(-1);
    std::size_t builtCount_ = static_cast<std::size_t>(-1);
    std::vector<std::string> builtNames_;
};

}  // namespace bauvox::app
