#include "viewer/AnimationPanel.hpp"

#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "AnimationExport.hpp"
#include "bauvox/core/Error.hpp"
#include "viewer/BackgroundTask.hpp"
#include "viewer/RenderView.hpp"
#include "viewer/SceneDocument.hpp"

namespace bauvox::app {

namespace fs = std::filesystem;

namespace {

CameraView viewOf(const Camera& camera) { return CameraView{camera.position, camera.target, camera.up, camera.fovYDegrees}; }

QString describe(const Animation& animation, const KeyRow& row) {
    switch (row.kind) {
        case KeyRow::Kind::Camera: {
            const CameraView& v = animation.camera[row.index].view;
            return AnimationPanel::tr("camera at (%1, %2, %3), fov %4°")
                .arg(v.position.x, 0, 'f', 2)
                .arg(v.position.y, 0, 'f', 2)
                .arg(v.position.z, 0, 'f', 2)
                .arg(v.fovYDegrees, 0, 'g', 3);
        }
        case KeyRow::Kind::Time: return AnimationPanel::tr("scene time %1").arg(animation.time[row.index].value, 0, 'g', 6);
    }
    return {};
}

}  // namespace

AnimationPanel::AnimationPanel(SceneDocument& document, RenderView& view, QWidget* parent)
    : QWidget(parent), document_(document), view_(view) {
    auto* column = new QVBoxLayout(this);
    table_ = new QTableWidget(0, 2, this);
    table_->setHorizontalHeaderLabels({tr("Video time (s)"), tr("Key")});
    table_->horizontalHeader()->setStretchLastSection(true);
    table_->verticalHeader()->hide();
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    table_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
    table_->setToolTip(tr("Double-click a video time to change it"));
    column->addWidget(table_, 1);

    auto* addRow = new QHBoxLayout;
    addRow->addWidget(new QLabel(tr("at"), this));
    at_ = new QDoubleSpinBox(this);
    at_->setRange(schema::kKeyframeTime.min, schema::kKeyframeTime.max);
    at_->setDecimals(2);
    at_->setSingleStep(0.5);
    at_->setSuffix(tr(" s"));
    at_->setToolTip(tr("The video time of the next keyframe (by default %1 s after the last)").arg(kKeyframeSpacing));
    addRow->addWidget(at_);
    add_ = new QPushButton(tr("Add camera keyframe"), this);
    add_->setToolTip(tr("Records the view's camera at this video time (and the scene's time when layers have time steps)"));
    addRow->addWidget(add_, 1);
    remove_ = new QPushButton(tr("Delete"), this);
    addRow->addWidget(remove_);
    column->addLayout(addRow);

    auto* lengthRow = new QHBoxLayout;
    lengthRow->addWidget(new QLabel(tr("fps"), this));
    fps_ = new QSpinBox(this);
    fps_->setRange(static_cast<int>(schema::kAnimationFps.min), static_cast<int>(schema::kAnimationFps.max));
    lengthRow->addWidget(fps_);
    length_ = new QLabel(this);
    lengthRow->addWidget(length_, 1);
    column->addLayout(lengthRow);

    auto* playRow = new QHBoxLayout;
    play_ = new QPushButton(tr("Preview"), this);
    play_->setCheckable(true);
    play_->setToolTip(tr("Plays the animation in the view at its fps; press again to stop and get your view back"));
    playRow->addWidget(play_);
    export_ = new QPushButton(tr("Export animation…"), this);
    playRow->addWidget(export_);
    column->addLayout(playRow);

    connect(add_, &QPushButton::clicked, this, [this] { addCameraKeyframe(); });
    connect(remove_, &QPushButton::clicked, this, [this] {
        const int row = table_->currentRow();
        if (row >= 0) removeKey(row);
    });
    connect(table_, &QTableWidget::itemSelectionChanged, this, [this] { remove_->setEnabled(table_->currentRow() >= 0); });
    connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (refreshing_ || item->column() != 0) return;
        // Applied after the table's own handling: the edit rebuilds the rows (and deletes @p item).
        QTimer::singleShot(0, this, [this, row = item->row(), text = item->text()] {
            bool ok = false;
            const double at = text.toDouble(&ok);
            if (!ok) {
                emit errorOccurred(tr("Keyframe time"), tr("\"%1\" is not a time in seconds").arg(text));
                refresh(true);
                return;
            }
            if (!setKeyTime(row, at)) refresh(true);
        });
    });
    connect(fps_, &QSpinBox::editingFinished, this, [this] {
        const auto& animation = document_.scene().animation;
        if (!animation || animation->fps == fps_->value()) return;
        try {
            Animation changed = withFps(*animation, fps_->value());
            coverKeys(changed);
            setAnimation(tr("Animation frame rate"), changed);
        } catch (const Error& e) {
            emit errorOccurred(tr("Animation frame rate"), QString::fromStdString(e.what()));
            refresh(true);
        }
    });
    connect(play_, &QPushButton::toggled, this, [this](bool on) {
        if (on && !isPreviewing()) startPreview();
        else if (!on && isPreviewing()) stopPreview();
    });
    connect(export_, &QPushButton::clicked, this, &AnimationPanel::openExportDialog);
    connect(&previewTimer_, &QTimer::timeout, this, &AnimationPanel::previewTick);
    connect(&document_, &SceneDocument::sceneChanged, this, [this] { refresh(); });
    connect(&document_, &SceneDocument::documentReset, this, &AnimationPanel::stopPreview);
    // Moving the view while the preview plays takes the view back (the preview never moves the
    // document's camera, so this is the user).
    connect(&document_, &SceneDocument::cameraChanged, this, [this] {
        if (isPreviewing()) stopPreview();
    });
    refresh(true);
}

