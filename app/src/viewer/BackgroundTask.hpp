#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include <QFutureWatcher>
#include <QObject>
#include <QPointer>
#include <QString>
#include <QTimer>

#include "bauvox/core/Progress.hpp"

class QProgressDialog;
class QWidget;

namespace bauvox::app {

/// Runs one long job (loading a scene, importing a file) on a worker thread while the window stays
/// responsive: a progress dialog appears when the job takes longer than a moment, its Cancel button
/// makes the job's ProgressCallback return false (the job then throws Cancelled), and the outcome
/// arrives as a signal on the GUI thread. The object deletes itself after finished().
class BackgroundTask : public QObject {
    Q_OBJECT
public:
    /// The job; it reports through the callback it is given and throws on failure.
    using Work = std::function<void(const ProgressCallback&)>;

    /// Starts @p work at once. @p dialogParent (may be null: no dialog) is the window the
    /// progress dialog belongs to; @p title names the job in the dialog ("Opening scene.json").
    BackgroundTask(const QString& title, Work work, QWidget* dialogParent);
    ~BackgroundTask() override;

    /// Asks the job to stop at its next progress report.
    void cancel() noexcept { cancelRequested_ = true; }
    /// Blocks until the job has ended (used when the window closes).
    void wait();
    const QString& title() const noexcept { return title_; }

signals:
    /// Progress, at most every few tens of milliseconds: fraction 0..1 and the job's stage.
    void progress(double fraction, const QString& stage);
    /// The job returned normally.
    void succeeded();
    /// The job threw; @p message is the error's text ("FILE: reason").
    void failed(const QString& message);
    /// The job stopped because it was cancelled.
    void cancelled();
    /// Always last, after one of the three above.
    void finished();

private:
    void poll();
    void done();

    QString title_;
    QFutureWatcher<void> watcher_;
    QTimer pollTimer_;
    QPointer<QProgressDialog> dialog_;

    std::atomic<bool> cancelRequested_{false};
    std::atomic<double> fraction_{0.0};
    std::mutex stageMutex_;
    std::string stage_;
    // Written by the worker before it ends, read after the future finished.
    std::string error_;
    bool wasCancelled_ = false;
};

}  // namespace bauvox::app
