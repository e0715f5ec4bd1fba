// The viewer on a sparse OpenVDB layer kept only as bricks (the sparse-grid rule,
// importers::readLayerGrid): it opens without densifying, draws as the CPU reference does in every
// mode (lit ones from the gradient computed from the bricks), and the panels show the bricks' values.
#include <openvdb/openvdb.h>

#include <QComboBox>
#include <QLabel>
#include <QStandardItemModel>
#include <QStatusBar>

#include <cstdlib>
#include <fstream>
#include <numeric>

#include "VdbTestGrids.hpp"
#include "ViewerFixture.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "viewer/panels/ColourPanel.hpp"
#include "viewer/panels/LayerPanels.hpp"
#include "viewer/widgets/TransferFunctionEditor.hpp"

namespace bauvox::test {
namespace {

namespace fs = std::filesystem;

/// A scene of the one layer "balls" (maximum over [0, 1]) looked at from @p eye towards the first ball.
void writeScene(const fs::path& file, const std::string& mode, const std::string& eye) {
    std::ofstream out(file);
    out << R"({"bauvox_scene": 1, "camera": {"position": )" << eye << R"(, "target": [20, 20, 20]},
               "render": {"step": 1.0, "background": [0, 0, 0]},
               "volumes": [{"name": "balls", "file": "balls.vdb", "mode": ")"
        << mode << R"(", "value_range": [0, 1]}]})";
}

class ViewerBricksTest : public ViewerTest {
protected:
    void SetUp() override {
        ViewerTest::SetUp();
        // Small: the CPU reference marches every ray through the whole box.
        window_->resize(420, 300);
    }
};

TEST_F(ViewerBricksTest, ASparseVdbLayerOpensAsBricksAndDrawsAsTheReference) {
    // Balls 200 voxels apart: a 233^3 box (the active one), 48 MiB as dense float32, over a 24 MiB cap; the bricks
    // (a few dozen of 34^3) fit, so the viewer keeps it as `bauvox render` does: bricks only.
    test::TempDir dir;
    writeTwoFarBalls(dir.path() / "balls.vdb", 220);
    writeScene(dir.path() / "scene.json", "maximum", "[-40, -25, 55]");
    auto cap = std::make_unique<ScopedMemoryLimit>(std::uint64_t{24} << 20);
    ASSERT_TRUE(window_->openScene(dir.path() / "scene.json"));
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    cap.reset();  // the dense grid is made below, to compare with

    ASSERT_EQ(document().layerVolume(0), nullptr) << "never densified";
    const auto bricks = document().layerBricks(0);
    ASSERT_NE(bricks, nullptr);
    EXPECT_EQ(bricks->dims(), (Dims3{233, 233, 233}));
    const SceneData data = document().renderData();
    ASSERT_EQ(layerBricks(data, 0), bricks.get()) << "the renderer is handed the bricks";
    const auto grid = document().layerGrid(0);
    ASSERT_TRUE(grid);
    EXPECT_TRUE(grid->bricked);
    EXPECT_EQ(grid->storedBricks, bricks->storedBrickCount());
    const ValueRange range = document().layerDataRange(0);
    EXPECT_DOUBLE_EQ(range.min, 0.0);
    EXPECT_NEAR(range.max, 1.0, 1e-6);
    ASSERT_TRUE(document().layerBounds(0));

    const Image shown = expectViewMatchesReference();
    EXPECT_GT(distinctColours(shown), 8u) << "the near ball shows";
    if (const char* keep = std::getenv("BAUVOX_KEEP_IMAGES")) writePng(shown, fs::path(keep) / "viewer-bricks-maximum.png");

    // The shader panel names the bricks and the data range; the colour panel bins the bricks.
    auto* shader = qobject_cast<app::ShaderPanel*>(select(app::ParameterGroup::Shader, 0));
    ASSERT_NE(shader, nullptr);
    const QString info = shader->infoLabel()->text();
    EXPECT_TRUE(info.contains(QStringLiteral("233 × 233 × 233"))) << info.toStdString();
    EXPECT_TRUE(info.contains(QStringLiteral("kept only as bricks"))) << info.toStdString();
    EXPECT_TRUE(info.contains(QStringLiteral("data from 0 to 1"))) << info.toStdString();
    auto* colour = qobject_cast<app::ColourPanel*>(select(app::ParameterGroup::Colour, 0));
    ASSERT_NE(colour, nullptr);
    ASSERT_TRUE(QTest::qWaitFor([&] { return colour->histogramReady(); }, 30000));
    const std::optional<Histogram>& histogram = colour->editor()->histogram();
    ASSERT_TRUE(histogram);
    const Histogram dense = computeHistogram(bricks->toVolume(), 0, 0.0, 1.0, app::ColourPanel::kHistogramBins);
    EXPECT_EQ(histogram->counts, dense.counts) << "the bricks' histogram is the dense grid's";
    EXPECT_EQ(std::accumulate(histogram->counts.begin(), histogram->counts.end(), std::uint64_t{0}) + histogram->below + histogram->above +
                  histogram->noData,
              std::uint64_t{233} * 233 * 233);

    // The value probe reads the bricks: the maximum through the middle of the view is the near ball's.
    const auto probe = view()->probeAt(QPoint(view()->width() / 2, view()->height() / 2));
    ASSERT_TRUE(probe);
    ASSERT_EQ(probe->layers.size(), 1u);
    EXPECT_TRUE(probe->layers[0].hit);
    EXPECT_GT(probe->layers[0].value, 0.5);
}

