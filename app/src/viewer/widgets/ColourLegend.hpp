#pragma once

#include <string>

#include <QWidget>

#include "bauvox/core/TransferFunction.hpp"

namespace bauvox::app {

/// The colour legend of a layer: the transfer function's colours as a bar (the upper half opaque,
/// the lower half with its opacity over a checkerboard), labelled with data values at "nice" ticks
/// and the unit.
class ColourLegend : public QWidget {
    Q_OBJECT
public:
    explicit ColourLegend(QWidget* parent = nullptr);
    /// The table, the data values at its ends and their unit ("m/s"; may be empty).
    void setLegend(const TransferFunction& tf, double min, double max, const std::string& unit);

    /// The tick labels drawn, left to right (for tests and accessibility).
    const QStringList& tickLabels() const noexcept { return labels_; }

    QSize sizeHint() const override;

protected:
    void paintEvent(QPaintEvent* event) override;

private:
    TransferFunction tf_;
    double min_ = 0.0, max_ = 1.0;
    std::string unit_;
    QStringList labels_;
    std::vector<double> ticks_;
    void updateTicks();
};

}  // namespace bauvox::app
