#include "viewer/MainWindow.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDialogButtonBox>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QSplitter>
#include <QStatusBar>
#include <QStyle>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <QVBoxLayout>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/Image.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "viewer/AnimationPanel.hpp"
#include "viewer/ImportController.hpp"
#include "viewer/PanelArea.hpp"
#include "viewer/RenderView.hpp"
#include "viewer/TimeBar.hpp"
#include "viewer/SceneDocument.hpp"
#include "viewer/SceneTree.hpp"
#include "viewer/panels/ModelPanel.hpp"

namespace bauvox::app {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxRecentFiles = 8;
const char* const kRecentKey = "recentScenes";
/// How often unsaved changes are written to the recovery file.
constexpr int kAutosaveIntervalMs = 60'000;

/// A toolbar icon drawn from a short text (the platform theme has no icons for "look along X").
QIcon letterIcon(const QString& text, const QColor& colour) {
    QPixmap pixmap(32, 32);
    pixmap.fill(Qt::transparent);
    QPainter p(&pixmap);
    p.setRenderHint(QPainter::Antialiasing);
    p.setPen(QPen(colour.darker(130), 2));
    p.setBrush(colour.lighter(170));
    p.drawRoundedRect(QRectF(2, 2, 28, 28), 6, 6);
    QFont f = p.font();
    f.setBold(true);
    f.setPixelSize(text.size() > 1 ? 12 : 18);
    p.setFont(f);
    p.setPen(colour.darker(180));
    p.drawText(QRectF(0, 0, 32, 32), Qt::AlignCenter, text);
    return QIcon(pixmap);
}

/// Camera icon for the snapshot action.
QIcon snapshotIcon() {
    QPixmap pixmap(32, 32);
    pixmap.fill(Qt::transparent);
    QPainter p(&pixmap);
    p.setRenderHint(QPainter::Antialiasing);
    p.setPen(QPen(QColor(60, 60, 60), 2));
    p.setBrush(QColor(200, 200, 210));
    p.drawRoundedRect(QRectF(3, 9, 26, 18), 4, 4);
    p.drawRect(QRectF(11, 5, 10, 5));
    p.setBrush(QColor(90, 120, 180));
    p.drawEllipse(QPointF(16, 18), 6, 6);
    return QIcon(pixmap);
}

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), document_(new SceneDocument(this)), controller_(new ImportController(*document_, this)) {
    setAcceptDrops(true);
    view_ = new RenderView(*document_, this);
    // The time bar runs under the view.
    auto* centre = new QWidget(this);
    auto* column = new QVBoxLayout(centre);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(0);
    column->addWidget(view_, 1);
    timeBar_ = new TimeBar(*document_, centre);
    column->addWidget(timeBar_);
    setCentralWidget(centre);
    connect(timeBar_, &TimeBar::upcomingTimeChanged, view_, &RenderView::setUpcomingTime);

    tree_ = new SceneTree(*document_);
    panels_ = new PanelArea(*document_, view_);
    auto* controls = new QSplitter(Qt::Vertical);
    controls->addWidget(tree_);
    controls->addWidget(panels_);
    controls->setStretchFactor(0, 1);
    controls->setStretchFactor(1, 3);
    controls->setSizes({300, 500});
    auto* dock = new QDockWidget(tr("Scene"), this);
    dock->setObjectName(QStringLiteral("sceneDock"));
    dock->setWidget(controls);
    dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
    dock->setMinimumWidth(380);
    addDockWidget(Qt::RightDockWidgetArea, dock);
    // The animation's keyframes, preview and export: a tab beside the scene's controls.
    animation_ = new AnimationPanel(*document_, *view_);
    animationDock_ = new QDockWidget(tr("Animation"), this);
    animationDock_->setObjectName(QStringLiteral("animationDock"));
    animationDock_->setWidget(animation_);
    animationDock_->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable | QDockWidget::DockWidgetClosable);
    addDockWidget(Qt::RightDockWidgetArea, animationDock_);
    tabifyDockWidget(dock, animationDock_);
    dock->raise();
    animation_->setDialogParent(this);
    connect(animation_, &AnimationPanel::errorOccurred, this, [this](const QString& title, const QString& message) { reportError(title, message); });
    connect(animation_, &AnimationPanel::statusMessage, this, [this](const QString& message) { statusBar()->showMessage(message, 6000); });

    connect(tree_, &SceneTree::groupSelected, panels_, &PanelArea::showGroup);
    if (auto* model = qobject_cast<ModelPanel*>(panels_->panel(ParameterGroup::Model))) {
        connect(model, &ModelPanel::frameBoxRequested, view_, &RenderView::frameBox);
        connect(view_, &RenderView::modelPartClicked, this, [this, model](int part) {
            // A click on the model shows what it is (the Model panel, the part selected); a
            // click beside it only clears the selection, the panel shown stays.
            if (part < 0) {
                model->selectPart(std::nullopt);
                return;
            }
            tree_->selectGroup(ParameterGroup::Model);
            if (!model->selectPart(static_cast<std::size_t>(part))) return;
            const auto mesh = document_->mesh();
            if (!mesh || static_cast<std::size_t>(part) >= mesh->parts.size()) return;
            const MeshPart& p = mesh->parts[static_cast<std::size_t>(part)];
            statusBar()->showMessage(tr("%1 selected: double-click frames it, right-click it in the Model panel for more")
                                         .arg(QString::fromStdString(p.name.empty() ? p.id : p.name)),
                                     8000);
        });
        connect(model, &ModelPanel::loadModelRequested, this, [this] {
            const QString file = QFileDialog::getOpenFileName(this, tr("Load a building model"), QString(),
                                                              fileFilterFor(ImportRequest::Kind::BuildingModel));
            if (file.isEmpty()) return;
            ImportRequest r;
            r.kind = ImportRequest::Kind::BuildingModel;
            r.file = file.toStdString();
            startImport(r);
        });
    }

    setRecoveryFolder(SceneRecovery::defaultFolder());
    auto* autosaveTimer = new QTimer(this);
    autosaveTimer->setInterval(kAutosaveIntervalMs);
    connect(autosaveTimer, &QTimer::timeout, this, &MainWindow::autosave);
    autosaveTimer->start();
    // Saved, opened or undone to the saved state: nothing left to recover.
    connect(document_, &SceneDocument::modifiedChanged, this, [this](bool modified) {
        if (!modified && recovery_) recovery_->discard();
    });

    probeLabel_ = new QLabel(this);
    probeLabel_->setMinimumWidth(200);
    frameLabel_ = new QLabel(this);
    progress_ = new QProgressBar(this);
    progress_->setRange(0, 1000);
    progress_->setMaximumWidth(200);
    progress_->setTextVisible(false);
    progress_->hide();
    statusBar()->addWidget(probeLabel_, 1);
    statusBar()->addPermanentWidget(progress_);
    statusBar()->addPermanentWidget(frameLabel_);
    connect(view_, &RenderView::probeTextChanged, probeLabel_, &QLabel::setText);
    connect(view_, &RenderView::frameRendered, this, [this](double ms, bool full, int reduction) {
        QString text = tr("%1 ms/frame (%2 frames/s)").arg(ms, 0, 'f', ms < 10 ? 1 : 0).arg(1000.0 / std::max(ms, 1e-3), 0, 'f', 1);
        if (!full && reduction > 1) text += tr(" · reduced ×%1").arg(reduction);
        frameLabel_->setText(text);
    });

    connect(document_, &SceneDocument::modifiedChanged, this, &MainWindow::updateTitle);
    connect(document_, &SceneDocument::sceneChanged, this, &MainWindow::updateTitle);

    controller_->setErrorReporter([this](const QString& title, const QString& message) { reportError(title, message); });
    controller_->setDialogParent(this);
    connect(controller_, &ImportController::taskStarted, this, &MainWindow::showTaskProgress);
    connect(controller_, &ImportController::idle, this, &MainWindow::idle);
    connect(controller_, &ImportController::modelImported, this, [this] { tree_->selectGroup(ParameterGroup::Model); });
    connect(tree_, &SceneTree::frameLayerRequested, view_, &RenderView::frameLayer);
    connect(controller_, &ImportController::layerImported, this, [this](std::size_t index, const QString& report) {
        tree_->selectGroup(ParameterGroup::Shader, index);
        announcedLayer_ = index;
        announceReport_ = report;
        announceImportedLayer();
    });
    // A volume file's layer is loaded after it is added: say where it is once it is there.
    connect(document_, &SceneDocument::dataChanged, this, &MainWindow::announceImportedLayer);

    createActions();
    resize(1280, 800);
    updateTitle();
}

