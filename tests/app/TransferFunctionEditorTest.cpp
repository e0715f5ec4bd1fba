// The colour panel: knots edited with the mouse in the transfer-function editor, presets, the
// histogram, the legend and colour-table files; each edit reaches the scene and the view.

#include <QComboBox>
#include <QCheckBox>

#include <fstream>

#include "ViewerFixture.hpp"
#include "bauvox/core/Histogram.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "viewer/panels/ColourPanel.hpp"
#include "viewer/widgets/ColourLegend.hpp"
#include "viewer/widgets/TransferFunctionEditor.hpp"

using namespace bauvox;
using app::ParameterGroup;
using app::TransferFunctionEditor;

class TransferFunctionEditorTest : public test::ViewerTest {
protected:
    app::ColourPanel* openColourPanel(std::size_t layer) {
        auto* panel = qobject_cast<app::ColourPanel*>(select(ParameterGroup::Colour, layer));
        EXPECT_NE(panel, nullptr);
        return panel;
    }
    /// Drags with the left button from @p from to @p to in @p widget (press, moves, release).
    static void drag(QWidget* widget, QPoint from, QPoint to) {
        QTest::mousePress(widget, Qt::LeftButton, Qt::NoModifier, from);
        for (int i = 1; i <= 4; ++i) {
            const QPoint p = from + (to - from) * i / 4;
            QMouseEvent move(QEvent::MouseMove, QPointF(p), widget->mapToGlobal(QPointF(p)), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
            QCoreApplication::sendEvent(widget, &move);
        }
        QTest::mouseRelease(widget, Qt::LeftButton, Qt::NoModifier, to);
    }
};

TEST_F(TransferFunctionEditorTest, ClickingTheAlphaChannelInsertsAKnotThatDraggingMoves) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    const Image before = viewImage();
    TransferFunctionEditor* editor = openColourPanel(velocity)->editor();
    const auto knotsBefore = document().scene().volumes[velocity].transferFunction.opacityKnots();
    // Press at 45 % of the range, 10 % opacity; drag up to 90 %.
    const QPoint press = editor->pointFor(TransferFunctionEditor::kAlphaChannel, 0.45, 0.1).toPoint();
    const QPoint release = editor->pointFor(TransferFunctionEditor::kAlphaChannel, 0.45, 0.9).toPoint();
    drag(editor, press, release);
    const auto& knots = document().scene().volumes[velocity].transferFunction.opacityKnots();
    ASSERT_EQ(knots.size(), knotsBefore.size() + 1);
    const auto inserted = std::find_if(knots.begin(), knots.end(), [](const OpacityKnot& k) { return std::abs(k.position - 0.45) < 0.01; });
    ASSERT_NE(inserted, knots.end());
    EXPECT_NEAR(inserted->alpha, 0.9, 0.02);
    const Image after = expectViewMatchesReference();
    EXPECT_GT(changeBetween(before, after), 0.5) << "mid speeds became opaque";
    // One drag, one undo step.
    document().undoStack()->undo();
    EXPECT_EQ(document().scene().volumes[velocity].transferFunction.opacityKnots(), knotsBefore);
}

TEST_F(TransferFunctionEditorTest, RightClickDeletesAKnotButTheLastOneStays) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    TransferFunctionEditor* editor = openColourPanel(velocity)->editor();
    const std::size_t count = document().scene().volumes[velocity].transferFunction.opacityKnots().size();
    QTest::mouseClick(editor, Qt::RightButton, Qt::NoModifier, editor->knotPoint(TransferFunctionEditor::kAlphaChannel, 1).toPoint());
    EXPECT_EQ(document().scene().volumes[velocity].transferFunction.opacityKnots().size(), count - 1);
    for (std::size_t i = 0; i < count + 2; ++i) {
        QTest::mouseClick(editor, Qt::RightButton, Qt::NoModifier, editor->knotPoint(TransferFunctionEditor::kAlphaChannel, 0).toPoint());
    }
    EXPECT_EQ(document().scene().volumes[velocity].transferFunction.opacityKnots().size(), 1u);
    expectViewMatchesReference();
}

TEST_F(TransferFunctionEditorTest, AColourChannelKnotChangesOnlyItsComponent) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    TransferFunctionEditor* editor = openColourPanel(velocity)->editor();
    const TransferFunction before = document().scene().volumes[velocity].transferFunction;
    // Drag the red component of colour knot 2 to zero.
    const QPointF knot = editor->knotPoint(0, 2);
    drag(editor, knot.toPoint(), editor->pointFor(0, before.colourKnots()[2].position, 0.0).toPoint());
    const TransferFunction& after = document().scene().volumes[velocity].transferFunction;
    ASSERT_EQ(after.colourKnots().size(), before.colourKnots().size());
    EXPECT_NEAR(after.colourKnots()[2].rgb.r, 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(after.colourKnots()[2].rgb.g, before.colourKnots()[2].rgb.g);
    EXPECT_DOUBLE_EQ(after.colourKnots()[2].rgb.b, before.colourKnots()[2].rgb.b);
    EXPECT_NEAR(after.colourKnots()[2].position, before.colourKnots()[2].position, 0.01);
    EXPECT_TRUE(after.presetName().empty()) << "edited colours are no longer the preset";
    expectViewMatchesReference();
}