AnimationPanel::~AnimationPanel() = default;

std::vector<KeyRow> AnimationPanel::rows() const {
    const auto& animation = document_.scene().animation;
    return animation ? keyRows(*animation) : std::vector<KeyRow>{};
}

void AnimationPanel::refresh(bool force) {
    const auto& animation = document_.scene().animation;
    // Most scene changes (the camera while dragging) leave the animation alone.
    if (!force && shown_ && *shown_ == animation) return;
    shown_ = animation;
    refreshing_ = true;
    const std::vector<KeyRow> list = rows();
    const int current = table_->currentRow();
    table_->setRowCount(static_cast<int>(list.size()));
    for (std::size_t i = 0; i < list.size(); ++i) {
        auto* time = new QTableWidgetItem(QString::number(list[i].at, 'g', 10));
        time->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        auto* what = new QTableWidgetItem(describe(*animation, list[i]));
        what->setFlags(what->flags() & ~Qt::ItemIsEditable);
        table_->setItem(static_cast<int>(i), 0, time);
        table_->setItem(static_cast<int>(i), 1, what);
    }
    if (current >= 0 && current < table_->rowCount()) table_->selectRow(current);
    remove_->setEnabled(table_->currentRow() >= 0);
    // The next free time follows the keys.
    at_->setValue(nextFreeTime(animation));
    const int fps = animation ? animation->fps : static_cast<int>(schema::kAnimationFps.defaultValue);
    fps_->setValue(fps);
    fps_->setEnabled(animation.has_value());
    if (animation) {
        length_->setText(tr("%n frame(s), %1 s", nullptr, static_cast<int>(animation->frameCount))
                             .arg(static_cast<double>(animation->frameCount) / animation->fps, 0, 'g', 4));
    } else {
        length_->setText(tr("no animation yet"));
    }
    play_->setEnabled(animation.has_value());
    export_->setEnabled(animation.has_value());
    refreshing_ = false;
}

bool AnimationPanel::sceneHasTimeSteps() const {
    for (std::size_t i = 0; i < document_.scene().volumes.size(); ++i) {
        const auto grid = document_.layerGrid(i);
        if (grid && grid->timeStepCount > 1) return true;
    }
    return false;
}

