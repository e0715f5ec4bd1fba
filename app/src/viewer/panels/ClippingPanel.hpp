#pragma once

#include "viewer/panels/ScenePanel.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QListWidget;
class QPushButton;

namespace bauvox::app {

class LayerChecklist;
class NumberSlider;
class RenderView;

/// "Model Clipping": clip planes and a clip box that cut the building model open (a cutaway), and
/// each says which layers it cuts as well. In the view, Shift + drag turns the first plane,
/// Shift + middle drag slides it, Shift + X/Y/Z aligns it with an axis.
class ClippingPanel : public ScenePanel {
    Q_OBJECT
public:
    /// @p view (may be null) gives the camera a new plane faces.
    ClippingPanel(SceneDocument& document, RenderView* view, QWidget* parent = nullptr);

    QListWidget* planeList() const noexcept { return planes_; }
    QPushButton* addPlaneButton() const noexcept { return addPlane_; }
    NumberSlider* planeOffsetSlider() const noexcept { return offset_; }
    QComboBox* planeOrientation() const noexcept { return orientation_; }
    QCheckBox* boxEnabledCheck() const noexcept { return boxEnabled_; }
    /// 0-2 min x, y, z; 3-5 max.
    NumberSlider* boxSlider(int index) const noexcept { return boxBounds_[index]; }

protected:
    void showValues() override;

private:
    int selectedPlane() const;
    void editPlane(const std::function<void(ClipPlane&)>& change, const QString& text, bool dragging = false);
    void editBox(const std::function<void(ClipBox&)>& change, const QString& text, bool dragging = false);
    std::vector<std::string> layerNames() const;

    RenderView* view_;
    QListWidget* planes_;
    QPushButton* addPlane_;
    QPushButton* removePlane_;
    QGroupBox* planeBox_;
    QCheckBox* planeEnabled_;
    QComboBox* orientation_;
    QDoubleSpinBox* normal_[3];
    NumberSlider* offset_;
    QCheckBox* planeModel_;
    LayerChecklist* planeLayers_;

    QCheckBox* boxEnabled_;
    QGroupBox* boxGroup_;
    NumberSlider* boxBounds_[6];
    QComboBox* boxRemove_;
    QCheckBox* boxModel_;
    LayerChecklist* boxLayers_;
};

}  // namespace bauvox::app