MainWindow::~MainWindow() = default;

QString whereaboutsMessage(const QString& name, const Box3& box, const Box3& model, const QString& report) {
    const glm::dvec3 size = box.size(), centre = box.center();
    QString text = report.isEmpty() ? QString() : report + QStringLiteral(" · ");
    text += MainWindow::tr("\"%1\" spans %2 × %3 × %4 m around (%5, %6, %7)")
                .arg(name)
                .arg(size.x, 0, 'g', 3)
                .arg(size.y, 0, 'g', 3)
                .arg(size.z, 0, 'g', 3)
                .arg(centre.x, 0, 'f', 2)
                .arg(centre.y, 0, 'f', 2)
                .arg(centre.z, 0, 'f', 2);
    const bool overlaps = !model.empty() && box.max.x >= model.min.x && box.min.x <= model.max.x && box.max.y >= model.min.y &&
                          box.min.y <= model.max.y && box.max.z >= model.min.z && box.min.z <= model.max.z;
    if (!model.empty() && !overlaps) text += MainWindow::tr(", away from the model");
    text += MainWindow::tr("; F (View → Frame the selected layer) shows it");
    return text;
}

void MainWindow::announceImportedLayer() {
    if (!announcedLayer_) return;
    const std::size_t index = *announcedLayer_;
    if (index >= document_->scene().volumes.size()) {
        announcedLayer_.reset();
        return;
    }
    const auto box = document_->layerBounds(index);
    if (!box || box->empty()) {
        if (!announceReport_.isEmpty()) statusBar()->showMessage(announceReport_, 10000);
        return;  // still loading: said again when it is there
    }
    const Box3 model = document_->mesh() ? document_->mesh()->bounds() : Box3{};
    statusBar()->showMessage(
        whereaboutsMessage(QString::fromStdString(document_->scene().volumes[index].name), *box, model, announceReport_), 15000);
    announcedLayer_.reset();
}  // the controller, a child, cancels and waits for its work

