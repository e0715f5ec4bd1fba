#pragma once

#include <cstddef>
#include <map>

#include <QScrollArea>

#include "viewer/ParameterGroup.hpp"

class QStackedWidget;

namespace bauvox::app {

class RenderView;
class SceneDocument;
class ScenePanel;

/// The lower part of the control area: one panel per parameter group, of which the one selected
/// in the scene tree is shown (bound to its layer), scrolling when it is taller than the space.
class PanelArea : public QScrollArea {
    Q_OBJECT
public:
    PanelArea(SceneDocument& document, RenderView* view, QWidget* parent = nullptr);

    /// Shows the panel of @p group bound to layer @p layer.
    void showGroup(ParameterGroup group, std::size_t layer = 0);
    /// The panel of @p group (there is one per group), for wiring and tests.
    ScenePanel* panel(ParameterGroup group) const;
    /// The shown panel.
    ScenePanel* currentPanel() const;

private:
    QStackedWidget* stack_;
    std::map<ParameterGroup, ScenePanel*> panels_;
};

}  // namespace bauvox::app
