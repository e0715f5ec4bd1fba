#include "viewer/ImportDialog.hpp"

#include <algorithm>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QStackedWidget>
#include <QStandardItemModel>
#include <QVBoxLayout>

#include "bauvox/core/Error.hpp"
#include "bauvox/importers/FileSurvey.hpp"
#include "bauvox/importers/VolumeImporter.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "viewer/panels/LayerPanels.hpp"

namespace bauvox::app {

namespace fs = std::filesystem;

namespace {

using importers::FileUse;

/// The uses in the order of the "Import as" combo box.
constexpr FileUse kKindOfIndex[] = {FileUse::Volume, FileUse::Measurement, FileUse::BuildingModel};

int kindIndex(FileUse use) { return static_cast<int>(std::find(std::begin(kKindOfIndex), std::end(kKindOfIndex), use) - std::begin(kKindOfIndex)); }

QString kindLabel(FileUse use) {
    switch (use) {
        case FileUse::Volume: return ImportDialog::tr("Volume (simulation or tomography grid)");
        case FileUse::Measurement: return ImportDialog::tr("Point cloud or georadar (resampled into a volume)");
        case FileUse::BuildingModel: return ImportDialog::tr("Building model");
    }
    return {};
}

QStringList patternsFor(FileUse use) {
    QStringList list;
    for (const std::string& ext : importers::extensionsFor(use)) list << QStringLiteral("*") + QString::fromStdString(ext);
    return list;
}

}  // namespace

ImportRequest::Kind guessImportKind(const std::filesystem::path& file) {
    try {
        if (const importers::FileKind* kind = importers::surveyFile(file).kind) return kind->primaryUse;
    } catch (const Error&) {
        // Unreadable: the volume page's read names the problem.
    }
    return FileUse::Volume;
}

QString fileFilterFor(ImportRequest::Kind use) {
    const QString patterns = patternsFor(use).join(' ');
    switch (use) {
        case FileUse::Volume: return ImportDialog::tr("Volumes (%1);;All files (*)").arg(patterns);
        case FileUse::Measurement: return ImportDialog::tr("Point clouds and georadar (%1);;All files (*)").arg(patterns);
        case FileUse::BuildingModel: return ImportDialog::tr("Building models (%1);;All files (*)").arg(patterns);
    }
    return QStringLiteral("All files (*)");
}

QString importFileFilter() {
    const QStringList volumes = patternsFor(FileUse::Volume);
    const QStringList measurements = patternsFor(FileUse::Measurement);
    const QStringList models = patternsFor(FileUse::BuildingModel);
    QStringList all = volumes + measurements + models;
    all.removeDuplicates();
    return ImportDialog::tr("Everything bauvox imports (%1);;Volumes (%2);;Point clouds and georadar (%3);;Building models (%4);;All files (*)")
        .arg(all.join(' '), volumes.join(' '), measurements.join(' '), models.join(' '));
}

ImportDialog::ImportDialog(const std::vector<std::string>& existingNames, std::filesystem::path outputDirectory, QWidget* parent)
    : QDialog(parent), existing_(existingNames), outputDirectory_(std::move(outputDirectory)) {
    setWindowTitle(tr("Import"));
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    form_ = form;
    layout->addLayout(form);

    file_ = new QLineEdit(this);
    auto* browse = new QPushButton(tr("Browse…"), this);
    auto* fileRow = new QHBoxLayout;
    fileRow->addWidget(file_, 1);
    fileRow->addWidget(browse);
    form->addRow(tr("File"), fileRow);
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString f = QFileDialog::getOpenFileName(this, tr("Import a file"), file_->text(), importFileFilter());
        if (!f.isEmpty()) setFile(f.toStdString());
    });
    connect(file_, &QLineEdit::editingFinished, this, &ImportDialog::fileChanged);

    kind_ = new QComboBox(this);
    for (const FileUse use : kKindOfIndex) kind_->addItem(kindLabel(use));
    form->addRow(tr("Import as"), kind_);

    options_ = new QStackedWidget(this);
    auto* volumePage = new QWidget;
    auto* volumeForm = new QFormLayout(volumePage);
    volumeForm->setContentsMargins(0, 0, 0, 0);
    grid_ = new QComboBox(volumePage);
    grid_->setEditable(true);
    grid_->setToolTip(tr("Grid, dataset or array in the file; empty: the file's first"));
    name_ = new QLineEdit(this);
    mode_ = new QComboBox(this);
    auto* modes = new QStandardItemModel(mode_);
    for (RenderMode m : allRenderModes()) {
        auto* item = new QStandardItem(renderModeLabel(m));
        item->setData(static_cast<int>(m), Qt::UserRole);
        modes->appendRow(item);
    }
    mode_->setModel(modes);
    mode_->setCurrentIndex(static_cast<int>(RenderMode::Maximum));
    connect(grid_, &QComboBox::currentTextChanged, this, [this](const QString& g) {
        if (!g.isEmpty()) name_->setText(QString::fromStdString(uniqueName(g.toStdString())));
    });
    gridLabel_ = new QLabel(tr("Grid"), volumePage);
    volumeForm->addRow(gridLabel_, grid_);
    form->addRow(tr("Layer name"), name_);
    form->addRow(tr("Mode"), mode_);
    gridBox_ = new QComboBox(this);
    gridBox_->addItem(tr("the data's bounds"));
    gridBox_->setToolTip(tr("The box the data are resampled onto. A room's box is in building coordinates: "
                            "use it for data in those (bauvox import --room)."));
    form->addRow(tr("Grid box"), gridBox_);
    options_->addWidget(volumePage);

    auto* measurementPage = new QWidget;
    auto* measurementForm = new QFormLayout(measurementPage);
    measurementForm->setContentsMargins(0, 0, 0, 0);
    field_ = new QLineEdit(measurementPage);
    field_->setPlaceholderText(tr("the first field (point density without one)"));
    columns_ = new QLineEdit(measurementPage);
    columns_->setPlaceholderText(tr("text files: e.g. x,y,z,value (default: the header row)"));
    voxelSize_ = new QDoubleSpinBox(measurementPage);
    radius_ = new QDoubleSpinBox(measurementPage);
    for (QDoubleSpinBox* b : {voxelSize_, radius_}) {
        b->setRange(0.0, 1e6);
        b->setDecimals(4);
        b->setSingleStep(0.01);
        b->setSpecialValueText(tr("automatic"));
    }
    kernel_ = new QComboBox(measurementPage);
    kernel_->addItem(tr("inverse distance (Shepard)"), static_cast<int>(importers::ResampleKernel::Shepard));
    kernel_->addItem(tr("Gaussian"), static_cast<int>(importers::ResampleKernel::Gaussian));
    velocity_ = new QDoubleSpinBox(measurementPage);
    velocity_->setRange(0.0, 0.3);
    velocity_->setDecimals(4);
    velocity_->setSingleStep(0.005);
    velocity_->setSuffix(tr(" m/ns"));
    velocity_->setSpecialValueText(tr("from the file's permittivity"));
    envelope_ = new QCheckBox(tr("amplitude envelope"), measurementPage);
    output_ = new QLineEdit(measurementPage);
    auto* outputBrowse = new QPushButton(tr("Browse…"), measurementPage);
    auto* outputRow = new QHBoxLayout;
    outputRow->addWidget(output_, 1);
    outputRow->addWidget(outputBrowse);
    connect(outputBrowse, &QPushButton::clicked, this, [this] {
        const QString f = QFileDialog::getSaveFileName(this, tr("Write the volume to"), output_->text(), tr("OpenVDB (*.vdb)"));
        if (!f.isEmpty()) output_->setText(f.endsWith(QStringLiteral(".vdb")) ? f : f + QStringLiteral(".vdb"));
    });
    measurementForm->addRow(tr("Point field"), field_);
    measurementForm->addRow(tr("Columns"), columns_);
    measurementForm->addRow(tr("Voxel size"), voxelSize_);
    measurementForm->addRow(tr("Search radius"), radius_);
    measurementForm->addRow(tr("Kernel"), kernel_);
    measurementForm->addRow(tr("GPR wave speed"), velocity_);
    measurementForm->addRow(tr("GPR traces"), envelope_);
    measurementForm->addRow(tr("Volume file"), outputRow);
    options_->addWidget(measurementPage);

    auto* modelPage = new QWidget;
    auto* modelForm = new QFormLayout(modelPage);
    modelForm->setContentsMargins(0, 0, 0, 0);
    upAxis_ = new QComboBox(modelPage);
    upAxis_->addItems({tr("by format (IFC, OBJ, PLY, STL: Z; glTF: Y)"), tr("Z is up"), tr("Y is up")});
    modelForm->addRow(tr("Up axis"), upAxis_);
    modelForm->addRow(new QLabel(tr("The model replaces the scene's building model."), modelPage));
    options_->addWidget(modelPage);
    layout->addWidget(options_);
    connect(kind_, &QComboBox::currentIndexChanged, options_, &QStackedWidget::setCurrentIndex);
    // Layer name and mode are the new layer's, for volumes and measurements alike.
    const auto showLayerRows = [this, form](int index) {
        form->setRowVisible(name_, index != kindIndex(FileUse::BuildingModel));
        form->setRowVisible(mode_, index != kindIndex(FileUse::BuildingModel));
    };
    connect(kind_, &QComboBox::currentIndexChanged, this, showLayerRows);
    showLayerRows(kind_->currentIndex());
    connect(kind_, &QComboBox::currentIndexChanged, this, &ImportDialog::updateGridBoxRow);
    updateGridBoxRow();

    info_ = new QLabel(this);
    info_->setWordWrap(true);
    layout->addWidget(info_);

    buttons_ = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    buttons_->button(QDialogButtonBox::Ok)->setText(tr("Import"));
    layout->addWidget(buttons_);
    connect(buttons_, &QDialogButtonBox::accepted, this, [this] {
        if (!file_->text().trimmed().isEmpty()) accept();
    });
    connect(buttons_, &QDialogButtonBox::rejected, this, &QDialog::reject);
    resize(520, sizeHint().height());
}