void AnimationPanel::setAnimation(const QString& text, const Animation& animation) {
    document_.edit(text, [&](Scene& s) { s.animation = animation; });
}

bool AnimationPanel::addCameraKeyframe(std::optional<double> at) {
    const double time = at ? *at : at_->value();
    const std::optional<double> sceneTime = sceneHasTimeSteps() ? std::optional<double>(document_.scene().time.current) : std::nullopt;
    try {
        setAnimation(tr("Add camera keyframe"), withCameraKey(document_.scene().animation, time, viewOf(view_.currentCamera()), sceneTime));
    } catch (const Error& e) {
        emit errorOccurred(tr("Add camera keyframe"), QString::fromStdString(e.what()));
        return false;
    }
    emit statusMessage(tr("Camera keyframe at %1 s").arg(time));
    return true;
}

void AnimationPanel::removeKey(int row) {
    const std::vector<KeyRow> list = rows();
    if (row < 0 || static_cast<std::size_t>(row) >= list.size()) return;
    setAnimation(tr("Delete keyframe"), withoutKey(*document_.scene().animation, list[static_cast<std::size_t>(row)]));
}

bool AnimationPanel::setKeyTime(int row, double at) {
    const std::vector<KeyRow> list = rows();
    if (row < 0 || static_cast<std::size_t>(row) >= list.size()) return false;
    try {
        setAnimation(tr("Keyframe time"), withKeyTime(*document_.scene().animation, list[static_cast<std::size_t>(row)], at));
    } catch (const Error& e) {
        emit errorOccurred(tr("Keyframe time"), QString::fromStdString(e.what()));
        return false;
    }
    return true;
}

void AnimationPanel::showPreviewFrame(long long frame) {
    if (!preview_) {
        const auto& animation = document_.scene().animation;
        if (!animation) {
            emit errorOccurred(tr("Preview"), tr("the scene has no animation: add a camera keyframe first"));
            return;
        }
        // As `bauvox animate`: the scene's camera (or the framed one) and time where no key moves them.
        preview_ = Preview{*animation, view_.currentCamera(), document_.scene().time.current, 0};
    }
    preview_->frame = frame;
    view_.setAnimationFrame(frameState(preview_->animation, preview_->baseCamera, preview_->baseTime, frame));
}

void AnimationPanel::startPreview() {
    stopPreview();
    showPreviewFrame(0);
    if (!preview_) {
        play_->setChecked(false);
        return;
    }
    previewTimer_.setInterval(std::max(1, static_cast<int>(std::lround(1000.0 / preview_->animation.fps))));
    previewTimer_.start();
    play_->setChecked(true);
}

void AnimationPanel::previewTick() {
    if (!preview_) return;
    if (preview_->frame + 1 >= preview_->animation.frameCount) {
        stopPreview();
        emit statusMessage(tr("Preview finished"));
        return;
    }
    showPreviewFrame(preview_->frame + 1);
}

void AnimationPanel::stopPreview() {
    previewTimer_.stop();
    if (preview_) {
        preview_.reset();
        view_.setAnimationFrame(std::nullopt);
    }
    play_->setChecked(false);
}

