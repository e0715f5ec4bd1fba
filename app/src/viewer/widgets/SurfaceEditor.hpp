#pragma once

#include <QGroupBox>

#include "bauvox/core/Scene.hpp"

class QCheckBox;

namespace bauvox::app {

class ColourButton;
class NumberSlider;

/// Edits one threshold surface of the boundary modes: its threshold (data units, or "automatic":
/// a fraction of the value range) and its Blinn-Phong material.
class SurfaceEditor : public QGroupBox {
    Q_OBJECT
public:
    /// @p automaticFraction: where in the value range the automatic threshold lies (0.5, 0.75);
    /// @p withOpacity: whether the surface is composited (transparent) and so has an opacity.
    SurfaceEditor(const QString& title, double automaticFraction, bool withOpacity, QWidget* parent = nullptr);

    /// Shows @p surface for a layer whose value range is @p range, in @p unit; @p automaticThreshold
    /// is where the surface lies without a threshold of its own (resolveLayer). Emits nothing.
    void setSurface(const SurfaceSettings& surface, const std::array<double, 2>& range, const std::string& unit,
                    double automaticThreshold);
    void setOpacityShown(bool shown);

    NumberSlider* thresholdSlider() const noexcept { return threshold_; }
    QCheckBox* automaticCheck() const noexcept { return automatic_; }

signals:
    void edited(const SurfaceSettings& surface, bool dragging);

private:
    void emitEdit(bool dragging);

    SurfaceSettings surface_;
    std::array<double, 2> range_{0.0, 1.0};
    bool updating_ = false;
    QCheckBox* automatic_;
    NumberSlider* threshold_;
    ColourButton* colour_;
    NumberSlider* opacity_;
    NumberSlider* ambient_;
    NumberSlider* diffuse_;
    NumberSlider* specular_;
    NumberSlider* shininess_;
    QWidget* opacityLabel_;
};

}  // namespace bauvox::app
