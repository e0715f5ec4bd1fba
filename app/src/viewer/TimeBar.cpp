#include "viewer/TimeBar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QSignalBlocker>
#include <QStyle>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>

#include "bauvox/core/LayerResolution.hpp"
#include "bauvox/core/SceneSchema.hpp"
#include "bauvox/core/TimeLine.hpp"
#include "viewer/SceneDocument.hpp"

namespace bauvox::app {

namespace {

/// Steps per second the speed combo offers.
constexpr double kSpeeds[] = {0.5, 1.0, 2.0, 5.0, 10.0, 25.0};
constexpr int kDefaultSpeed = 2;  // 2 steps/s
constexpr int kTrackMargin = 8;
constexpr int kRowHeight = 9;

}  // namespace

std::vector<TimeBarRow> timeBarRows(const SceneDocument& document) {
    std::vector<TimeBarRow> rows;
    const Scene& scene = document.scene();
    for (std::size_t i = 0; i < scene.volumes.size(); ++i) {
        const auto volume = document.layerVolume(i);
        if (!volume || volume->timeStepCount() < 2) continue;
        const VolumeLayer& layer = scene.volumes[i];
        TimeBarRow row;
        row.layer = layer.name;
        row.unit = std::string(timeUnitSymbol(timeUnit(*volume)));
        for (std::size_t s = 0; s < volume->timeStepCount(); ++s) row.stepSceneTimes.push_back(stepTime(*volume, s) - layer.time.offset);
        if (layer.time.frozenStep) {
            row.frozen = true;
            row.frozenAt = row.stepSceneTimes[std::min(*layer.time.frozenStep, volume->timeStepCount() - 1)];
        }
        rows.push_back(std::move(row));
    }
    return rows;
}

std::vector<double> timeBarTicks(const std::vector<TimeBarRow>& rows) {
    std::set<double> ticks;
    for (const TimeBarRow& r : rows) {
        if (r.frozen) continue;
        for (double t : r.stepSceneTimes) {
            if (std::isfinite(t)) ticks.insert(t);
        }
    }
    return {ticks.begin(), ticks.end()};
}

std::string timeBarUnit(const std::vector<TimeBarRow>& rows) {
    std::set<std::string> units;
    for (const TimeBarRow& r : rows) units.insert(r.unit);
    if (units.empty()) return {};
    return units.size() == 1 ? *units.begin() : std::string("s / step");
}

// ------------------------------------------------------------------ track

TimeTrack::TimeTrack(QWidget* parent) : QWidget(parent) {
    setMinimumHeight(2 * kRowHeight + 6);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    setCursor(Qt::PointingHandCursor);
}

void TimeTrack::setContent(std::vector<TimeBarRow> rows, double lo, double hi, double current) {
    rows_ = std::move(rows);
    lo_ = lo;
    hi_ = hi > lo ? hi : lo + 1.0;
    current_ = current;
    setFixedHeight(std::max<int>(1, static_cast<int>(rows_.size())) * kRowHeight + 8);
    update();
}

double TimeTrack::timeAt(int x) const {
    const double f = std::clamp(static_cast<double>(x - kTrackMargin) / std::max(1, width() - 2 * kTrackMargin), 0.0, 1.0);
    return lo_ + f * (hi_ - lo_);
}

int TimeTrack::xOf(double t) const {
    return kTrackMargin + static_cast<int>(std::lround((t - lo_) / (hi_ - lo_) * std::max(1, width() - 2 * kTrackMargin)));
}

QSize TimeTrack::sizeHint() const { return {400, std::max<int>(1, static_cast<int>(rows_.size())) * kRowHeight + 8}; }

void TimeTrack::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), palette().base());
    const QColor tick = palette().color(QPalette::Text);
    const QColor frozen = palette().color(QPalette::PlaceholderText);
    for (std::size_t r = 0; r < rows_.size(); ++r) {
        const int top = 4 + static_cast<int>(r) * kRowHeight;
        const TimeBarRow& row = rows_[r];
        p.setPen(row.frozen ? frozen : tick);
        for (double t : row.stepSceneTimes) {
            if (t < lo_ || t > hi_) continue;
            const int x = xOf(t);
            p.drawLine(x, top + 1, x, top + kRowHeight - 2);
        }
        if (row.frozen) {
            p.setBrush(frozen);
            p.drawEllipse(QPoint(xOf(row.frozenAt), top + kRowHeight / 2), 3, 3);
        }
    }
    p.setPen(QPen(palette().color(QPalette::Highlight), 2));
    const int x = xOf(std::clamp(current_, lo_, hi_));
    p.drawLine(x, 0, x, height());
}

