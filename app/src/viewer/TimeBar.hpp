#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QTimer;
class QToolButton;

namespace bauvox::app {

class SceneDocument;

/// One layer's steps on the scene's time line: where (scene time) each of its steps shows.
struct TimeBarRow {
    std::string layer;
    /// stepTime - offset for every step, in step order; a frozen layer's one step is `frozenAt`.
    std::vector<double> stepSceneTimes;
    bool frozen = false;
    double frozenAt = 0.0;
    /// "s" or "step".
    std::string unit;
};

/// The rows of every loaded layer with more than one step (frozen ones included, drawn greyed).
std::vector<TimeBarRow> timeBarRows(const SceneDocument& document);
/// Every scene time at which a following (not frozen) layer reaches one of its steps, sorted, unique.
std::vector<double> timeBarTicks(const std::vector<TimeBarRow>& rows);
/// The unit the current time is shown in: the rows' common unit, "s / step" when they differ, empty
/// without rows.
std::string timeBarUnit(const std::vector<TimeBarRow>& rows);

/// The track of the time bar: one row of ticks per layer with several steps and the current time as
/// a line; a click or drag sets the time.
class TimeTrack : public QWidget {
    Q_OBJECT
public:
    explicit TimeTrack(QWidget* parent = nullptr);
    /// Shows @p rows over [lo, hi] with the cursor at @p current.
    void setContent(std::vector<TimeBarRow> rows, double lo, double hi, double current);
    /// The scene time under x (widget coordinates), clamped to the track.
    double timeAt(int x) const;
    /// The x of scene time @p t.
    int xOf(double t) const;
    QSize sizeHint() const override;

signals:
    /// The user clicked or dragged to @p time; @p dragging while the button is held.
    void timePicked(double time, bool dragging);

protected:
    void paintEvent(QPaintEvent*) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;

private:
    std::vector<TimeBarRow> rows_;
    double lo_ = 0.0, hi_ = 1.0, current_ = 0.0;
};

/// The bar under the 3D view that runs the scene's one time line (VoluViz's time slider and
/// animation): play / pause, a step back and forward to the previous / next step of any layer, loop,
/// the speed in steps per second, the current time with its unit, and the track with every layer's
/// steps. Time changes are scene edits; playing is one undo step.
class TimeBar : public QWidget {
    Q_OBJECT
public:
    explicit TimeBar(SceneDocument& document, QWidget* parent = nullptr);

    QToolButton* playButton() const noexcept { return play_; }
    QToolButton* previousButton() const noexcept { return previous_; }
    QToolButton* nextButton() const noexcept { return next_; }
    QToolButton* loopButton() const noexcept { return loop_; }
    QComboBox* speedCombo() const noexcept { return speed_; }
    QDoubleSpinBox* timeBox() const noexcept { return time_; }
    QLabel* unitLabel() const noexcept { return unit_; }
    QComboBox* interpolationCombo() const noexcept { return interpolation_; }
    TimeTrack* track() const noexcept { return track_; }

    /// Steps per second while playing (the speed combo's choice).
    double stepsPerSecond() const;
    /// While playing with linear interpolation, each step interval is crossed in this many frames.
    static constexpr int kFramesPerStepLinear = 4;

signals:
    /// While playing: the time the frame after the current one will show (for prefetching); NaN
    /// when playback stops.
    void upcomingTimeChanged(double time);

public slots:
    /// Reads the scene (rows, ticks, current time) into the widgets.
    void refresh();
    /// Moves to the next (or previous) tick; past the last one wraps to the first when looping.
    /// Returns false at the end without loop.
    bool stepForward();
    void stepBack();

private:
    void setTime(double time, bool interactive);
    /// The times playback visits: the ticks, subdivided under linear interpolation.
    std::vector<double> playSequence() const;

    SceneDocument& document_;
    QToolButton* play_;
    QToolButton* previous_;
    QToolButton* next_;
    QToolButton* loop_;
    QComboBox* speed_;
    QComboBox* interpolation_;
    QDoubleSpinBox* time_;
    QLabel* unit_;
    TimeTrack* track_;
    QTimer* timer_;
    bool refreshing_ = false;
};

}  // namespace bauvox::app