std::string ImportDialog::uniqueName(const std::string& base) const {
    std::string name = base.empty() ? std::string("volume") : base;
    const auto taken = [&](const std::string& n) { return std::find(existing_.begin(), existing_.end(), n) != existing_.end(); };
    for (int i = 2; taken(name); ++i) name = base + " " + std::to_string(i);
    return name;
}

void ImportDialog::setFile(const std::filesystem::path& file) {
    file_->setText(QString::fromStdString(file.string()));
    fileChanged();
}

void ImportDialog::setKind(ImportRequest::Kind kind) { kind_->setCurrentIndex(kindIndex(kind)); }

void ImportDialog::setModelRooms(const Mesh* model) {
    while (gridBox_->count() > 1) gridBox_->removeItem(gridBox_->count() - 1);
    roomBoxes_.clear();
    if (model) {
        for (std::size_t i = 0; i < model->parts.size(); ++i) {
            const MeshPart& part = model->parts[i];
            const Box3 bounds = model->partBounds(i);
            if (!part.isRoom() || bounds.empty()) continue;
            QString label = QString::fromStdString(part.name.empty() ? part.id : part.name);
            if (!part.longName.empty()) label += QStringLiteral(" ") + QString::fromStdString(part.longName);
            gridBox_->addItem(tr("room: %1").arg(label));
            roomBoxes_.push_back(bounds);
        }
    }
    updateGridBoxRow();
}