void TimeTrack::mousePressEvent(QMouseEvent* event) { emit timePicked(timeAt(event->position().toPoint().x()), true); }
void TimeTrack::mouseMoveEvent(QMouseEvent* event) {
    if (event->buttons() & Qt::LeftButton) emit timePicked(timeAt(event->position().toPoint().x()), true);
}
void TimeTrack::mouseReleaseEvent(QMouseEvent* event) { emit timePicked(timeAt(event->position().toPoint().x()), false); }

// ------------------------------------------------------------------ bar

TimeBar::TimeBar(SceneDocument& document, QWidget* parent) : QWidget(parent), document_(document) {
    const auto button = [this](QStyle::StandardPixmap icon, const QString& tip) {
        auto* b = new QToolButton(this);
        b->setIcon(style()->standardIcon(icon));
        b->setToolTip(tip);
        b->setAutoRaise(true);
        return b;
    };
    previous_ = button(QStyle::SP_MediaSkipBackward, tr("Previous step (of any layer)"));
    play_ = button(QStyle::SP_MediaPlay, tr("Play the time line"));
    play_->setCheckable(true);
    next_ = button(QStyle::SP_MediaSkipForward, tr("Next step (of any layer)"));
    loop_ = button(QStyle::SP_BrowserReload, tr("Loop: start again after the last step"));
    loop_->setCheckable(true);
    loop_->setChecked(true);
    speed_ = new QComboBox(this);
    for (double s : kSpeeds) speed_->addItem(tr("%1 steps/s").arg(s), s);
    speed_->setCurrentIndex(kDefaultSpeed);
    speed_->setToolTip(tr("Playback speed"));
    interpolation_ = new QComboBox(this);
    interpolation_->addItem(tr("nearest"), static_cast<int>(TimeInterpolation::Nearest));
    interpolation_->addItem(tr("linear"), static_cast<int>(TimeInterpolation::Linear));
    interpolation_->setToolTip(tr("Between two steps: the nearest one, or the two blended on the GPU"));
    time_ = new QDoubleSpinBox(this);
    time_->setDecimals(3);
    time_->setRange(schema::kTimeCurrent.min, schema::kTimeCurrent.max);
    time_->setToolTip(tr("The scene's current time (each layer adds its offset)"));
    time_->setKeyboardTracking(false);
    unit_ = new QLabel(this);
    track_ = new TimeTrack(this);
    timer_ = new QTimer(this);

    // The bar never widens the window (the view's size must not change with the time shown).
    setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
    time_->setMinimumWidth(time_->fontMetrics().horizontalAdvance(QStringLiteral("-000000.000")) + 24);
    // The track spans the whole width above the controls, so the steps stay apart in a narrow view.
    auto* column = new QVBoxLayout(this);
    column->setContentsMargins(4, 2, 4, 2);
    column->setSpacing(1);
    column->addWidget(track_);
    auto* row = new QHBoxLayout;
    for (QWidget* w : {static_cast<QWidget*>(previous_), static_cast<QWidget*>(play_), static_cast<QWidget*>(next_),
                       static_cast<QWidget*>(loop_), static_cast<QWidget*>(speed_), static_cast<QWidget*>(interpolation_),
                       static_cast<QWidget*>(time_), static_cast<QWidget*>(unit_)}) {
        row->addWidget(w);
    }
    row->addStretch(1);
    column->addLayout(row);

    connect(play_, &QToolButton::toggled, this, [this](bool playing) {
        play_->setIcon(style()->standardIcon(playing ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
        play_->setToolTip(playing ? tr("Pause") : tr("Play the time line"));
        if (playing) {
            timer_->start();
        } else {
            timer_->stop();
            document_.sealMerging();  // the played times are one undo step
            emit upcomingTimeChanged(std::numeric_limits<double>::quiet_NaN());
        }
    });
    const auto updateInterval = [this] {
        const int frames = document_.scene().time.interpolation == TimeInterpolation::Linear ? kFramesPerStepLinear : 1;
        timer_->setInterval(static_cast<int>(std::lround(1000.0 / (stepsPerSecond() * frames))));
    };
    connect(speed_, &QComboBox::currentIndexChanged, this, updateInterval);
    connect(timer_, &QTimer::timeout, this, [this] {
        if (!stepForward()) play_->setChecked(false);
    });
    connect(next_, &QToolButton::clicked, this, [this] { stepForward(); });
    connect(previous_, &QToolButton::clicked, this, [this] { stepBack(); });
    connect(time_, &QDoubleSpinBox::valueChanged, this, [this](double t) {
        if (!refreshing_) setTime(t, false);
    });
    connect(track_, &TimeTrack::timePicked, this, [this](double t, bool dragging) { setTime(t, dragging); });
    connect(interpolation_, &QComboBox::currentIndexChanged, this, [this, updateInterval](int index) {
        if (refreshing_) return;
        const auto mode = static_cast<TimeInterpolation>(interpolation_->itemData(index).toInt());
        document_.edit(tr("Time interpolation"), [&](Scene& s) { s.time.interpolation = mode; });
        updateInterval();
    });
    connect(&document_, &SceneDocument::sceneChanged, this, [this, updateInterval] {
        refresh();
        updateInterval();
    });
    connect(&document_, &SceneDocument::dataChanged, this, &TimeBar::refresh);
    updateInterval();
    refresh();
}

double TimeBar::stepsPerSecond() const { return speed_->currentData().toDouble(); }

void TimeBar::refresh() {
    refreshing_ = true;
    const std::vector<TimeBarRow> rows = timeBarRows(document_);
    const std::vector<double> ticks = timeBarTicks(rows);
    const double current = document_.scene().time.current;
    double lo = ticks.empty() ? current : ticks.front(), hi = ticks.empty() ? current : ticks.back();
    for (const TimeBarRow& r : rows) {
        if (r.frozen) {
            lo = std::min(lo, r.frozenAt);
            hi = std::max(hi, r.frozenAt);
        }
    }
    const QSignalBlocker blockTime(time_);
    time_->setValue(current);
    unit_->setText(QString::fromStdString(timeBarUnit(rows)));
    interpolation_->setCurrentIndex(document_.scene().time.interpolation == TimeInterpolation::Nearest ? 0 : 1);
    track_->setContent(rows, lo, hi, current);
    const bool any = !ticks.empty();
    for (QWidget* w : {static_cast<QWidget*>(play_), static_cast<QWidget*>(previous_), static_cast<QWidget*>(next_)}) w->setEnabled(any);
    if (!any && play_->isChecked()) play_->setChecked(false);
    refreshing_ = false;
}

std::vector<double> TimeBar::playSequence() const {
    const std::vector<double> ticks = timeBarTicks(timeBarRows(document_));
    if (document_.scene().time.interpolation != TimeInterpolation::Linear || ticks.size() < 2) return ticks;
    std::vector<double> out;
    for (std::size_t k = 0; k + 1 < ticks.size(); ++k) {
        for (int f = 0; f < kFramesPerStepLinear; ++f) {
            out.push_back(ticks[k] + (ticks[k + 1] - ticks[k]) * f / kFramesPerStepLinear);
        }
    }
    out.push_back(ticks.back());
    return out;
}

bool TimeBar::stepForward() {
    const std::vector<double> sequence = play_->isChecked() ? playSequence() : timeBarTicks(timeBarRows(document_));
    if (sequence.empty()) return false;
    const double current = document_.scene().time.current;
    // The first point clearly after the current time (a relative margin for rounding).
    const double eps = 1e-9 * std::max(1.0, std::abs(sequence.back() - sequence.front()));
    const auto next = std::upper_bound(sequence.begin(), sequence.end(), current + eps);
    if (next == sequence.end()) {
        if (!loop_->isChecked()) return false;
        setTime(sequence.front(), play_->isChecked());
        return true;
    }
    setTime(*next, play_->isChecked());
    return true;
}

void TimeBar::stepBack() {
    const std::vector<double> ticks = timeBarTicks(timeBarRows(document_));
    if (ticks.empty()) return;
    const double current = document_.scene().time.current;
    const double eps = 1e-9 * std::max(1.0, std::abs(ticks.back() - ticks.front()));
    const auto before = std::lower_bound(ticks.begin(), ticks.end(), current - eps);
    setTime(before == ticks.begin() ? (loop_->isChecked() ? ticks.back() : ticks.front()) : *std::prev(before), false);
}

void TimeBar::setTime(double time, bool interactive) {
    const double t = std::clamp(time, schema::kTimeCurrent.min, schema::kTimeCurrent.max);
    if (play_->isChecked()) {
        // Tell the view where playback goes next before the frame of t is drawn.
        const std::vector<double> sequence = playSequence();
        const double eps = sequence.empty() ? 0.0 : 1e-9 * std::max(1.0, std::abs(sequence.back() - sequence.front()));
        auto next = std::upper_bound(sequence.begin(), sequence.end(), t + eps);
        if (next == sequence.end() && loop_->isChecked() && !sequence.empty()) next = sequence.begin();
        emit upcomingTimeChanged(next == sequence.end() ? std::numeric_limits<double>::quiet_NaN() : *next);
    }
    document_.edit(play_->isChecked() ? tr("Play the time line") : tr("Time"), [&](Scene& s) { s.time.current = t; },
                   QStringLiteral("time"), interactive);
}

}  // namespace bauvox::app