TEST_F(ViewerBricksTest, UnderAGpuBudgetBelowItsBricksTheViewShowsFramesWhileBricksStreamAndTheLastIsExact) {
    // The far ball seen alone under a budget of 9 slots (and the page table) for the 12 stored
    // bricks, filled first in brick order (the near ball's first), so the first frames draw
    // stand-ins for the far ball's bricks until they are uploaded.
    test::TempDir dir;
    writeTwoFarBalls(dir.path() / "balls.vdb", 220);
    std::ofstream(dir.path() / "scene.json") << R"({"bauvox_scene": 1, "camera": {"position": [290, 160, 270], "target": [220, 220, 220]},
        "render": {"step": 1.0, "background": [0, 0, 0]},
        "volumes": [{"name": "balls", "file": "balls.vdb", "mode": "maximum", "value_range": [0, 1]}]})";
    auto cap = std::make_unique<ScopedMemoryLimit>(std::uint64_t{24} << 20);  // kept only as bricks
    ASSERT_TRUE(window_->openScene(dir.path() / "scene.json"));
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    cap.reset();
    ASSERT_EQ(document().layerVolume(0), nullptr);
    ASSERT_EQ(document().layerBricks(0)->storedBrickCount(), 12u);
    view()->setGpuMemoryOverride(std::uint64_t{8 * 8 * 8 * 16 + 9 * 34 * 34 * 34 * 4});
    ASSERT_TRUE(QTest::qWaitFor([&] { return view()->lastFrameFullQuality(); }, 60000)) << view()->renderError().toStdString();
    EXPECT_GE(view()->streamedFrames(), 1) << "a frame with stand-ins was shown while its bricks streamed";
    EXPECT_TRUE(view()->renderError().isEmpty()) << view()->renderError().toStdString();
    const Image shown = expectViewMatchesReference();
    EXPECT_GT(distinctColours(shown), 8u) << "the far ball shows";
    if (const char* keep = std::getenv("BAUVOX_KEEP_IMAGES")) writePng(shown, fs::path(keep) / "viewer-bricks-streamed.png");
}

TEST_F(ViewerBricksTest, LitModesDrawALayerKeptOnlyAsBricks) {
    // The gradient is computed from the bricks: every mode is offered, and a lit one draws as the
    // reference does, from the bricks alone.
    test::TempDir dir;
    writeTwoFarBalls(dir.path() / "balls.vdb", 220);
    writeScene(dir.path() / "scene.json", "maximum", "[-40, -25, 55]");
    ScopedMemoryLimit cap(std::uint64_t{24} << 20);
    ASSERT_TRUE(window_->openScene(dir.path() / "scene.json"));
    waitUntilIdle();
    ASSERT_TRUE(document().layerBricks(0));

    auto* shader = qobject_cast<app::ShaderPanel*>(select(app::ParameterGroup::Shader, 0));
    ASSERT_NE(shader, nullptr);
    QComboBox* combo = shader->modeCombo();
    auto* model = static_cast<QStandardItemModel*>(combo->model());
    for (int i = 0; i < combo->count(); ++i) EXPECT_TRUE(model->item(i)->isEnabled()) << combo->itemText(i).toStdString();
    const int boundary = combo->findData(static_cast<int>(RenderMode::Boundary), Qt::UserRole);
    ASSERT_GE(boundary, 0);
    combo->setCurrentIndex(boundary);
    QCoreApplication::processEvents();
    EXPECT_EQ(document().scene().volumes[0].mode, RenderMode::Boundary);
    ASSERT_EQ(document().renderData().scene.volumes.size(), 1u);
    const Image surface = expectViewMatchesReference();
    EXPECT_GT(distinctColours(surface), 20u) << "the near ball's surface, lit";
    if (const char* keep = std::getenv("BAUVOX_KEEP_IMAGES")) writePng(surface, fs::path(keep) / "viewer-bricks-boundary-edited.png");

    // A lit cloud draws too.
    EXPECT_TRUE(document().editLayer(0, QStringLiteral("Cloud"), [](VolumeLayer& v) {
        v.mode = RenderMode::Cloud;
        v.cloud.lighting = true;
    }));
    expectViewMatchesReference();
    EXPECT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
}