void ImportDialog::updateGridBoxRow() {
    const FileUse use = kKindOfIndex[std::clamp(kind_->currentIndex(), 0, 2)];
    bool takesBox = false;
    try {
        takesBox = fileKind_ && importers::takesGridBox(*fileKind_, use, file_->text().trimmed().toStdString());
    } catch (const Error&) {
        // A file whose format cannot be told takes no box; the import says what is wrong with it.
    }
    gridBoxOffered_ = takesBox && !roomBoxes_.empty();
    form_->setRowVisible(gridBox_, gridBoxOffered_);
}

void ImportDialog::fileChanged() {
    const std::filesystem::path file = file_->text().trimmed().toStdString();
    if (file.empty()) return;
    grid_->clear();
    info_->clear();
    // The importers say what the file is and what it can become; the other choices are disabled.
    // Looking may open the file with a library, so it is looked at in the reader process.
    importers::FileSurvey survey;
    try {
        survey = importers::surveyFile(file);
        if (!survey.kind) info_->setText(tr("bauvox does not recognise this file."));
    } catch (const Error& e) {
        info_->setText(QString::fromStdString(e.what()));
    }
    const importers::FileKind* kind = survey.kind;
    fileKind_ = kind;
    if (auto* kinds = qobject_cast<QStandardItemModel*>(kind_->model())) {
        for (const FileUse use : kKindOfIndex) kinds->item(kindIndex(use))->setEnabled(!kind || kind->allows(use));
    }
    setKind(kind ? kind->primaryUse : FileUse::Volume);
    const fs::path folder = outputDirectory_.empty() ? fs::absolute(file).parent_path() : outputDirectory_;
    output_->setText(QString::fromStdString((folder / (file.stem().string() + ".vdb")).string()));
    // The grids, datasets or arrays a layer can show, from the file's header; the file's default
    // volume first.
    for (const std::string& name : survey.parts) grid_->addItem(QString::fromStdString(name));
    if (!survey.selector.empty()) {
        QString label = QString::fromStdString(survey.selector);
        label[0] = label[0].toUpper();
        gridLabel_->setText(label);
        info_->setText(tr("%1 %2%3 in the file.")
                           .arg(survey.parts.size())
                           .arg(QString::fromStdString(survey.selector))
                           .arg(survey.parts.size() == 1 ? QString() : QStringLiteral("s")));
    }
    if (!survey.partsError.empty()) info_->setText(QString::fromStdString(survey.partsError));
    const std::string base = grid_->count() > 0 ? grid_->currentText().toStdString() : file.stem().string();
    name_->setText(QString::fromStdString(uniqueName(base)));
    updateGridBoxRow();
}

