#include "viewer/widgets/LayerChecklist.hpp"

#include <algorithm>

namespace bauvox::app {

LayerChecklist::LayerChecklist(QWidget* parent) : QListWidget(parent) {
    setMaximumHeight(110);
    connect(this, &QListWidget::itemChanged, this, [this] {
        if (!updating_) emit selectionEdited(selected());
    });
}

void LayerChecklist::setLayers(const std::vector<std::string>& layerNames, const std::vector<std::string>& selectedNames) {
    updating_ = true;
    clear();
    const bool all = std::find(selectedNames.begin(), selectedNames.end(), "*") != selectedNames.end();
    auto* everything = new QListWidgetItem(tr("all layers"), this);
    everything->setData(Qt::UserRole, QStringLiteral("*"));
    everything->setFlags(everything->flags() | Qt::ItemIsUserCheckable);
    everything->setCheckState(all ? Qt::Checked : Qt::Unchecked);
    for (const std::string& name : layerNames) {
        auto* item = new QListWidgetItem(QString::fromStdString(name), this);
        item->setData(Qt::UserRole, QString::fromStdString(name));
        item->setFlags(all ? (item->flags() | Qt::ItemIsUserCheckable) & ~Qt::ItemIsEnabled : item->flags() | Qt::ItemIsUserCheckable);
        const bool on = all || std::find(selectedNames.begin(), selectedNames.end(), name) != selectedNames.end();
        item->setCheckState(on ? Qt::Checked : Qt::Unchecked);
    }
    updating_ = false;
}

std::vector<std::string> LayerChecklist::selected() const {
    if (count() > 0 && item(0)->checkState() == Qt::Checked) return {"*"};
    std::vector<std::string> names;
    for (int i = 1; i < count(); ++i) {
        if (item(i)->checkState() == Qt::Checked) names.push_back(item(i)->data(Qt::UserRole).toString().toStdString());
    }
    return names;
}

}  // namespace bauvox::app