void MainWindow::setErrorReporter(std::function<void(const QString&, const QString&)> reporter) {
    reporter_ = std::move(reporter);
    // Collected errors (tests, --screenshot) come without progress dialogs.
    controller_->setDialogParent(reporter_ ? nullptr : this);
    animation_->setDialogParent(reporter_ ? nullptr : this);
}

void MainWindow::reportError(const QString& title, const QString& message) {
    if (reporter_) reporter_(title, message);
    else QMessageBox::warning(this, title, message);
}

void MainWindow::createActions() {
    QStyle* s = style();
    // ------------------------------------------------------------ File
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* newAction = file->addAction(s->standardIcon(QStyle::SP_FileIcon), tr("&New scene"), this, [this] {
        if (maybeSave()) newScene();
    });
    newAction->setShortcut(QKeySequence::New);
    QAction* openAction = file->addAction(s->standardIcon(QStyle::SP_DialogOpenButton), tr("&Open scene…"), this, [this] {
        if (!maybeSave()) return;
        const QString f = QFileDialog::getOpenFileName(this, tr("Open a scene"), QString(), tr("bauvox scenes (*.json);;All files (*)"));
        if (!f.isEmpty()) openScene(f.toStdString());
    });
    openAction->setShortcut(QKeySequence::Open);
    recentMenu_ = file->addMenu(tr("Open &recent"));
    updateRecentMenu();
    QAction* saveAction = file->addAction(s->standardIcon(QStyle::SP_DialogSaveButton), tr("&Save scene"), this, &MainWindow::save);
    saveAction->setShortcut(QKeySequence::Save);
    QAction* saveAsAction = file->addAction(tr("Save scene &as…"), this, [this] {
        QString f = QFileDialog::getSaveFileName(this, tr("Save the scene"), QString(), tr("bauvox scenes (*.json)"));
        if (f.isEmpty()) return;
        if (!f.endsWith(QStringLiteral(".json"))) f += QStringLiteral(".json");
        saveAs(f.toStdString());
    });
    saveAsAction->setShortcut(QKeySequence::SaveAs);
    file->addSeparator();
    QAction* modelAction = file->addAction(letterIcon(QStringLiteral("M"), QColor(150, 120, 80)), tr("Load building &model…"), this, [this] {
        const QString f = QFileDialog::getOpenFileName(this, tr("Load a building model"), QString(),
                                                       fileFilterFor(ImportRequest::Kind::BuildingModel));
        if (f.isEmpty()) return;
        ImportRequest r;
        r.kind = ImportRequest::Kind::BuildingModel;
        r.file = f.toStdString();
        startImport(r);
    });
    modelAction->setShortcut(Qt::CTRL | Qt::Key_M);
    QAction* importAction = file->addAction(letterIcon(QStringLiteral("V+"), QColor(60, 140, 90)), tr("&Import volume…"), this,
                                            [this] { openImportDialog(); });
    importAction->setShortcut(Qt::CTRL | Qt::Key_I);
    // Trust is the user's to give, for this session only: a scene file cannot grant it (it is as
    // untrusted as the files it names), and a setting kept across sessions would be forgotten.
    trustedReads_ = file->addAction(tr("Read files in this process (&trusted)"));
    trustedReads_->setCheckable(true);
    trustedReads_->setChecked(importers::trustedReads());
    trustedReads_->setToolTip(tr("Faster reads without the limited reader process. A damaged file can then take the viewer down: "
                                 "only for files you made or trust. VTK's mesh readers stay in the reader process."));
    trustedReads_->setStatusTip(trustedReads_->toolTip());
    connect(trustedReads_, &QAction::toggled, this, [](bool on) { importers::setTrustedReads(on); });
    file->addSeparator();
    QAction* snapshotAction = file->addAction(snapshotIcon(), tr("Snapshot to &PNG…"), this, &MainWindow::openSnapshotDialog);
    snapshotAction->setShortcut(Qt::CTRL | Qt::SHIFT | Qt::Key_P);
    file->addAction(tr("Export &animation…"), animation_, &AnimationPanel::openExportDialog);
    file->addSeparator();
    QAction* quitAction = file->addAction(tr("&Quit"), this, &QWidget::close);
    quitAction->setShortcut(QKeySequence::Quit);

    // ------------------------------------------------------------ Edit
    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = document_->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setShortcut(QKeySequence::Undo);
    undo->setIcon(s->standardIcon(QStyle::SP_ArrowBack));
    QAction* redo = document_->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setShortcuts({QKeySequence::Redo, QKeySequence(Qt::CTRL | Qt::Key_Y)});
    redo->setIcon(s->standardIcon(QStyle::SP_ArrowForward));
    edit->addAction(undo);
    edit->addAction(redo);
    edit->addSeparator();
    edit->addAction(tr("Remove the selected layer"), this, [this] {
        if (const auto g = tree_->selectedGroup(); g && isLayerGroup(g->first)) tree_->removeLayer(g->second);
    });
    edit->addAction(tr("New derived layer from the selected layer"), this, [this] {
        if (const auto g = tree_->selectedGroup(); g && isLayerGroup(g->first)) tree_->addDerivedLayer(g->second);
    });

    // ------------------------------------------------------------ View
    QMenu* viewMenu = menuBar()->addMenu(tr("&View"));
    QAction* reset = viewMenu->addAction(s->standardIcon(QStyle::SP_BrowserReload), tr("&Reset view"), view_, &RenderView::resetView);
    reset->setShortcut(Qt::Key_Home);
    viewMenu->addAction(tr("View &all"), view_, &RenderView::viewAll)->setShortcut(Qt::CTRL | Qt::Key_0);
    viewMenu->addAction(tr("&Frame the selected layer"), this, [this] {
        if (const auto g = tree_->selectedGroup(); g && isLayerGroup(g->first)) view_->frameLayer(g->second);
    })->setShortcut(Qt::Key_F);
    viewMenu->addSeparator();
    QAction* axisActions[3];
    const QColor axisColours[3] = {QColor(200, 60, 60), QColor(60, 160, 70), QColor(60, 90, 210)};
    for (int axis = 0; axis < 3; ++axis) {
        const QString name = QString(QChar('X' + axis));
        axisActions[axis] = viewMenu->addAction(letterIcon(name, axisColours[axis]), tr("Look along %1 (again: from the other side)").arg(name),
                                                view_, [this, axis] { view_->viewAlongAxis(axis); });
        axisActions[axis]->setShortcut(QKeySequence(Qt::Key_X + axis));
        // Only while the view has focus, so typing "x" in a panel's field stays typing.
        axisActions[axis]->setShortcutContext(Qt::WidgetWithChildrenShortcut);
        view_->addAction(axisActions[axis]);
    }
    viewMenu->addSeparator();
    const QString clipNames[3] = {QStringLiteral("X"), QStringLiteral("Y"), QStringLiteral("Z")};
    for (int axis = 0; axis < 3; ++axis) {
        QAction* a = viewMenu->addAction(tr("Align the clip plane with %1").arg(clipNames[axis]), view_, [this, axis] { view_->alignClipPlane(axis); });
        a->setShortcut(QKeySequence(Qt::SHIFT | (Qt::Key_X + axis)));
        a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
        view_->addAction(a);
    }
    QAction* resetClip = viewMenu->addAction(tr("Reset the clip plane"), view_, &RenderView::resetClipPlane);
    resetClip->setShortcut(QKeySequence(Qt::SHIFT | Qt::Key_R));
    resetClip->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    view_->addAction(resetClip);
    viewMenu->addSeparator();
    viewMenu->addAction(tr("Add camera &keyframe"), this, [this] {
        animationDock_->show();
        animationDock_->raise();
        animation_->addCameraKeyframe();
    })->setShortcut(Qt::CTRL | Qt::Key_K);
    viewMenu->addAction(tr("&Preview the animation (again: stop)"), this, [this] {
        if (animation_->isPreviewing()) animation_->stopPreview();
        else animation_->startPreview();
    });
    viewMenu->addAction(animationDock_->toggleViewAction());
    viewMenu->addSeparator();
    QAction* axes = viewMenu->addAction(tr("Show the axes"));
    axes->setCheckable(true);
    axes->setChecked(view_->axesShown());
    connect(axes, &QAction::toggled, view_, &RenderView::setAxesShown);
    QAction* reduced = viewMenu->addAction(tr("Reduced quality while interacting"));
    reduced->setCheckable(true);
    reduced->setChecked(view_->reducedWhileInteracting());
    connect(reduced, &QAction::toggled, view_, &RenderView::setReducedWhileInteracting);

    // ------------------------------------------------------------ Help
    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("Mouse and &keys"), this, &MainWindow::showControls)->setShortcut(QKeySequence::HelpContents);
    help->addAction(tr("&About bauvox"), this, [this] {
        QMessageBox::about(this, tr("About bauvox"),
                           tr("<b>bauvox</b> %1<br>Building models with registered 3D measurement and simulation data, "
                              "ray-cast in OpenGL 4.5.")
                               .arg(QStringLiteral(BAUVOX_VERSION)));
    });

    QToolBar* bar = addToolBar(tr("Main"));
    bar->setObjectName(QStringLiteral("mainToolbar"));
    bar->setIconSize(QSize(24, 24));
    bar->addAction(openAction);
    bar->addAction(saveAction);
    bar->addAction(snapshotAction);
    bar->addSeparator();
    bar->addAction(undo);
    bar->addAction(redo);
    bar->addSeparator();
    bar->addAction(modelAction);
    bar->addAction(importAction);
    bar->addSeparator();
    bar->addAction(reset);
    for (QAction* a : axisActions) bar->addAction(a);
}

