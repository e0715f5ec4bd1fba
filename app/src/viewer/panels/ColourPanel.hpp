#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <tuple>

#include <QFutureWatcher>

#include "bauvox/core/Histogram.hpp"
#include "viewer/panels/ScenePanel.hpp"

class QCheckBox;
class QComboBox;
class QPushButton;

namespace bauvox::app {

class ColourLegend;
class TransferFunctionEditor;

/// "Colour": the layer's transfer function in the editor, over the histogram of the shown time
/// step (linear or log counts), with the colour legend under it; colour presets, opacity shapes,
/// and colour tables saved to and loaded from files.
class ColourPanel : public ScenePanel {
    Q_OBJECT
public:
    /// Bins of the histogram behind the curves.
    static constexpr std::size_t kHistogramBins = 128;

    explicit ColourPanel(SceneDocument& document, QWidget* parent = nullptr);
    ~ColourPanel() override;

    TransferFunctionEditor* editor() const noexcept { return editor_; }
    ColourLegend* legend() const noexcept { return legend_; }
    QComboBox* presetCombo() const noexcept { return preset_; }
    QCheckBox* logScaleCheck() const noexcept { return logScale_; }
    /// True once the histogram for the shown layer and range is drawn (it is computed in the background).
    bool histogramReady() const noexcept { return histogramShown_; }

    /// Loads / saves the layer's colour table (what the buttons do after asking for the file).
    /// @throws FileError.
    void loadColourTable(const QString& file);
    void saveColourTable(const QString& file) const;

protected:
    void showValues() override;

private:
    /// The grid (a Volume or a BrickedVolume), its step and the binned range.
    using HistogramKey = std::tuple<const void*, std::size_t, double, double>;
    void requestHistogram();

    TransferFunctionEditor* editor_;
    ColourLegend* legend_;
    QComboBox* preset_;
    QComboBox* opacity_;
    QComboBox* space_;
    QCheckBox* logScale_;

    std::map<HistogramKey, Histogram> histograms_;
    std::optional<HistogramKey> pending_;
    std::optional<HistogramKey> shownKey_;
    bool histogramShown_ = false;
    QFutureWatcher<Histogram> watcher_;
};

}  // namespace bauvox::app
