#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <QImage>
#include <QMainWindow>
#include <QPointer>
#include <QStringList>

#include "bauvox/core/Box3.hpp"
#include "viewer/BackgroundTask.hpp"
#include "viewer/ImportDialog.hpp"
#include "viewer/SceneRecovery.hpp"

class QAction;
class QDockWidget;
class QLabel;
class QMenu;
class QProgressBar;

namespace bauvox::app {

class AnimationPanel;
class ImportController;
class PanelArea;
class RenderView;
class SceneDocument;
class SceneTree;
class TimeBar;

/// The status bar's note after an import: what was done (@p report, may be empty), then where layer
/// @p name lies (@p box, building metres), whether that is away from @p model's box, and how to
/// frame it.
QString whereaboutsMessage(const QString& name, const Box3& box, const Box3& model, const QString& report);

/// The viewer's main window, laid out as the seed's prototype: menu bar, icon toolbar and status
/// bar (frame time, the value of every layer under the cursor, progress of background work), the
/// 3D view, and at the right the control area: the scene tree above the panel of the selected
/// parameter group.
///
/// Files are read on worker threads (scene data, imports) behind a cancellable progress dialog;
/// saving is atomic; closing with unsaved changes asks first; unsaved changes are autosaved every
/// minute and before each import for recovery after a crash (SceneRecovery).
class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    SceneDocument& document() noexcept { return *document_; }
    RenderView* view() const noexcept { return view_; }
    /// The time line's bar under the view.
    TimeBar* timeBar() const noexcept { return timeBar_; }
    SceneTree* tree() const noexcept { return tree_; }
    PanelArea* panels() const noexcept { return panels_; }
    /// The Animation dock: keyframes, preview, export.
    AnimationPanel* animationPanel() const noexcept { return animation_; }
    /// File ▸ Read files in this process (trusted): checked while reads skip the reader process.
    QAction* trustedReadsAction() const noexcept { return trustedReads_; }

    /// Where errors go: a message box by default; tests and `--screenshot` collect them instead.
    void setErrorReporter(std::function<void(const QString& title, const QString& message)> reporter);

    /// The loading and importing behind the window.
    ImportController& importController() noexcept { return *controller_; }

    /// Opens scene @p file (no unsaved-changes prompt) and starts loading its files.
    /// @returns false (error reported) if the scene file cannot be read.
    bool openScene(const std::filesystem::path& file);
    /// Replaces the document by an empty scene (no prompt).
    void newScene();
    /// Saves to the document's file, or asks for one. @returns false if not saved.
    bool save();
    /// Saves to @p file. @returns false (error reported) on failure.
    bool saveAs(const std::filesystem::path& file);
    /// Starts an import in the background; the layer (or model) is added when it has been read.
    void startImport(const ImportRequest& request);
    /// Renders @p width x @p height at full quality and writes a PNG. @returns false (error
    /// reported) on failure.
    bool saveSnapshot(const std::filesystem::path& file, int width, int height);

    /// What dropping @p files on the window does: a scene (.json) is opened (after asking about
    /// unsaved changes), anything else goes to the import dialog.
    void openFiles(const std::vector<std::filesystem::path>& files);

    /// Crash recovery (SceneRecovery): the folder this window's autosave goes to (by default
    /// SceneRecovery::defaultFolder(); tests use their own). If it cannot be used, the window runs
    /// without autosave and the status bar says why.
    void setRecoveryFolder(const std::filesystem::path& folder);
    /// Writes the autosave now when the scene has unsaved changes, else removes it: what the
    /// minute timer and every import do.
    void autosave();
    /// Offers the newest scene a viewer left behind when it ended without closing (asked through
    /// the recovery prompt) and restores it, unsaved, if accepted; a declined one is deleted.
    /// @returns true if a scene was restored.
    bool offerRecovery();
    /// How offerRecovery() asks: a Yes/No box by default; tests answer themselves.
    void setRecoveryPrompt(std::function<bool(const QString& question)> prompt);
    /// This window's recovery session, or null without autosave.
    const SceneRecovery* recovery() const noexcept { return recovery_.get(); }

    /// A picture of the whole window as it is on screen, the view included.
    QImage grabWindow();

    /// True while background work runs or scene files still wait to be read.
    bool isBusy() const;
    /// Recently opened or saved scene files, newest first.
    QStringList recentFiles() const;

signals:
    /// Background work finished and nothing waits to be loaded.
    void idle();

protected:
    void closeEvent(QCloseEvent* event) override;
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dropEvent(QDropEvent* event) override;

private:
    /// The status bar's note on where the layer just imported lies (once it is loaded).
    void announceImportedLayer();
    void createActions();
    void updateTitle();
    void updateRecentMenu();
    void addRecentFile(const std::filesystem::path& file);
    /// Asks whether to save unsaved changes. @returns false if the user cancelled.
    bool maybeSave();
    void showTaskProgress(BackgroundTask* task);
    void reportError(const QString& title, const QString& message);
    void openImportDialog(const std::filesystem::path& file = {});
    void openSnapshotDialog();
    void showControls();

    SceneDocument* document_;
    /// Opening scenes, loading their files and imports (the part of the window the tests drive).
    ImportController* controller_;
    RenderView* view_;
    TimeBar* timeBar_;
    SceneTree* tree_;
    PanelArea* panels_;
    AnimationPanel* animation_;
    QDockWidget* animationDock_;
    QLabel* probeLabel_;
    QLabel* frameLabel_;
    QProgressBar* progress_;
    QMenu* recentMenu_ = nullptr;
    QAction* trustedReads_ = nullptr;
    /// The layer just imported whose whereabouts the status bar is still to tell, with its report.
    std::optional<std::size_t> announcedLayer_;
    QString announceReport_;
    std::function<void(const QString&, const QString&)> reporter_;
    std::unique_ptr<SceneRecovery> recovery_;
    std::function<bool(const QString&)> recoveryPrompt_;
};

}  // namespace bauvox::app
