#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <QGroupBox>

#include "bauvox/core/Scene.hpp"

class QComboBox;
class QDoubleSpinBox;

namespace bauvox::app {

class ColourButton;

/// "Contours": iso-lines of a layer on the bound layer's cut planes and threshold surfaces
/// (VoluViz's contour operator): on/off (the group's check box), the layer contoured, the step
/// between levels (its data units), the line width in pixels and the colour.
class ContourEditor : public QGroupBox {
    Q_OBJECT
public:
    explicit ContourEditor(QWidget* parent = nullptr);

    /// Shows @p contours of layer @p thisLayer among @p layers (the scene's names); @p rangeOf gives
    /// a layer's value range by name (for the step's bounds and the step a new source starts
    /// with). Emits nothing.
    void setContours(const std::optional<ContourSettings>& contours, const std::string& thisLayer, const std::vector<std::string>& layers,
                     std::function<std::array<double, 2>(const std::string&)> rangeOf);

    QComboBox* layerCombo() const noexcept { return layer_; }
    QDoubleSpinBox* stepBox() const noexcept { return step_; }
    QDoubleSpinBox* widthBox() const noexcept { return width_; }
    ColourButton* colourButton() const noexcept { return colour_; }

    /// The step new contours of a layer over @p range start with: a round number giving about ten lines.
    static double defaultStep(const std::array<double, 2>& range);

signals:
    /// The user changed the contours (nullopt: turned them off); one change per signal.
    void edited(const std::optional<ContourSettings>& contours);

private:
    /// The source layer's name (this layer's when the settings name none).
    std::string sourceName() const;
    void showStepBounds();

    ContourSettings settings_;
    std::string thisLayer_;
    std::function<std::array<double, 2>(const std::string&)> rangeOf_;
    bool updating_ = false;
    QComboBox* layer_;
    QDoubleSpinBox* step_;
    QDoubleSpinBox* width_;
    ColourButton* colour_;
};

}  // namespace bauvox::app
