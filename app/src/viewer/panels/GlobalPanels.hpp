#pragma once

#include "viewer/panels/ScenePanel.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QSpinBox;

namespace bauvox::app {

class ColourButton;
class NumberSlider;
class RenderView;

/// "Volume Rendering": the global step width of the ray caster, reduced quality while
/// interacting, the background colour and the image size of `bauvox render`.
class VolumeRenderingPanel : public ScenePanel {
    Q_OBJECT
public:
    /// @p view (may be null) receives the "reduced while interacting" switch.
    VolumeRenderingPanel(SceneDocument& document, RenderView* view, QWidget* parent = nullptr);

    NumberSlider* stepSlider() const noexcept { return step_; }
    QCheckBox* automaticStep() const noexcept { return autoStep_; }

protected:
    void showValues() override;

private:
    RenderView* view_;
    QCheckBox* autoStep_;
    NumberSlider* step_;
    QLabel* stepNote_;
    QCheckBox* reduced_;
    ColourButton* background_;
    QComboBox* compositing_;
    QSpinBox* width_;
    QSpinBox* height_;
};

/// "Light": direction (azimuth, elevation), ambient and diffuse strength, headlight.
class LightPanel : public ScenePanel {
    Q_OBJECT
public:
    explicit LightPanel(SceneDocument& document, QWidget* parent = nullptr);

    NumberSlider* azimuthSlider() const noexcept { return azimuth_; }
    NumberSlider* elevationSlider() const noexcept { return elevation_; }

protected:
    void showValues() override;

private:
    void editDirection(bool dragging);
    NumberSlider* azimuth_;
    NumberSlider* elevation_;
    NumberSlider* ambient_;
    NumberSlider* diffuse_;
    QCheckBox* headlight_;
};

}  // namespace bauvox::app
