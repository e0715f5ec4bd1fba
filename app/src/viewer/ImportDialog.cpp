#include "viewer/ImportDialog.hpp"

#include <algorithm>
#include <array>
#include <cctype>

#include <QComboBox>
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
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "viewer/panels/LayerPanels.hpp"

namespace bauvox::app {

bool looksLikeBuildingModel(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    static constexpr std::array<const char*, 12> kModelExtensions{".obj", ".ifc", ".gltf", ".glb", ".ply", ".stl",
                                                                  ".fbx", ".dae", ".3ds", ".off", ".x3d", ".blend"};
    return std::any_of(kModelExtensions.begin(), kModelExtensions.end(), [&](const char* e) { return ext == e; });
}

ImportDialog::ImportDialog(const std::vector<std::string>& existingNames, QWidget* parent)
    : QDialog(parent), existing_(existingNames) {
    setWindowTitle(tr("Import"));
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    layout->addLayout(form);

    file_ = new QLineEdit(this);
    auto* browse = new QPushButton(tr("Browse…"), this);
    auto* fileRow = new QHBoxLayout;
    fileRow->addWidget(file_, 1);
    fileRow->addWidget(browse);
    form->addRow(tr("File"), fileRow);
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString f = QFileDialog::getOpenFileName(this, tr("Import a file"), file_->text(),
                                                       tr("Volumes and models (*.vdb *.h5 *.hdf5 *.nrrd *.nhdr *.mhd *.mha *.vtk "
                                                          "*.vti *.raw *.obj *.ifc *.gltf *.glb *.ply *.stl);;All files (*)"));
        if (!f.isEmpty()) setFile(f.toStdString());
    });
    connect(file_, &QLineEdit::editingFinished, this, &ImportDialog::fileChanged);

    kind_ = new QComboBox(this);
    kind_->addItem(tr("Volume (measurement or simulation)"));
    kind_->addItem(tr("Building model"));
    form->addRow(tr("Import as"), kind_);

    options_ = new QStackedWidget(this);
    auto* volumePage = new QWidget;
    auto* volumeForm = new QFormLayout(volumePage);
    volumeForm->setContentsMargins(0, 0, 0, 0);
    grid_ = new QComboBox(volumePage);
    grid_->setEditable(true);
    grid_->setToolTip(tr("Grid, dataset or array in the file; empty: the file's first"));
    name_ = new QLineEdit(volumePage);
    mode_ = new QComboBox(volumePage);
    auto* modes = new QStandardItemModel(mode_);
    for (RenderMode m : allRenderModes()) {
        auto* item = new QStandardItem(renderModeLabel(m));
        item->setData(static_cast<int>(m), Qt::UserRole);
        item->setEnabled(render::isRenderModeSupported(m));
        modes->appendRow(item);
    }
    mode_->setModel(modes);
    mode_->setCurrentIndex(static_cast<int>(RenderMode::Maximum));
    connect(grid_, &QComboBox::currentTextChanged, this, [this](const QString& g) {
        if (!g.isEmpty()) name_->setText(QString::fromStdString(uniqueName(g.toStdString())));
    });
    volumeForm->addRow(tr("Grid"), grid_);
    volumeForm->addRow(tr("Layer name"), name_);
    volumeForm->addRow(tr("Mode"), mode_);
    options_->addWidget(volumePage);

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

void ImportDialog::setKind(ImportRequest::Kind kind) { kind_->setCurrentIndex(kind == ImportRequest::Kind::Volume ? 0 : 1); }

void ImportDialog::fileChanged() {
    const std::filesystem::path file = file_->text().trimmed().toStdString();
    if (file.empty()) return;
    setKind(looksLikeBuildingModel(file) ? ImportRequest::Kind::BuildingModel : ImportRequest::Kind::Volume);
    grid_->clear();
    info_->clear();
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".vdb") {
        // The grids of an OpenVDB file are listed from its header alone (fast).
        try {
            std::vector<std::string> listed;
            for (const auto& g : importers::listVdbGrids(file)) {
                // A bauvox time series (name.t0000, ...) is one volume named after its prefix.
                std::string name = g.timeStep >= 0 ? g.name.substr(0, g.name.rfind(".t")) : g.name;
                if (std::find(listed.begin(), listed.end(), name) == listed.end()) listed.push_back(name);
            }
            for (const std::string& name : listed) grid_->addItem(QString::fromStdString(name));
            info_->setText(listed.size() == 1 ? tr("One grid in the file.") : tr("%1 grids in the file.").arg(listed.size()));
        } catch (const Error& e) {
            info_->setText(QString::fromStdString(e.what()));
        }
    }
    const std::string base = grid_->count() > 0 ? grid_->currentText().toStdString() : file.stem().string();
    name_->setText(QString::fromStdString(uniqueName(base)));
}

ImportRequest ImportDialog::request() const {
    ImportRequest r;
    r.kind = kind_->currentIndex() == 0 ? ImportRequest::Kind::Volume : ImportRequest::Kind::BuildingModel;
    r.file = file_->text().trimmed().toStdString();
    r.grid = grid_->currentText().trimmed().toStdString();
    r.layerName = uniqueName(name_->text().trimmed().toStdString());
    r.mode = static_cast<RenderMode>(mode_->currentData(Qt::UserRole).toInt());
    if (upAxis_->currentIndex() == 1) r.upAxis = importers::UpAxis::Z;
    if (upAxis_->currentIndex() == 2) r.upAxis = importers::UpAxis::Y;
    return r;
}

}  // namespace bauvox::app