void MainWindow::showControls() {
    QMessageBox::information(
        this, tr("Mouse and keys"),
        tr("<table>"
           "<tr><td><b>Left drag</b></td><td>orbit about the centre of the view</td></tr>"
           "<tr><td><b>Middle drag</b></td><td>pan</td></tr>"
           "<tr><td><b>Right drag, wheel</b></td><td>zoom</td></tr>"
           "<tr><td><b>X, Y, Z</b></td><td>look along an axis; again: from the other side</td></tr>"
           "<tr><td><b>Home</b></td><td>reset the view; Ctrl+0 shows everything</td></tr>"
           "<tr><td><b>Ctrl (hold)</b></td><td>show the light; Ctrl + left drag turns it</td></tr>"
           "<tr><td><b>Shift (hold)</b></td><td>show the clip plane; Shift + left drag turns it, Shift + middle drag "
           "slides it; Shift + X, Y, Z aligns it (again: flipped); Shift + R resets it</td></tr>"
           "<tr><td><b>Transfer function</b></td><td>click: add a knot and drag it; right-click: remove; "
           "double-click a colour knot: choose its colour</td></tr>"
           "<tr><td><b>Files</b></td><td>drop a scene, a model or a volume onto the window</td></tr>"
           "</table>"));
}

void MainWindow::updateTitle() {
    const Scene& scene = document_->scene();
    QString name = document_->filePath().empty() ? tr("untitled") : QString::fromStdString(document_->filePath().filename().string());
    if (!scene.name.empty()) name = QString::fromStdString(scene.name) + QStringLiteral(" — ") + name;
    setWindowTitle(name + QStringLiteral("[*] — bauvox"));
    setWindowModified(document_->isModified());
}

