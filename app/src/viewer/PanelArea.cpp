#include "viewer/PanelArea.hpp"

#include <QStackedWidget>

#include "viewer/panels/ColourPanel.hpp"
#include "viewer/panels/GlobalPanels.hpp"
#include "viewer/panels/LayerPanels.hpp"
#include "viewer/panels/ModelPanel.hpp"

namespace bauvox::app {

PanelArea::PanelArea(SceneDocument& document, RenderView* view, QWidget* parent) : QScrollArea(parent) {
    setWidgetResizable(true);
    setFrameShape(QFrame::NoFrame);
    stack_ = new QStackedWidget;
    setWidget(stack_);
    const auto add = [&](ScenePanel* p) {
        panels_[p->group()] = p;
        stack_->addWidget(p);
    };
    add(new VolumeRenderingPanel(document, view));
    add(new LightPanel(document));
    add(new ModelPanel(document));
    add(new ModelClippingPanel(document));
    add(new ShaderPanel(document));
    add(new LocationPanel(document));
    add(new ColourPanel(document));
    add(new PendingPanel(document, ParameterGroup::MinMax,
                         tr("A subset (Min/Max) box per layer is not part of this build's renderer yet. Meanwhile the "
                            "value range in the Shader group and the opacity in the Colour group hide what lies "
                            "outside the values of interest.")));
    add(new PendingPanel(document, ParameterGroup::Surface,
                         tr("Surface materials and thresholds belong to the boundary modes, which this build's renderer "
                            "does not draw yet (their entries in the mode list are disabled).")));
    add(new PendingPanel(document, ParameterGroup::Cuts,
                         tr("Cross-section positions belong to the cross-section mode, which this build's renderer does "
                            "not draw yet.")));
    add(new PendingPanel(document, ParameterGroup::Condition,
                         tr("Conditions (showing a layer only where another layer's value lies in a range) are not part "
                            "of this build's renderer yet.")));
    add(new PendingPanel(document, ParameterGroup::Registration,
                         tr("Registration by control points needs the registration library, which this build does not "
                            "include yet. The Location group places a layer by hand.")));
    showGroup(ParameterGroup::VolumeRendering);
}

ScenePanel* PanelArea::panel(ParameterGroup group) const {
    const auto it = panels_.find(group);
    return it == panels_.end() ? nullptr : it->second;
}

ScenePanel* PanelArea::currentPanel() const { return static_cast<ScenePanel*>(stack_->currentWidget()); }

void PanelArea::showGroup(ParameterGroup group, std::size_t layer) {
    ScenePanel* p = panel(group);
    if (!p) return;
    p->setLayer(layer);
    stack_->setCurrentWidget(p);
    // Only the shown panel counts for the stack's size, so a short panel does not scroll.
    for (auto& [g, other] : panels_) {
        other->setSizePolicy(QSizePolicy::Preferred, other == p ? QSizePolicy::Preferred : QSizePolicy::Ignored);
    }
    stack_->adjustSize();
}

}  // namespace bauvox::app
