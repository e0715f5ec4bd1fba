#include "viewer/widgets/TransferFunctionEditor.hpp"

#include <algorithm>
#include <cmath>

#include <QColorDialog>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include "viewer/widgets/ColourMath.hpp"

namespace bauvox::app {

namespace {

constexpr double kLeft = 24.0, kRight = 10.0, kTop = 4.0;
constexpr double kCombinedHeight = 20.0;
constexpr double kColourChannelHeight = 34.0;
constexpr double kAlphaHeight = 84.0;
/// The line under the channels where the values under the mouse are read out.
constexpr double kReadoutHeight = 16.0;
constexpr double kGap = 7.0;
constexpr double kKnotRadius = 4.5;
/// How close (pixels) a press must be to a knot to grab it.
constexpr double kGrabDistance = 7.0;

QColor toQColor(const glm::dvec3& rgb, double alpha = 1.0) {
    return QColor::fromRgbF(static_cast<float>(std::clamp(rgb.r, 0.0, 1.0)), static_cast<float>(std::clamp(rgb.g, 0.0, 1.0)),
                            static_cast<float>(std::clamp(rgb.b, 0.0, 1.0)), static_cast<float>(std::clamp(alpha, 0.0, 1.0)));
}

glm::dvec3 fromQColor(const QColor& c) { return {c.redF(), c.greenF(), c.blueF()}; }

void drawCheckerboard(QPainter& p, const QRectF& r) {
    p.save();
    p.setClipRect(r);
    const double cell = 6.0;
    for (double y = r.top(); y < r.bottom(); y += cell) {
        for (double x = r.left(); x < r.right(); x += cell) {
            const bool dark = (static_cast<int>((x - r.left()) / cell) + static_cast<int>((y - r.top()) / cell)) % 2;
            p.fillRect(QRectF(x, y, cell, cell), dark ? QColor(190, 190, 190) : QColor(240, 240, 240));
        }
    }
    p.restore();
}

}  // namespace

TransferFunctionEditor::TransferFunctionEditor(QWidget* parent)
    : QWidget(parent), tf_(TransferFunction::preset("viridis")) {
    setMouseTracking(true);
    setFocusPolicy(Qt::ClickFocus);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    setToolTip(tr("Left-click: add or move a knot · right-click or Delete: remove it · double-click a colour knot: "
                  "choose its colour"));
}

QSize TransferFunctionEditor::sizeHint() const {
    return {320, static_cast<int>(channelRect(kAlphaChannel).bottom() + kReadoutHeight + 4)};
}

QSize TransferFunctionEditor::minimumSizeHint() const { return {200, sizeHint().height()}; }

QRectF TransferFunctionEditor::combinedRect() const {
    return {kLeft, kTop, std::max(10.0, width() - kLeft - kRight), kCombinedHeight};
}

QRectF TransferFunctionEditor::channelRect(int channel) const {
    const double w = std::max(10.0, width() - kLeft - kRight);
    double top = kTop + kCombinedHeight + kGap;
    for (int c = 0; c < channel; ++c) top += kColourChannelHeight + kGap;
    return {kLeft, top, w, channel == kAlphaChannel ? kAlphaHeight : kColourChannelHeight};
}

QPointF TransferFunctionEditor::pointFor(int channel, double x, double y) const {
    const QRectF r = channelRect(channel);
    return {r.left() + x * r.width(), r.bottom() - y * r.height()};
}

int TransferFunctionEditor::knotCount(int channel) const {
    return static_cast<int>(channel == kAlphaChannel ? tf_.opacityKnots().size() : tf_.colourKnots().size());
}

double TransferFunctionEditor::channelValue(int channel, const glm::dvec3& rgb) const {
    if (space_ == ColourSpace::Hsva) return rgbToHsv(rgb)[channel];
    return rgb[channel];
}

double TransferFunctionEditor::knotValue(int channel, int knot) const {
    if (channel == kAlphaChannel) return tf_.opacityKnots()[static_cast<std::size_t>(knot)].alpha;
    return channelValue(channel, tf_.colourKnots()[static_cast<std::size_t>(knot)].rgb);
}

QPointF TransferFunctionEditor::knotPoint(int channel, int knot) const {
    const double x = channel == kAlphaChannel ? tf_.opacityKnots()[static_cast<std::size_t>(knot)].position
                                              : tf_.colourKnots()[static_cast<std::size_t>(knot)].position;
    return pointFor(channel, x, knotValue(channel, knot));
}

QString TransferFunctionEditor::channelName(int channel) const {
    static const char* rgba[] = {"R", "G", "B", "A"};
    static const char* hsva[] = {"H", "S", "V", "A"};
    return QString::fromLatin1(space_ == ColourSpace::Hsva ? hsva[channel] : rgba[channel]);
}

void TransferFunctionEditor::setTransferFunction(const TransferFunction& tf) {
    tf_ = tf;
    if (selected_.channel >= 0 && selected_.knot >= knotCount(selected_.channel)) selected_ = {};
    update();
}

void TransferFunctionEditor::setHistogram(std::optional<Histogram> histogram) {
    histogram_ = std::move(histogram);
    update();
}

void TransferFunctionEditor::setLogScale(bool on) {
    logScale_ = on;
    update();
}

void TransferFunctionEditor::setColourSpace(ColourSpace space) {
    space_ = space;
    update();
}

void TransferFunctionEditor::setDomain(double min, double max, const std::string& unit) {
    domainMin_ = min;
    domainMax_ = max;
    unit_ = unit;
    update();
}

void TransferFunctionEditor::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const QColor frameColour = palette().color(QPalette::Mid);
    const QColor text = palette().color(QPalette::WindowText);