ImportRequest ImportDialog::request() const {
    ImportRequest r;
    r.kind = kKindOfIndex[std::clamp(kind_->currentIndex(), 0, 2)];
    r.file = file_->text().trimmed().toStdString();
    r.grid = grid_->currentText().trimmed().toStdString();
    r.layerName = uniqueName(name_->text().trimmed().toStdString());
    r.mode = static_cast<RenderMode>(mode_->currentData(Qt::UserRole).toInt());
    r.measurement.resample.field = field_->text().trimmed().toStdString();
    for (const QString& c : columns_->text().split(QLatin1Char(','), Qt::SkipEmptyParts)) r.measurement.columns.push_back(c.trimmed().toStdString());
    r.measurement.resample.voxelSize = voxelSize_->value();
    r.measurement.resample.radius = radius_->value();
    r.measurement.resample.kernel = static_cast<importers::ResampleKernel>(kernel_->currentData().toInt());
    if (velocity_->value() > 0.0) r.measurement.velocity = velocity_->value();
    r.measurement.processing.envelope = envelope_->isChecked();
    r.output = output_->text().trimmed().toStdString();
    // Only where the row is offered: a box the file does not take would be refused by the import.
    const int box = gridBox_->currentIndex();
    if (gridBoxOffered_ && box > 0 && static_cast<std::size_t>(box) <= roomBoxes_.size()) {
        r.gridBox = roomBoxes_[static_cast<std::size_t>(box) - 1];
    }
    if (upAxis_->currentIndex() == 1) r.upAxis = importers::UpAxis::Z;
    if (upAxis_->currentIndex() == 2) r.upAxis = importers::UpAxis::Y;
    return r;
}

}  // namespace bauvox::app