TEST_F(ViewerBricksTest, ASceneWithABricksOnlyLayerInBoundaryModeOpensLit) {
    test::TempDir dir;
    writeTwoFarBalls(dir.path() / "balls.vdb", 220);
    writeScene(dir.path() / "lit.json", "boundary", "[-40, -25, 55]");
    ScopedMemoryLimit cap(std::uint64_t{24} << 20);
    ASSERT_TRUE(window_->openScene(dir.path() / "lit.json"));
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    ASSERT_EQ(document().layerVolume(0), nullptr) << "never densified";
    ASSERT_TRUE(document().layerBricks(0));
    EXPECT_TRUE(document().layerError(0).isEmpty()) << document().layerError(0).toStdString();
    ASSERT_EQ(document().renderData().scene.volumes.size(), 1u) << "the lit layer is drawn";
    const Image shown = expectViewMatchesReference();
    EXPECT_GT(distinctColours(shown), 20u) << "the near ball's surface, lit";
    if (const char* keep = std::getenv("BAUVOX_KEEP_IMAGES")) writePng(shown, fs::path(keep) / "viewer-bricks-boundary.png");
}

TEST_F(ViewerBricksTest, ImportingASparseGridInALitModeKeepsTheModeAndSaysItIsBricks) {
    test::TempDir dir;
    writeTwoFarBalls(dir.path() / "balls.vdb", 220);
    ScopedMemoryLimit cap(std::uint64_t{24} << 20);
    openSample();
    const std::size_t before = document().scene().volumes.size();
    app::ImportRequest request;
    request.file = dir.path() / "balls.vdb";
    request.grid = "balls";
    request.layerName = "balls";
    request.mode = RenderMode::Boundary;
    window_->startImport(request);
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    ASSERT_EQ(document().scene().volumes.size(), before + 1);
    const std::size_t balls = layerIndex("balls");
    ASSERT_TRUE(document().layerBricks(balls));
    EXPECT_EQ(document().scene().volumes[balls].mode, RenderMode::Boundary);
    const QString said = window_->statusBar()->currentMessage();
    EXPECT_TRUE(said.contains(QStringLiteral("kept as bricks"))) << said.toStdString();
}

TEST_F(ViewerBricksTest, AGridOfA4096BoxOpensAsBricksWithinTheMemoryCap) {
    // Two balls 4055 voxels apart: 254 GiB as dense float32. The viewer holds only the bricks.
    test::TempDir dir;
    writeTwoFarBalls(dir.path() / "balls.vdb", 4075);
    writeScene(dir.path() / "scene.json", "maximum", "[-40, -25, 55]");
    ScopedMemoryLimit cap(std::uint64_t{256} << 20);
    ASSERT_TRUE(window_->openScene(dir.path() / "scene.json"));
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    const auto bricks = document().layerBricks(0);
    ASSERT_NE(bricks, nullptr);
    EXPECT_EQ(bricks->dims(), (Dims3{4088, 4088, 4088}));
    EXPECT_LT(bricks->storedBytes(), std::uint64_t{256} << 20);
    const Image shown = expectViewMatchesReference();
    EXPECT_GT(distinctColours(shown), 8u) << "the near ball shows";
    if (const char* keep = std::getenv("BAUVOX_KEEP_IMAGES")) writePng(shown, fs::path(keep) / "viewer-bricks-4096.png");
    const Box3 box = *document().layerBounds(0);
    EXPECT_NEAR(box.max.x - box.min.x, 4087.0, 1.0);
}

}  // namespace
}  // namespace bauvox::test