    // Combined view: the table's colours over a checkerboard, with their opacity.
    const QRectF combined = combinedRect();
    drawCheckerboard(p, combined);
    const int samples = std::max(2, static_cast<int>(combined.width()));
    for (int i = 0; i < samples; ++i) {
        const double x = static_cast<double>(i) / (samples - 1);
        const glm::dvec4 c = tf_.evaluate(x);
        p.fillRect(QRectF(combined.left() + combined.width() * i / samples, combined.top(), combined.width() / samples + 1.0,
                          combined.height()),
                   toQColor(glm::dvec3(c), c.a));
    }
    p.setPen(frameColour);
    p.setBrush(Qt::NoBrush);
    p.drawRect(combined);

    for (int channel = 0; channel < kChannels; ++channel) {
        const QRectF r = channelRect(channel);
        p.fillRect(r, palette().color(QPalette::Base));
        // Histogram behind the curve.
        if (histogram_ && !histogram_->counts.empty() && histogram_->peak() > 0) {
            const double peak = static_cast<double>(histogram_->peak());
            const double logPeak = std::log1p(peak);
            const auto bins = histogram_->counts.size();
            const double w = r.width() / static_cast<double>(bins);
            QPainterPath bars;
            for (std::size_t b = 0; b < bins; ++b) {
                const double n = static_cast<double>(histogram_->counts[b]);
                const double f = logScale_ ? std::log1p(n) / logPeak : n / peak;
                if (f <= 0.0) continue;
                bars.addRect(QRectF(r.left() + w * static_cast<double>(b), r.bottom() - f * r.height(), w, f * r.height()));
            }
            p.fillPath(bars, QColor(160, 160, 170, 110));
        }
        // The curve, sampled from the table itself (in HSV the interpolation is still RGB).
        const int n = std::max(2, static_cast<int>(r.width() / 2.0));
        QPolygonF curve;
        for (int i = 0; i < n; ++i) {
            const double x = static_cast<double>(i) / (n - 1);
            const glm::dvec4 c = tf_.evaluate(x);
            curve << pointFor(channel, x, channel == kAlphaChannel ? c.a : channelValue(channel, glm::dvec3(c)));
        }
        if (channel == kAlphaChannel) {
            // Fill under the opacity curve with the colours, so the alpha view reads as the table.
            QLinearGradient gradient(r.topLeft(), r.topRight());
            for (int i = 0; i <= 16; ++i) {
                const double x = i / 16.0;
                gradient.setColorAt(x, toQColor(glm::dvec3(tf_.evaluate(x)), 0.55));
            }
            QPolygonF area = curve;
            area << r.bottomRight() << r.bottomLeft();
            p.setPen(Qt::NoPen);
            p.setBrush(gradient);
            p.drawPolygon(area);
        }
        static const QColor rgbColours[3] = {QColor(210, 40, 40), QColor(30, 150, 40), QColor(40, 70, 220)};
        const QColor curveColour = channel == kAlphaChannel || space_ == ColourSpace::Hsva ? text : rgbColours[channel];
        p.setPen(QPen(curveColour, 1.6));
        p.setBrush(Qt::NoBrush);
        p.drawPolyline(curve);
        p.setPen(frameColour);
        p.drawRect(r);
        p.setPen(text);
        p.drawText(QRectF(0, r.top(), kLeft - 4, r.height()), Qt::AlignRight | Qt::AlignVCenter, channelName(channel));
        // Knots.
        for (int k = 0; k < knotCount(channel); ++k) {
            const bool selected = selected_.channel == channel && selected_.knot == k;
            p.setPen(QPen(text, 1.2));
            p.setBrush(selected ? palette().color(QPalette::Highlight) : palette().color(QPalette::Base));
            p.drawEllipse(knotPoint(channel, k), kKnotRadius, kKnotRadius);
        }
    }