BackgroundTask* AnimationPanel::startExport(const std::string& output, int width, int height) {
    const QString title = tr("Export animation");
    const Scene& scene = document_.scene();
    if (!scene.animation) {
        emit errorOccurred(title, tr("the scene has no animation: add a camera keyframe first"));
        return nullptr;
    }
    AnimationOutput target;
    try {
        target = parseAnimationOutput(output);
    } catch (const Error& e) {
        emit errorOccurred(title, QString::fromStdString(e.what()));
        return nullptr;
    }
    const int w = width > 0 ? width : scene.render.width;
    const int h = height > 0 ? height : scene.render.height;
    try {
        checkAnimationSize(target, w, h);
    } catch (const Error& e) {
        emit errorOccurred(title, QString::fromStdString(e.what()));
        return nullptr;
    }
    // The worker gets its own copy: the user may go on editing while it renders.
    Scene copy = scene;
    auto work = [copy = std::move(copy), target, w, h](const ProgressCallback& progress) {
        // Reading the files is the first tenth, the frames the rest.
        const AnimationFrames frames = prepareAnimation(copy, *copy.animation, w, h, [&](double f, std::string_view stage) {
            return progress(0.1 * f, stage);
        });
        writeAnimation(frames, target, 0, frames.animation.frameCount - 1, false,
                       [&](double f, std::string_view stage) { return progress(0.1 + 0.9 * f, stage); });
    };
    auto* task = new BackgroundTask(tr("Exporting the animation to %1").arg(QString::fromStdString(fs::path(output).filename().string())),
                                    std::move(work), dialogParent_);
    const QString file = QString::fromStdString(output);
    connect(task, &BackgroundTask::failed, this, [this, title](const QString& message) { emit errorOccurred(title, message); });
    connect(task, &BackgroundTask::succeeded, this, [this, file] { emit statusMessage(tr("Animation written to %1").arg(file)); });
    connect(task, &BackgroundTask::cancelled, this, [this] { emit statusMessage(tr("Animation export cancelled")); });
    return task;
}

void AnimationPanel::openExportDialog() {
    if (!document_.scene().animation) {
        emit errorOccurred(tr("Export animation"), tr("the scene has no animation: add a camera keyframe first"));
        return;
    }
    QDialog dialog(this);
    dialog.setWindowTitle(tr("Export animation"));
    auto* form = new QFormLayout(&dialog);
    auto* path = new QLineEdit(&dialog);
    const fs::path scene = document_.filePath();
    const fs::path base = scene.empty() ? fs::current_path() / "animation.mp4" : scene.parent_path() / (scene.stem().string() + ".mp4");
    path->setText(QString::fromStdString(base.string()));
    path->setToolTip(tr("OUT.mp4: an H.264 video; OUT_%04d.png: one PNG per frame, %04d the frame number"));
    auto* browse = new QPushButton(tr("Browse…"), &dialog);
    auto* row = new QHBoxLayout;
    row->addWidget(path, 1);
    row->addWidget(browse);
    form->addRow(tr("File"), row);
    connect(browse, &QPushButton::clicked, &dialog, [&] {
        const QString f = QFileDialog::getSaveFileName(&dialog, tr("Animation file"), path->text(),
                                                       tr("MP4 video (*.mp4);;PNG sequence (*.png)"));
        if (f.isEmpty()) return;
        // A PNG sequence needs its frame number in the name.
        if (f.endsWith(QStringLiteral(".png"), Qt::CaseInsensitive) && !f.contains(QLatin1Char('%'))) {
            path->setText(f.left(f.size() - 4) + QStringLiteral("_%04d.png"));
        } else {
            path->setText(f);
        }
    });
    auto* width = new QSpinBox(&dialog);
    auto* height = new QSpinBox(&dialog);
    for (QSpinBox* b : {width, height}) {
        b->setRange(2, 16384);
        b->setSuffix(tr(" px"));
    }
    width->setValue(document_.scene().render.width);
    height->setValue(document_.scene().render.height);
    auto* sizeRow = new QHBoxLayout;
    sizeRow->addWidget(width);
    sizeRow->addWidget(new QLabel(QStringLiteral("×"), &dialog));
    sizeRow->addWidget(height);
    form->addRow(tr("Size"), sizeRow);
    const Animation& animation = *document_.scene().animation;
    form->addRow(new QLabel(tr("%n frame(s) at %1 frames/s, rendered as `bauvox animate` renders them", nullptr,
                               static_cast<int>(animation.frameCount))
                                .arg(animation.fps),
                            &dialog));
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Save | QDialogButtonBox::Cancel, &dialog);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    if (dialog.exec() != QDialog::Accepted) return;
    startExport(path->text().trimmed().toStdString(), width->value(), height->value());
}

}  // namespace bauvox::app
