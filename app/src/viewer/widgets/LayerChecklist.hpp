#pragma once

#include <string>
#include <vector>

#include <QListWidget>

namespace bauvox::app {

/// Which layers a clip applies to: an "all layers" entry ("*") and one checkable entry per layer.
class LayerChecklist : public QListWidget {
    Q_OBJECT
public:
    explicit LayerChecklist(QWidget* parent = nullptr);
    /// Shows @p layerNames with @p selected (layer names or "*") checked; emits nothing.
    void setLayers(const std::vector<std::string>& layerNames, const std::vector<std::string>& selected);
    /// The checked names ("*" alone when "all layers" is checked).
    std::vector<std::string> selected() const;

signals:
    void selectionEdited(const std::vector<std::string>& selected);

private:
    bool updating_ = false;
};

}  // namespace bauvox::app
