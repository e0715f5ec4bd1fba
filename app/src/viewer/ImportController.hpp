#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <QObject>
#include <QPointer>
#include <QString>

#include "bauvox/importers/SceneLoader.hpp"
#include "viewer/ImportDialog.hpp"

class QWidget;

namespace bauvox::app {

class BackgroundTask;
class SceneDocument;

/// The viewer's loading and importing, without a widget: opens scene files, reads the files a
/// scene names that are not loaded yet (also after an undo brings a layer back), and imports
/// volumes, measurements and building models, each on a worker thread (BackgroundTask), handing
/// the results to the document on the GUI thread. The main window shows its progress and
/// messages; the tests drive it directly.
class ImportController : public QObject {
    Q_OBJECT
public:
    /// Works on @p document, which must outlive the controller.
    explicit ImportController(SceneDocument& document, QObject* parent = nullptr);
    /// Cancels the work still running and waits for it.
    ~ImportController() override;

    /// Where errors go (title, message); required before any work starts.
    void setErrorReporter(std::function<void(const QString& title, const QString& message)> reporter);
    /// The window the progress dialogs belong to; null (the default): no dialogs.
    void setDialogParent(QWidget* parent);

    /// Replaces the document by scene @p file and starts loading its files.
    /// @returns false (error reported) if the scene file cannot be read.
    bool openScene(const std::filesystem::path& file);
    /// Starts reading the files the scene names that are not loaded (nothing if none is missing;
    /// again once the running load ends if called meanwhile).
    void loadMissingData();
    /// Starts an import; the layer (or model) is added to the document when it has been read.
    void startImport(const ImportRequest& request);

    /// True while a task runs.
    bool isWorking() const;
    /// True while a task runs or scene files still wait to be read.
    bool isBusy() const;
    /// Asks every running task to stop.
    void cancelAll();

signals:
    /// A task started (for progress displays); it deletes itself after BackgroundTask::finished.
    void taskStarted(BackgroundTask* task);
    /// Work finished and nothing waits to be loaded.
    void idle();
    /// An imported building model became the scene's model.
    void modelImported();
    /// An imported volume or measurement became layer @p index; @p report: what was done (the
    /// measurement's report lines, empty for a volume file).
    void layerImported(std::size_t index, const QString& report);

private:
    void track(BackgroundTask* task);
    void reportError(const QString& title, const QString& message);
    void importModel(const ImportRequest& request, const std::filesystem::path& file);
    void importMeasurement(const ImportRequest& request, const std::filesystem::path& file);
    void importVolume(const ImportRequest& request, const std::filesystem::path& file);
    /// Adds the imported @p loaded (file @p file, grid @p grid; dense or kept only as bricks) as a new
    /// layer in one undo step and announces it with @p report (and, for bricks, that they are kept so).
    void addImportedLayer(const ImportRequest& request, const std::filesystem::path& file, const std::string& grid,
                          const importers::LayerGrid& loaded, const QString& report);

    SceneDocument& document_;
    std::function<void(const QString&, const QString&)> reporter_;
    QPointer<QWidget> dialogParent_;
    std::vector<QPointer<BackgroundTask>> tasks_;
    bool loading_ = false;
    bool loadAgain_ = false;
};

}  // namespace bauvox::app
