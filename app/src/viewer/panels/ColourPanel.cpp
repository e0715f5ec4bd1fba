#include "viewer/panels/ColourPanel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QMessageBox>
#include <QPushButton>
#include <QtConcurrent/QtConcurrentRun>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "viewer/SceneDocument.hpp"
#include "viewer/widgets/ColourLegend.hpp"
#include "viewer/widgets/TransferFunctionEditor.hpp"

namespace bauvox::app {

namespace {

/// Opacity shapes offered beside the colour presets.
std::vector<OpacityKnot> opacityShape(int index) {
    switch (index) {
        case 1: return {{0.0, 0.0}, {1.0, 1.0}};                          // linear ramp
        case 2: return {{0.0, 1.0}, {1.0, 0.0}};                          // falling ramp
        case 3: return {{0.0, 0.5}, {1.0, 0.5}};                          // constant half
        case 4: return {{0.0, 0.0}, {0.5, 0.0}, {0.5, 0.8}, {1.0, 0.8}};  // upper half only
        case 5: return {{0.0, 0.0}, {0.4, 0.0}, {0.6, 1.0}, {1.0, 1.0}};  // soft step
        default: return {};
    }
}

}  // namespace

ColourPanel::ColourPanel(SceneDocument& document, QWidget* parent) : ScenePanel(document, ParameterGroup::Colour, parent) {
    auto* form = new QFormLayout;
    content()->addLayout(form);
    preset_ = new QComboBox(this);
    preset_->addItem(tr("(edited)"));
    for (std::string_view name : TransferFunction::presetNames()) preset_->addItem(QString::fromUtf8(name.data(), static_cast<int>(name.size())));
    form->addRow(tr("Colours"), preset_);
    connect(preset_, &QComboBox::activated, this, [this](int index) {
        if (index <= 0) return;
        const std::string name = preset_->itemText(index).toStdString();
        editLayer(tr("Colour preset"), [&](VolumeLayer& v) {
            v.transferFunction = TransferFunction(TransferFunction::preset(name).colourKnots(), v.transferFunction.opacityKnots());
        });
    });

    opacity_ = new QComboBox(this);
    opacity_->addItems({tr("choose a shape…"), tr("linear ramp"), tr("falling ramp"), tr("constant 0.5"), tr("upper half"),
                        tr("soft step")});
    form->addRow(tr("Opacity"), opacity_);
    connect(opacity_, &QComboBox::activated, this, [this](int index) {
        const auto knots = opacityShape(index);
        opacity_->setCurrentIndex(0);
        if (knots.empty()) return;
        editLayer(tr("Opacity shape"), [&](VolumeLayer& v) { v.transferFunction.setOpacityKnots(knots); });
    });

    auto* options = new QHBoxLayout;
    space_ = new QComboBox(this);
    space_->addItems({QStringLiteral("RGBA"), QStringLiteral("HSVA")});
    logScale_ = new QCheckBox(tr("log histogram"), this);
    options->addWidget(space_);
    options->addWidget(logScale_);
    options->addStretch(1);
    form->addRow(tr("Channels"), options);

    editor_ = new TransferFunctionEditor(this);
    content()->addWidget(editor_);
    legend_ = new ColourLegend(this);
    content()->addWidget(legend_);
    connect(space_, &QComboBox::currentIndexChanged, this, [this](int i) {
        editor_->setColourSpace(i == 1 ? TransferFunctionEditor::ColourSpace::Hsva : TransferFunctionEditor::ColourSpace::Rgba);
    });
    connect(logScale_, &QCheckBox::toggled, editor_, &TransferFunctionEditor::setLogScale);
    connect(editor_, &TransferFunctionEditor::edited, this, [this](const TransferFunction& tf, bool dragging) {
        editLayer(tr("Edit the transfer function"), [&](VolumeLayer& v) { v.transferFunction = tf; }, QStringLiteral("tf"), dragging);
        if (!dragging) document_.sealMerging();
    });

    auto* files = new QHBoxLayout;
    auto* load = new QPushButton(tr("Load table…"), this);
    auto* save = new QPushButton(tr("Save table…"), this);
    files->addWidget(load);
    files->addWidget(save);
    files->addStretch(1);
    content()->addLayout(files);
    const QString filter = tr("bauvox colour tables (*.json);;All files (*)");
    connect(load, &QPushButton::clicked, this, [this, filter] {
        const QString file = QFileDialog::getOpenFileName(this, tr("Load a colour table"), QString(), filter);
        if (file.isEmpty()) return;
        try {
            loadColourTable(file);
        } catch (const Error& e) {
            QMessageBox::warning(this, tr("Load colour table"), QString::fromStdString(e.what()));
        }
    });
    connect(save, &QPushButton::clicked, this, [this, filter] {
        QString file = QFileDialog::getSaveFileName(this, tr("Save the colour table"), QString(), filter);
        if (file.isEmpty()) return;
        if (!file.contains('.')) file += QStringLiteral(".json");
        try {
            saveColourTable(file);
        } catch (const Error& e) {
            QMessageBox::warning(this, tr("Save colour table"), QString::fromStdString(e.what()));
        }
    });

    connect(&document_, &SceneDocument::documentReset, this, [this] {
        // The keys hold volume addresses, which a new scene may reuse.
        watcher_.waitForFinished();
        histograms_.clear();
        pending_.reset();
        shownKey_.reset();
    });
    connect(&watcher_, &QFutureWatcher<Histogram>::finished, this, [this] {
        if (!pending_) return;
        // Dragging the value range asks for many ranges: keep the cache small.
        if (histograms_.size() > 32) histograms_.clear();
        histograms_[*pending_] = watcher_.result();
        pending_.reset();
        if (isVisible()) refresh();
    });
}

ColourPanel::~ColourPanel() { watcher_.waitForFinished(); }

void ColourPanel::loadColourTable(const QString& file) {
    const TransferFunction tf = readColourTableFile(file.toStdString());
    editLayer(tr("Load colour table"), [&](VolumeLayer& v) { v.transferFunction = tf; });
}

void ColourPanel::saveColourTable(const QString& file) const {
    if (const VolumeLayer* l = layer()) writeColourTableFile(l->transferFunction, file.toStdString());
}

void ColourPanel::requestHistogram() {
    const VolumeLayer* l = layer();
    const auto volume = document_.layerVolume(layerIndex());
    // A layer kept only as bricks is binned from its bricks (never densified).
    const auto bricks = volume ? nullptr : document_.layerBricks(layerIndex());
    histogramShown_ = false;
    const auto resolved = document_.resolvedLayer(layerIndex());
    if (!l || (!volume && !bricks) || !resolved) {
        editor_->setHistogram(std::nullopt);
        return;
    }
    const auto range = document_.layerValueRange(layerIndex());
    // The histogram of the step shown (the earlier one while two are blended).
    const std::size_t step = resolved->timeStep;
    const HistogramKey key{volume ? static_cast<const void*>(volume.get()) : static_cast<const void*>(bricks.get()), step, range[0], range[1]};
    if (const auto it = histograms_.find(key); it != histograms_.end()) {
        if (shownKey_ != key) editor_->setHistogram(it->second);
        shownKey_ = key;
        histogramShown_ = true;
        return;
    }
    if (pending_) return;  // one at a time; the next refresh asks again
    pending_ = key;
    // The shared pointer keeps the voxels alive while the worker reads them.
    watcher_.setFuture(QtConcurrent::run([volume, bricks, step, range] {
        try {
            if (bricks) return computeHistogram(*bricks, range[0], range[1], kHistogramBins);
            return computeHistogram(*volume, step, range[0], range[1], kHistogramBins);
        } catch (const Error&) {
            return Histogram{};  // drawn as no histogram
        }
    }));
}

void ColourPanel::showValues() {
    const VolumeLayer* l = layer();
    setEnabled(l != nullptr);
    if (!l) return;
    editor_->setTransferFunction(l->transferFunction);
    const std::string preset = l->transferFunction.presetName();
    preset_->setCurrentIndex(preset.empty() ? 0 : preset_->findText(QString::fromStdString(preset)));
    const auto range = document_.layerValueRange(layerIndex());
    const auto grid = document_.layerGrid(layerIndex());
    const std::string unit = grid ? grid->unit : std::string();
    editor_->setDomain(range[0], range[1], unit);
    legend_->setLegend(l->transferFunction, range[0], range[1], unit);
    requestHistogram();
}

}  // namespace bauvox::app