    // Readout under the mouse: the data value there and the channel's value.
    const int hoverChannel = channelAt(hover_);
    if (hoverChannel >= 0) {
        const QRectF r = channelRect(hoverChannel);
        const double x = std::clamp((hover_.x() - r.left()) / r.width(), 0.0, 1.0);
        const double value = domainMin_ + x * (domainMax_ - domainMin_);
        const glm::dvec4 c = tf_.evaluate(x);
        const double y = hoverChannel == kAlphaChannel ? c.a : channelValue(hoverChannel, glm::dvec3(c));
        const QString readout = QStringLiteral("%1%2   %3 = %4")
                                    .arg(value, 0, 'g', 4)
                                    .arg(unit_.empty() ? QString() : QStringLiteral(" ") + QString::fromStdString(unit_))
                                    .arg(channelName(hoverChannel))
                                    .arg(y, 0, 'f', 2);
        const QRectF line(kLeft, channelRect(kAlphaChannel).bottom() + 2, width() - kLeft - kRight, kReadoutHeight);
        p.setPen(text);
        p.drawText(line, Qt::AlignLeft | Qt::AlignVCenter, readout);
    }
}

int TransferFunctionEditor::channelAt(const QPointF& p) const {
    for (int c = 0; c < kChannels; ++c) {
        if (channelRect(c).adjusted(-kKnotRadius, -kKnotRadius, kKnotRadius, kKnotRadius).contains(p)) return c;
    }
    return -1;
}

TransferFunctionEditor::Selection TransferFunctionEditor::knotAt(const QPointF& p) const {
    const int channel = channelAt(p);
    if (channel < 0) return {};
    Selection best;
    double bestDistance = kGrabDistance;
    for (int k = 0; k < knotCount(channel); ++k) {
        const QPointF d = knotPoint(channel, k) - p;
        const double distance = std::hypot(d.x(), d.y());
        if (distance <= bestDistance) {
            bestDistance = distance;
            best = {channel, k};
        }
    }
    return best;
}

void TransferFunctionEditor::moveKnot(int channel, int knot, double x, double y) {
    y = std::clamp(y, 0.0, 1.0);
    const auto i = static_cast<std::size_t>(knot);
    if (channel == kAlphaChannel) {
        std::vector<OpacityKnot> knots = tf_.opacityKnots();
        const double lo = i > 0 ? knots[i - 1].position : 0.0;
        const double hi = i + 1 < knots.size() ? knots[i + 1].position : 1.0;
        knots[i] = {std::clamp(x, lo, hi), y};
        tf_.setOpacityKnots(std::move(knots));
        return;
    }
    std::vector<ColourKnot> knots = tf_.colourKnots();
    const double lo = i > 0 ? knots[i - 1].position : 0.0;
    const double hi = i + 1 < knots.size() ? knots[i + 1].position : 1.0;
    knots[i].position = std::clamp(x, lo, hi);
    if (space_ == ColourSpace::Hsva) {
        glm::dvec3 hsv = rgbToHsv(knots[i].rgb);
        hsv[channel] = channel == 0 ? std::min(y, 0.9999) : y;  // hue 1 would wrap to 0
        knots[i].rgb = hsvToRgb(hsv);
    } else {
        knots[i].rgb[channel] = y;
    }
    tf_ = TransferFunction(std::move(knots), tf_.opacityKnots());
}

int TransferFunctionEditor::insertKnot(int channel, double x, double y) {
    x = std::clamp(x, 0.0, 1.0);
    if (channel == kAlphaChannel) {
        std::vector<OpacityKnot> knots = tf_.opacityKnots();
        const auto at = std::upper_bound(knots.begin(), knots.end(), x, [](double v, const OpacityKnot& k) { return v < k.position; });
        const int index = static_cast<int>(at - knots.begin());
        knots.insert(at, {x, std::clamp(y, 0.0, 1.0)});
        tf_.setOpacityKnots(std::move(knots));
        return index;
    }
    std::vector<ColourKnot> knots = tf_.colourKnots();
    const auto at = std::upper_bound(knots.begin(), knots.end(), x, [](double v, const ColourKnot& k) { return v < k.position; });
    const int index = static_cast<int>(at - knots.begin());
    // The colour the table has here, so inserting alone changes nothing; then the channel's value.
    knots.insert(at, {x, glm::dvec3(tf_.evaluate(x))});
    tf_ = TransferFunction(std::move(knots), tf_.opacityKnots());
    moveKnot(channel, index, x, y);
    return index;
}

