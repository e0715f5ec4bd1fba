#include "viewer/widgets/ColourLegend.hpp"

#include <algorithm>

#include <QPainter>
#include <QResizeEvent>

#include "viewer/widgets/LegendTicks.hpp"

namespace bauvox::app {

namespace {
constexpr double kLeft = 24.0, kRight = 10.0;
constexpr double kBarHeight = 22.0;
}  // namespace

ColourLegend::ColourLegend(QWidget* parent) : QWidget(parent), tf_(TransferFunction::preset("viridis")) {
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    updateTicks();
}

QSize ColourLegend::sizeHint() const { return {320, static_cast<int>(kBarHeight) + 2 * fontMetrics().height() + 12}; }

void ColourLegend::setLegend(const TransferFunction& tf, double min, double max, const std::string& unit) {
    tf_ = tf;
    min_ = min;
    max_ = max;
    unit_ = unit;
    updateTicks();
    update();
}

void ColourLegend::updateTicks() {
    // About one label per 70 pixels of bar.
    const int count = std::clamp(static_cast<int>((std::max(width(), 200) - kLeft - kRight) / 70.0) + 1, 2, 12);
    ticks_ = niceTicks(min_, max_, count);
    labels_.clear();
    const double step = ticks_.size() > 1 ? ticks_[1] - ticks_[0] : (max_ - min_);
    for (double t : ticks_) labels_ << QString::fromStdString(formatTick(t, step));
}

void ColourLegend::paintEvent(QPaintEvent*) {
    updateTicks();
    QPainter p(this);
    const QRectF bar(kLeft, 2.0, std::max(10.0, width() - kLeft - kRight), kBarHeight);
    const int samples = std::max(2, static_cast<int>(bar.width()));
    for (int i = 0; i < samples; ++i) {
        const double x = static_cast<double>(i) / (samples - 1);
        const glm::dvec4 c = tf_.evaluate(x);
        const QColor opaque = QColor::fromRgbF(static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b));
        const double left = bar.left() + bar.width() * i / samples;
        p.fillRect(QRectF(left, bar.top(), bar.width() / samples + 1.0, bar.height() / 2), opaque);
        // Lower half: the colour with its opacity over light and dark checks.
        for (int check = 0; check < 2; ++check) {
            const double cellTop = bar.top() + bar.height() / 2 + check * bar.height() / 4;
            const bool dark = ((static_cast<int>(left / 6.0) + check) % 2) != 0;
            const double base = dark ? 0.55 : 0.95;
            const auto mix = [&](double channel) { return static_cast<float>(channel * c.a + base * (1.0 - c.a)); };
            p.fillRect(QRectF(left, cellTop, bar.width() / samples + 1.0, bar.height() / 4), QColor::fromRgbF(mix(c.r), mix(c.g), mix(c.b)));
        }
    }
    p.setPen(palette().color(QPalette::Mid));
    p.drawRect(bar);
    p.setPen(palette().color(QPalette::WindowText));
    const QFontMetrics fm = fontMetrics();
    for (std::size_t i = 0; i < ticks_.size(); ++i) {
        const double x = bar.left() + (ticks_[i] - min_) / (max_ - min_) * bar.width();
        p.drawLine(QPointF(x, bar.bottom()), QPointF(x, bar.bottom() + 4));
        const QString label = labels_[static_cast<int>(i)];
        const double w = fm.horizontalAdvance(label);
        const double left = std::clamp(x - w / 2, 0.0, width() - w);
        p.drawText(QPointF(left, bar.bottom() + 5 + fm.ascent()), label);
    }
    if (!unit_.empty()) {
        p.drawText(QRectF(bar.left(), bar.bottom() + 6 + fm.height(), bar.width(), fm.height()), Qt::AlignRight,
                   QString::fromStdString(unit_));
    }
}

}  // namespace bauvox::app
