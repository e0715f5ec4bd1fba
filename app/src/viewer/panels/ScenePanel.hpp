#pragma once

#include <cstddef>
#include <functional>

#include <QWidget>

#include "bauvox/core/Scene.hpp"
#include "viewer/ParameterGroup.hpp"

class QFormLayout;
class QLabel;
class QVBoxLayout;

namespace bauvox::app {

class SceneDocument;

/// The base of every parameter-group panel: a small widget bound to the document (and, for layer
/// groups, to one layer). It shows the document's values in refresh() and turns user input into
/// SceneDocument edits, so the view, the tree and undo follow by themselves.
class ScenePanel : public QWidget {
    Q_OBJECT
public:
    ScenePanel(SceneDocument& document, ParameterGroup group, QWidget* parent = nullptr);

    ParameterGroup group() const noexcept { return group_; }
    /// Binds a layer group to layer @p index (global groups ignore it) and refreshes.
    void setLayer(std::size_t index);
    std::size_t layerIndex() const noexcept { return layer_; }

    /// Shows the document's current values (no edits result from it).
    void refresh();

protected:
    /// Writes the document's values into the widgets; called with signals of edits suppressed.
    virtual void showValues() = 0;

    /// The bound layer, or null if there is none (the panel then shows nothing editable).
    const VolumeLayer* layer() const;
    /// Edits the bound layer (see SceneDocument::editLayer). Ignored while refreshing.
    void editLayer(const QString& text, const std::function<void(VolumeLayer&)>& change, const QString& mergeKey = {},
                   bool interactive = false);
    /// Edits the scene. Ignored while refreshing.
    void editScene(const QString& text, const std::function<void(Scene&)>& change, const QString& mergeKey = {},
                   bool interactive = false);
    bool refreshing() const noexcept { return refreshing_; }

    /// The panel's layout: a bold title, then the content added by the subclass.
    QVBoxLayout* content() const noexcept { return content_; }
    /// A note in the panel's style (grey, wrapping), added to the content.
    QLabel* addNote(const QString& text);

    void showEvent(QShowEvent* event) override;

    SceneDocument& document_;

private:
    ParameterGroup group_;
    std::size_t layer_ = 0;
    bool refreshing_ = false;
    QLabel* title_;
    QVBoxLayout* content_;
};

}  // namespace bauvox::app