void TransferFunctionEditor::deleteKnot(int channel, int knot) {
    if (knotCount(channel) <= 1) return;
    if (channel == kAlphaChannel) {
        std::vector<OpacityKnot> knots = tf_.opacityKnots();
        knots.erase(knots.begin() + knot);
        tf_.setOpacityKnots(std::move(knots));
    } else {
        std::vector<ColourKnot> knots = tf_.colourKnots();
        knots.erase(knots.begin() + knot);
        tf_ = TransferFunction(std::move(knots), tf_.opacityKnots());
    }
    selected_ = {};
}

void TransferFunctionEditor::commit(bool dragging) {
    update();
    emit edited(tf_, dragging);
}

void TransferFunctionEditor::mousePressEvent(QMouseEvent* event) {
    const QPointF pos = event->position();
    const Selection hit = knotAt(pos);
    const int channel = channelAt(pos);
    if (event->button() == Qt::RightButton) {
        if (hit.channel >= 0 && knotCount(hit.channel) > 1) {
            deleteKnot(hit.channel, hit.knot);
            commit(false);
        }
        return;
    }
    if (event->button() != Qt::LeftButton && event->button() != Qt::MiddleButton) return;
    if (hit.channel >= 0 && event->button() == Qt::LeftButton) {
        selected_ = hit;
    } else if (channel >= 0) {
        const QRectF r = channelRect(channel);
        selected_ = {channel, insertKnot(channel, (pos.x() - r.left()) / r.width(), (r.bottom() - pos.y()) / r.height())};
        commit(true);
    } else {
        selected_ = {};
    }
    dragging_ = selected_.channel >= 0;
    update();
}

void TransferFunctionEditor::mouseMoveEvent(QMouseEvent* event) {
    hover_ = event->position();
    if (dragging_ && selected_.channel >= 0) {
        const QRectF r = channelRect(selected_.channel);
        moveKnot(selected_.channel, selected_.knot, (hover_.x() - r.left()) / r.width(), (r.bottom() - hover_.y()) / r.height());
        commit(true);
        return;
    }
    update();
}

void TransferFunctionEditor::mouseReleaseEvent(QMouseEvent*) {
    if (dragging_) {
        dragging_ = false;
        commit(false);
    }
}

void TransferFunctionEditor::mouseDoubleClickEvent(QMouseEvent* event) {
    const QPointF pos = event->position();
    Selection hit = knotAt(pos);
    if (hit.channel < 0 && combinedRect().contains(pos)) {
        // In the combined view: the nearest colour knot.
        const double x = (pos.x() - combinedRect().left()) / combinedRect().width();
        double best = 2.0;
        for (int k = 0; k < knotCount(0); ++k) {
            const double d = std::abs(tf_.colourKnots()[static_cast<std::size_t>(k)].position - x);
            if (d < best) {
                best = d;
                hit = {0, k};
            }
        }
    }
    if (hit.channel < 0 || hit.channel == kAlphaChannel) return;
    dragging_ = false;
    const auto i = static_cast<std::size_t>(hit.knot);
    const QColor picked = QColorDialog::getColor(toQColor(tf_.colourKnots()[i].rgb), this, tr("Colour of the knot"));
    if (!picked.isValid()) return;
    std::vector<ColourKnot> knots = tf_.colourKnots();
    knots[i].rgb = fromQColor(picked);
    tf_ = TransferFunction(std::move(knots), tf_.opacityKnots());
    selected_ = hit;
    commit(false);
}

void TransferFunctionEditor::keyPressEvent(QKeyEvent* event) {
    if ((event->key() == Qt::Key_Delete || event->key() == Qt::Key_Backspace) && selected_.channel >= 0) {
        if (knotCount(selected_.channel) > 1) {
            deleteKnot(selected_.channel, selected_.knot);
            commit(false);
        }
        return;
    }
    QWidget::keyPressEvent(event);
}

void TransferFunctionEditor::leaveEvent(QEvent*) {
    hover_ = QPointF(-1, -1);
    update();
}

}  // namespace bauvox::app
