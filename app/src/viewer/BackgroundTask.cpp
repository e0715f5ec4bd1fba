#include "viewer/BackgroundTask.hpp"

#include <algorithm>

#include <QProgressDialog>
#include <QtConcurrent/QtConcurrentRun>

#include "bauvox/core/Error.hpp"

namespace bauvox::app {

BackgroundTask::BackgroundTask(const QString& title, Work work, QWidget* dialogParent) : title_(title) {
    if (dialogParent) {
        dialog_ = new QProgressDialog(title, tr("Cancel"), 0, 1000, dialogParent);
        dialog_->setWindowTitle(tr("bauvox"));
        dialog_->setWindowModality(Qt::WindowModal);
        dialog_->setMinimumDuration(400);  // quick jobs finish without a flash of a dialog
        dialog_->setAutoClose(false);
        dialog_->setAutoReset(false);
        dialog_->setValue(0);
        connect(dialog_, &QProgressDialog::canceled, this, &BackgroundTask::cancel);
    }
    const ProgressCallback callback = [this](double fraction, std::string_view stage) {
        fraction_ = fraction;
        {
            std::lock_guard lock(stageMutex_);
            stage_.assign(stage);
        }
        return !cancelRequested_.load();
    };
    connect(&watcher_, &QFutureWatcher<void>::finished, this, &BackgroundTask::done);
    watcher_.setFuture(QtConcurrent::run([this, work = std::move(work), callback] {
        try {
            work(callback);
        } catch (const Cancelled&) {
            wasCancelled_ = true;
        } catch (const std::bad_alloc&) {
            error_ = "out of memory";
        } catch (const std::exception& e) {
            error_ = e.what();
        }
    }));
    pollTimer_.setInterval(50);
    connect(&pollTimer_, &QTimer::timeout, this, &BackgroundTask::poll);
    pollTimer_.start();
}

BackgroundTask::~BackgroundTask() {
    cancel();
    watcher_.waitForFinished();
    if (dialog_) dialog_->deleteLater();
}

void BackgroundTask::wait() { watcher_.waitForFinished(); }

void BackgroundTask::poll() {
    QString stage;
    {
        std::lock_guard lock(stageMutex_);
        stage = QString::fromStdString(stage_);
    }
    const double fraction = fraction_.load();
    if (dialog_) {
        dialog_->setValue(static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 999.0));
        dialog_->setLabelText(stage.isEmpty() ? title_ : title_ + QStringLiteral(" — ") + stage);
    }
    emit progress(fraction, stage);
}

void BackgroundTask::done() {
    pollTimer_.stop();
    if (dialog_) {
        dialog_->close();
        dialog_->deleteLater();
    }
    if (wasCancelled_) {
        emit cancelled();
    } else if (!error_.empty()) {
        emit failed(QString::fromStdString(error_));
    } else {
        emit succeeded();
    }
    emit finished();
    deleteLater();
}

}  // namespace bauvox::app
