#include "viewer/panels/ScenePanel.hpp"

#include <QLabel>
#include <QVBoxLayout>

#include "viewer/SceneDocument.hpp"

namespace bauvox::app {

ScenePanel::ScenePanel(SceneDocument& document, ParameterGroup group, QWidget* parent)
    : QWidget(parent), document_(document), group_(group) {
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(6, 6, 6, 6);
    title_ = new QLabel(this);
    QFont bold = title_->font();
    bold.setBold(true);
    bold.setPointSizeF(bold.pointSizeF() * 1.1);
    title_->setFont(bold);
    outer->addWidget(title_);
    content_ = new QVBoxLayout;
    outer->addLayout(content_);
    outer->addStretch(1);
    connect(&document_, &SceneDocument::sceneChanged, this, [this] {
        if (isVisible()) refresh();
    });
    connect(&document_, &SceneDocument::dataChanged, this, [this] {
        if (isVisible()) refresh();
    });
}

void ScenePanel::setLayer(std::size_t index) {
    layer_ = index;
    refresh();
}

const VolumeLayer* ScenePanel::layer() const {
    if (!isLayerGroup(group_) || layer_ >= document_.scene().volumes.size()) return nullptr;
    return &document_.scene().volumes[layer_];
}

void ScenePanel::refresh() {
    const VolumeLayer* l = layer();
    title_->setText(groupTitle(group_, l ? l->name : std::string()) +
                    (isLayerGroup(group_) && group_ != ParameterGroup::Shader && l
                         ? QStringLiteral(" — ") + QString::fromStdString(l->name)
                         : QString()));
    refreshing_ = true;
    showValues();
    refreshing_ = false;
}

void ScenePanel::editLayer(const QString& text, const std::function<void(VolumeLayer&)>& change, const QString& mergeKey,
                           bool interactive) {
    if (refreshing_ || !layer()) return;
    document_.editLayer(layer_, text, change, mergeKey, interactive);
}

void ScenePanel::editScene(const QString& text, const std::function<void(Scene&)>& change, const QString& mergeKey,
                           bool interactive) {
    if (refreshing_) return;
    document_.edit(text, change, mergeKey, interactive);
}

QLabel* ScenePanel::addNote(const QString& text) {
    auto* note = new QLabel(text, this);
    note->setWordWrap(true);
    QPalette pal = note->palette();
    pal.setColor(QPalette::WindowText, pal.color(QPalette::PlaceholderText));
    note->setPalette(pal);
    content_->addWidget(note);
    return note;
}

void ScenePanel::showEvent(QShowEvent* event) {
    refresh();
    QWidget::showEvent(event);
}

}  // namespace bauvox::app