TEST_F(TransferFunctionEditorTest, InsertingInHsvKeepsTheOtherChannels) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    auto* panel = openColourPanel(velocity);
    TransferFunctionEditor* editor = panel->editor();
    editor->setColourSpace(TransferFunctionEditor::ColourSpace::Hsva);
    const TransferFunction before = document().scene().volumes[velocity].transferFunction;
    // Insert on the value (V) channel exactly on the curve: the table must not change colour anywhere.
    const double x = 0.3;
    const double v = std::max({before.evaluate(x).r, before.evaluate(x).g, before.evaluate(x).b});
    QTest::mouseClick(editor, Qt::MiddleButton, Qt::NoModifier, editor->pointFor(2, x, v).toPoint());
    const TransferFunction& after = document().scene().volumes[velocity].transferFunction;
    EXPECT_EQ(after.colourKnots().size(), before.colourKnots().size() + 1);
    for (double probe : {0.0, 0.1, 0.25, 0.35, 0.6, 1.0}) {
        EXPECT_NEAR(after.evaluate(probe).g, before.evaluate(probe).g, 0.02) << "at " << probe;
    }
}

TEST_F(TransferFunctionEditorTest, PresetsHistogramAndLegendFollowTheLayer) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    auto* panel = openColourPanel(velocity);
    // The histogram of the shown step over the value range arrives from the background.
    ASSERT_TRUE(QTest::qWaitFor([&] {
        panel->refresh();
        return panel->histogramReady();
    }, 20000));
    const auto volume = document().layerVolume(velocity);
    const Histogram expected = computeHistogram(*volume, 0, 0.0, 0.8, app::ColourPanel::kHistogramBins);
    ASSERT_TRUE(panel->editor()->histogram());
    EXPECT_EQ(panel->editor()->histogram()->counts, expected.counts);
    EXPECT_GT(expected.peak(), 0u);
    // The legend labels data values in the layer's unit.
    const QStringList labels = panel->legend()->tickLabels();
    ASSERT_GE(labels.size(), 3);
    EXPECT_EQ(labels.front(), QStringLiteral("0.0"));
    EXPECT_EQ(labels.back(), QStringLiteral("0.8"));
    // Choosing a preset replaces the colours and keeps the opacity.
    const auto opacity = document().scene().volumes[velocity].transferFunction.opacityKnots();
    const int viridis = panel->presetCombo()->findText(QStringLiteral("viridis"));
    ASSERT_GT(viridis, 0);
    panel->presetCombo()->setCurrentIndex(viridis);
    panel->presetCombo()->activated(viridis);
    EXPECT_EQ(document().scene().volumes[velocity].transferFunction.presetName(), "viridis");
    EXPECT_EQ(document().scene().volumes[velocity].transferFunction.opacityKnots(), opacity);
    expectViewMatchesReference();
    panel->logScaleCheck()->setChecked(true);  // drawing option only
    EXPECT_EQ(document().scene().volumes[velocity].transferFunction.presetName(), "viridis");
}

TEST_F(TransferFunctionEditorTest, ColourTablesSaveAndLoad) {
    openSample();
    const std::size_t velocity = layerIndex("air velocity");
    const std::size_t temperature = layerIndex("temperature");
    test::TempDir dir;
    const auto file = dir / "velocity-table.json";
    auto* panel = openColourPanel(velocity);
    panel->saveColourTable(QString::fromStdString(file.string()));
    EXPECT_EQ(readColourTableFile(file), document().scene().volumes[velocity].transferFunction);
    // Loaded into the other layer, as its colour table.
    panel = openColourPanel(temperature);
    panel->loadColourTable(QString::fromStdString(file.string()));
    EXPECT_EQ(document().scene().volumes[temperature].transferFunction, document().scene().volumes[velocity].transferFunction);
    expectViewMatchesReference();
    // A broken file is an error naming it; the layer keeps its table.
    std::ofstream(dir / "broken.json") << "{\"bauvox_colour_table\": 1, \"transfer_function\": {\"preset\": \"nope\"}}";
    const TransferFunction kept = document().scene().volumes[temperature].transferFunction;
    try {
        panel->loadColourTable(QString::fromStdString((dir / "broken.json").string()));
        ADD_FAILURE() << "no error";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("broken.json"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("transfer_function.preset"), std::string::npos) << e.what();
    }
    EXPECT_EQ(document().scene().volumes[temperature].transferFunction, kept);
}