QStringList MainWindow::recentFiles() const { return QSettings().value(kRecentKey).toStringList(); }

void MainWindow::addRecentFile(const fs::path& file) {
    QStringList files = recentFiles();
    const QString path = QString::fromStdString(fs::absolute(file).lexically_normal().string());
    files.removeAll(path);
    files.prepend(path);
    while (files.size() > kMaxRecentFiles) files.removeLast();
    QSettings().setValue(kRecentKey, files);
    updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
    if (!recentMenu_) return;
    recentMenu_->clear();
    const QStringList files = recentFiles();
    for (const QString& f : files) {
        recentMenu_->addAction(f, this, [this, f] {
            if (maybeSave()) openScene(f.toStdString());
        });
    }
    recentMenu_->setEnabled(!files.isEmpty());
}

bool MainWindow::maybeSave() {
    if (!document_->isModified()) return true;
    const auto answer = QMessageBox::question(this, tr("Unsaved changes"), tr("The scene has unsaved changes. Save them first?"),
                                              QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    if (answer == QMessageBox::Cancel) return false;
    if (answer == QMessageBox::Save) return save();
    return true;
}

void MainWindow::newScene() { document_->reset(Scene{}, {}); }

bool MainWindow::openScene(const fs::path& file) {
    if (!controller_->openScene(file)) return false;
    addRecentFile(file);
    return true;
}

bool MainWindow::save() {
    if (document_->filePath().empty()) {
        QString f = QFileDialog::getSaveFileName(this, tr("Save the scene"), QString(), tr("bauvox scenes (*.json)"));
        if (f.isEmpty()) return false;
        if (!f.endsWith(QStringLiteral(".json"))) f += QStringLiteral(".json");
        return saveAs(f.toStdString());
    }
    return saveAs(document_->filePath());
}

bool MainWindow::saveAs(const fs::path& file) {
    try {
        document_->save(fs::absolute(file).lexically_normal());
    } catch (const Error& e) {
        reportError(tr("Save scene"), QString::fromStdString(e.what()));
        return false;
    }
    addRecentFile(file);
    updateTitle();
    statusBar()->showMessage(tr("Saved %1").arg(QString::fromStdString(file.string())), 4000);
    return true;
}

QImage MainWindow::grabWindow() {
    // QWidget::grab() draws the view's GL image but not what QPainter adds over it in paintGL; the
    // view's own framebuffer has both, so it is laid over the grabbed window.
    QImage image = grab().toImage();
    QPainter painter(&image);
    painter.drawImage(QRect(view_->mapTo(this, QPoint(0, 0)), view_->size()), view_->grabCompleteFrame());
    return image;
}

bool MainWindow::isBusy() const { return controller_->isBusy(); }

void MainWindow::showTaskProgress(BackgroundTask* task) {
    progress_->setValue(0);
    progress_->show();
    connect(task, &BackgroundTask::progress, this, [this, task](double fraction, const QString& stage) {
        progress_->setValue(static_cast<int>(fraction * 1000.0));
        progress_->setToolTip(task->title() + QStringLiteral(" — ") + stage);
    });
    // The controller, connected first, has forgotten the task by now.
    connect(task, &BackgroundTask::finished, this, [this] {
        if (!controller_->isWorking()) progress_->hide();
    });
}

void MainWindow::startImport(const ImportRequest& request) {
    autosave();  // an import that goes wrong must not cost the changes made before it
    controller_->startImport(request);
}

void MainWindow::setRecoveryFolder(const fs::path& folder) {
    recovery_.reset();
    try {
        recovery_ = std::make_unique<SceneRecovery>(folder);
    } catch (const Error& e) {
        statusBar()->showMessage(tr("No autosave: %1").arg(QString::fromStdString(e.what())));
    }
}

void MainWindow::autosave() {
    if (!recovery_) return;
    if (!document_->isModified()) {
        recovery_->discard();
        return;
    }
    try {
        recovery_->save(document_->scene(), document_->filePath());
    } catch (const Error& e) {
        statusBar()->showMessage(tr("Autosave failed: %1").arg(QString::fromStdString(e.what())), 8000);
    }
}

void MainWindow::setRecoveryPrompt(std::function<bool(const QString&)> prompt) { recoveryPrompt_ = std::move(prompt); }

bool MainWindow::offerRecovery() {
    if (!recovery_) return false;
    const std::vector<SceneRecovery::Orphan> orphans = recovery_->orphans();
    if (orphans.empty()) return false;
    const SceneRecovery::Orphan& orphan = orphans.front();
    const QString scene = orphan.sceneFile.empty() ? tr("a new scene that was never saved")
                                                    : QString::fromStdString(orphan.sceneFile.string());
    const QString question = tr("bauvox ended without closing %1 (%n layer(s)). Its unsaved changes were autosaved at %2.\n\n"
                                "Restore them? If not, the autosave is deleted.", nullptr, static_cast<int>(orphan.layers))
                                 .arg(scene, QString::fromStdString(orphan.savedAt));
    const bool restore = recoveryPrompt_ ? recoveryPrompt_(question)
                                         : QMessageBox::question(this, tr("Restore unsaved changes"), question,
                                                                 QMessageBox::Yes | QMessageBox::No, QMessageBox::Yes) == QMessageBox::Yes;
    if (!restore) {
        SceneRecovery::forget(orphan);
        return false;
    }
    Scene recovered;
    try {
        recovered = SceneRecovery::read(orphan);
    } catch (const Error& e) {
        reportError(tr("Restore unsaved changes"), QString::fromStdString(e.what()));
        return false;
    }
    document_->reset(std::move(recovered), orphan.sceneFile);
    document_->markUnsaved();
    // This session holds it now; the orphan goes only once it is safe here.
    autosave();
    SceneRecovery::forget(orphan);
    controller_->loadMissingData();
    statusBar()->showMessage(tr("Restored the unsaved changes autosaved at %1").arg(QString::fromStdString(orphan.savedAt)), 8000);
    return true;
}

void MainWindow::openImportDialog(const fs::path& file) {
    std::vector<std::string> names;
    for (const VolumeLayer& l : document_->scene().volumes) names.push_back(l.name);
    // A measurement's volume goes beside the scene (or, for an unsaved scene, beside the input).
    ImportDialog dialog(names, document_->filePath().empty() ? fs::path() : document_->filePath().parent_path(), this);
    const auto model = document_->mesh();
    dialog.setModelRooms(model.get());  // its rooms are offered as the grid box
    if (!file.empty()) dialog.setFile(file);
    if (dialog.exec() == QDialog::Accepted) startImport(dialog.request());
}

bool MainWindow::saveSnapshot(const fs::path& file, int width, int height) {
    try {
        writePng(view_->renderImage(width, height), file);
    } catch (const Error& e) {
        reportError(tr("Snapshot"), QString::fromStdString(e.what()));
        return false;
    }
    statusBar()->showMessage(tr("Snapshot written to %1").arg(QString::fromStdString(file.string())), 5000);
    return true;
}

void MainWindow::openSnapshotDialog() {
    QDialog dialog(this);
    dialog.setWindowTitle(tr("Snapshot to PNG"));
    auto* form = new QFormLayout(&dialog);
    auto* path = new QLineEdit(&dialog);
    const fs::path base = document_->filePath().empty() ? fs::current_path() / "snapshot.png" : document_->filePath().parent_path() / (document_->filePath().stem().string() + ".png");
    path->setText(QString::fromStdString(base.string()));
    auto* browse = new QPushButton(tr("Browse…"), &dialog);
    auto* row = new QHBoxLayout;
    row->addWidget(path, 1);
    row->addWidget(browse);
    form->addRow(tr("File"), row);
    connect(browse, &QPushButton::clicked, &dialog, [&] {
        const QString f = QFileDialog::getSaveFileName(&dialog, tr("Snapshot file"), path->text(), tr("PNG images (*.png)"));
        if (!f.isEmpty()) path->setText(f);
    });
    auto* width = new QSpinBox(&dialog);
    auto* height = new QSpinBox(&dialog);
    for (QSpinBox* b : {width, height}) {
        b->setRange(1, 16384);
        b->setSuffix(tr(" px"));
    }
    width->setValue(view_->width());
    height->setValue(view_->height());
    auto* sizeRow = new QHBoxLayout;
    sizeRow->addWidget(width);
    sizeRow->addWidget(new QLabel(QStringLiteral("×"), &dialog));
    sizeRow->addWidget(height);
    auto* sceneSize = new QPushButton(tr("scene's size"), &dialog);
    sizeRow->addWidget(sceneSize);
    connect(sceneSize, &QPushButton::clicked, &dialog, [&] {
        width->setValue(document_->scene().render.width);
        height->setValue(document_->scene().render.height);
    });
    form->addRow(tr("Size"), sizeRow);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Save | QDialogButtonBox::Cancel, &dialog);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    if (dialog.exec() != QDialog::Accepted) return;
    QString f = path->text().trimmed();
    if (!f.endsWith(QStringLiteral(".png"), Qt::CaseInsensitive)) f += QStringLiteral(".png");
    saveSnapshot(f.toStdString(), width->value(), height->value());
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (!maybeSave()) {
        event->ignore();
        return;
    }
    controller_->cancelAll();
    recovery_.reset();  // closed cleanly: the autosave is no longer needed
    event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
    if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
    std::vector<fs::path> files;
    for (const QUrl& url : event->mimeData()->urls()) {
        if (url.isLocalFile()) files.emplace_back(url.toLocalFile().toStdString());
    }
    event->acceptProposedAction();
    openFiles(files);
}

void MainWindow::openFiles(const std::vector<fs::path>& files) {
    for (const fs::path& file : files) {
        if (file.extension() == ".json") {
            if (maybeSave()) openScene(file);
        } else {
            openImportDialog(file);
        }
    }
}

}  // namespace bauvox::app
