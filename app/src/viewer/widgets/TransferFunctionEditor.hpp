#pragma once

#include <optional>
#include <string>

#include <QWidget>

#include "bauvox/core/Histogram.hpp"
#include "bauvox/core/TransferFunction.hpp"

namespace bauvox::app {

/// The colour and transparency editor of a layer (VoluViz's colour table editor): a combined view
/// of the table on top, then one channel view per component — red, green, blue (or hue,
/// saturation, value) and alpha — each showing its curve over the layer's histogram.
///
/// Knots: left-click on empty space (or middle-click) inserts one and drags it, left-drag moves a
/// knot (between its neighbours), right-click or Delete removes it (each channel keeps at least
/// one), double-click on a colour knot picks its colour in a dialog. The three colour channels
/// share the transfer function's colour knots: inserting into one inserts a colour knot with the
/// colour the table had there, so the other channels do not change.
class TransferFunctionEditor : public QWidget {
    Q_OBJECT
public:
    enum class ColourSpace { Rgba, Hsva };
    /// The four channel views, top to bottom under the combined view.
    static constexpr int kChannels = 4;
    static constexpr int kAlphaChannel = 3;

    explicit TransferFunctionEditor(QWidget* parent = nullptr);

    /// Shows @p tf (emits nothing; a knot being dragged is kept selected if it still exists).
    void setTransferFunction(const TransferFunction& tf);
    const TransferFunction& transferFunction() const noexcept { return tf_; }
    /// The histogram drawn behind the curves (its bins span the TF's domain), or none.
    void setHistogram(std::optional<Histogram> histogram);
    const std::optional<Histogram>& histogram() const noexcept { return histogram_; }
    void setLogScale(bool on);
    void setColourSpace(ColourSpace space);
    ColourSpace colourSpace() const noexcept { return space_; }
    /// The data values at the two ends of the TF and their unit, for the readout while hovering.
    void setDomain(double min, double max, const std::string& unit);

    /// Where channel @p channel is drawn (widget coordinates); its x spans TF positions 0..1.
    QRectF channelRect(int channel) const;
    /// Widget position of knot @p knot of @p channel (colour channels share the colour knots).
    QPointF knotPoint(int channel, int knot) const;
    /// Widget position of normalised value @p x and channel value @p y (both 0..1) in @p channel.
    QPointF pointFor(int channel, double x, double y) const;

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

signals:
    /// The user changed the table; @p dragging while a knot is held.
    void edited(const TransferFunction& tf, bool dragging);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void leaveEvent(QEvent* event) override;

private:
    struct Selection {
        int channel = -1;
        int knot = -1;
    };
    QRectF combinedRect() const;
    int channelAt(const QPointF& p) const;
    int knotCount(int channel) const;
    /// The value (0..1) channel @p channel shows for colour @p rgb / opacity.
    double channelValue(int channel, const glm::dvec3& rgb) const;
    double knotValue(int channel, int knot) const;
    /// Moves knot @p knot of @p channel to position @p x (kept between its neighbours), value @p y.
    void moveKnot(int channel, int knot, double x, double y);
    int insertKnot(int channel, double x, double y);
    void deleteKnot(int channel, int knot);
    Selection knotAt(const QPointF& p) const;
    void commit(bool dragging);
    QString channelName(int channel) const;

    TransferFunction tf_;
    std::optional<Histogram> histogram_;
    bool logScale_ = false;
    ColourSpace space_ = ColourSpace::Rgba;
    double domainMin_ = 0.0, domainMax_ = 1.0;
    std::string unit_;

    Selection selected_;
    bool dragging_ = false;
    QPointF hover_{-1, -1};
};

}  // namespace bauvox::app
