#include "viewer/PanelArea.hpp"

#include <QStackedWidget>

#include "viewer/panels/ClippingPanel.hpp"
#include "viewer/panels/ColourPanel.hpp"
#include "viewer/panels/GlobalPanels.hpp"
#include "viewer/panels/LayerPanels.hpp"
#include "viewer/panels/ModePanels.hpp"
#include "viewer/panels/ModelPanel.hpp"
#include "viewer/panels/RegistrationPanel.hpp"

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
    add(new ClippingPanel(document, view));
    add(new ShaderPanel(document));
    add(new LocationPanel(document));
    add(new ColourPanel(document));
    add(new MinMaxPanel(document));
    add(new SurfacePanel(document));
    add(new CutsPanel(document));
    add(new ConditionPanel(document));
    add(new RegistrationPanel(document, view));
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
