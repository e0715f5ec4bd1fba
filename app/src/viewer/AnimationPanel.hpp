#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <QPointer>
#include <QString>
#include <QTimer>
#include <QWidget>

#include "bauvox/core/Animation.hpp"
#include "bauvox/core/Camera.hpp"
#include "viewer/AnimationKeys.hpp"

class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace bauvox::app {

class BackgroundTask;
class RenderView;
class SceneDocument;

/// The Animation dock: records the scene's `animation` keyframes from the view, lists them (video
/// time, what) for deleting and retiming, previews the animation in the view and exports it.
///
/// Every change of the keys is one undo step on the document (SceneDocument::edit), so saving and
/// `bauvox animate` see it. The preview steps the video time at the animation's fps and shows each
/// frame through RenderView::setAnimationFrame with the core's frameState (the evaluation `bauvox
/// animate` uses); stopping shows the document's camera again. The export renders headless through
/// AnimationExport, the code `bauvox animate` runs, on a worker thread behind a progress dialog.
class AnimationPanel : public QWidget {
    Q_OBJECT
public:
    AnimationPanel(SceneDocument& document, RenderView& view, QWidget* parent = nullptr);
    ~AnimationPanel() override;

    /// Adds the view's camera (position, target, up, field of view) as a camera key at video time
    /// @p at (default: the panel's "at" field, nextFreeTime), and the scene's current time as a time
    /// key when a loaded layer has several time steps. One undo step. @returns false (error
    /// reported) when @p at is not allowed.
    bool addCameraKeyframe(std::optional<double> at = std::nullopt);
    /// Deletes the key in row @p row of the list (one undo step).
    void removeKey(int row);
    /// Moves the key in row @p row to video time @p at (one undo step). @returns false (error
    /// reported) when another key of its kind is there or @p at is not allowed.
    bool setKeyTime(int row, double at);
    /// The list's rows (as keyRows of the scene's animation).
    std::vector<KeyRow> rows() const;

    /// Starts the preview from frame 0: the view shows the animation at its fps until the last
    /// frame, then the document's camera again. Reports an error without an animation.
    void startPreview();
    /// Stops the preview; the view shows the camera the user had.
    void stopPreview();
    bool isPreviewing() const noexcept { return previewTimer_.isActive(); }
    /// Shows frame @p frame of the animation in the view (starting the base camera and time as
    /// startPreview does if no preview runs; the timer is not started). stopPreview() ends it.
    void showPreviewFrame(long long frame);

    /// Exports the animation to @p output (OUT.mp4 or OUT_%04d.png) at @p width x @p height (0: the
    /// scene's render.size) on a worker thread; the outcome comes as the task's signals, errors
    /// are reported. @returns the task, or null (error reported) when the export cannot start.
    BackgroundTask* startExport(const std::string& output, int width, int height);
    /// Asks for the file and size, then startExport.
    void openExportDialog();

    /// The window progress dialogs belong to (null: none, for tests).
    void setDialogParent(QWidget* parent) { dialogParent_ = parent; }

signals:
    /// Something failed: @p title names the action, @p message says why.
    void errorOccurred(const QString& title, const QString& message);
    /// A short note for the status bar (export written, preview ended).
    void statusMessage(const QString& message);

private:
    /// Shows the scene's animation again (@p force: even if it has not changed since last shown).
    void refresh(bool force = false);
    /// True when a loaded layer has more than one time step.
    bool sceneHasTimeSteps() const;
    void setAnimation(const QString& text, const Animation& animation);
    void previewTick();

    SceneDocument& document_;
    RenderView& view_;
    QTableWidget* table_;
    QDoubleSpinBox* at_;
    QPushButton* add_;
    QPushButton* remove_;
    QSpinBox* fps_;
    QLabel* length_;
    QPushButton* play_;
    QPushButton* export_;
    bool refreshing_ = false;
    /// The animation the list shows.
    std::optional<std::optional<Animation>> shown_;
    QPointer<QWidget> dialogParent_;

    QTimer previewTimer_;
    /// While a preview frame is shown: what it evaluates (copied when it started).
    struct Preview {
        Animation animation;
        Camera baseCamera;
        double baseTime = 0.0;
        long long frame = 0;
    };
    std::optional<Preview> preview_;
};

}  // namespace bauvox::app
