// The viewer on a sparse OpenVDB layer kept only as bricks (the sparse-grid rule,
// importers::readLayerGrid): it opens without densifying, draws as the CPU reference does, the panels
// show the bricks' values, and lit modes are refused as the scene loader refuses them.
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

TEST_F(ViewerBricksTest, LitModesAreRefusedForALayerKeptOnlyAsBricks) {
    test::TempDir dir;
    writeTwoFarBalls(dir.path() / "balls.vdb", 220);
    writeScene(dir.path() / "scene.json", "maximum", "[-40, -25, 55]");
    ScopedMemoryLimit cap(std::uint64_t{24} << 20);
    ASSERT_TRUE(window_->openScene(dir.path() / "scene.json"));
    waitUntilIdle();
    ASSERT_TRUE(document().layerBricks(0));

    // The mode combo does not offer the modes that always light; picking one anyway is refused.
    auto* shader = qobject_cast<app::ShaderPanel*>(select(app::ParameterGroup::Shader, 0));
    ASSERT_NE(shader, nullptr);
    QComboBox* combo = shader->modeCombo();
    const int boundary = combo->findData(static_cast<int>(RenderMode::Boundary), Qt::UserRole);
    const int cloud = combo->findData(static_cast<int>(RenderMode::Cloud), Qt::UserRole);
    ASSERT_GE(boundary, 0);
    ASSERT_GE(cloud, 0);
    auto* model = static_cast<QStandardItemModel*>(combo->model());
    EXPECT_FALSE(model->item(boundary)->isEnabled());
    EXPECT_TRUE(model->item(cloud)->isEnabled()) << "an unlit cloud draws bricks";
    combo->setCurrentIndex(boundary);
    QCoreApplication::processEvents();
    EXPECT_EQ(document().scene().volumes[0].mode, RenderMode::Maximum);
    EXPECT_EQ(combo->currentData(Qt::UserRole).toInt(), static_cast<int>(RenderMode::Maximum)) << "the combo shows the scene again";
    ASSERT_EQ(errors_.size(), 1);
    EXPECT_TRUE(errors_[0].contains(QStringLiteral("kept only as bricks"))) << errors_[0].toStdString();
    errors_.clear();

    // A lit cloud is refused too; an unlit one draws.
    EXPECT_FALSE(document().editLayer(0, QStringLiteral("Cloud"), [](VolumeLayer& v) {
        v.mode = RenderMode::Cloud;
        v.cloud.lighting = true;
    }));
    EXPECT_EQ(errors_.size(), 1);
    EXPECT_TRUE(errors_.join("\n").contains(QStringLiteral("cloud lighting"))) << errors_.join("\n").toStdString();
    errors_.clear();
    EXPECT_TRUE(document().editLayer(0, QStringLiteral("Cloud"), [](VolumeLayer& v) {
        v.mode = RenderMode::Cloud;
        v.cloud.lighting = false;
    }));
    expectViewMatchesReference();

    // A scene file asking for a lit mode on bricks opens (as a new document: nothing asks to save); the layer is not drawn and says why.
    writeScene(dir.path() / "lit.json", "boundary", "[-40, -25, 55]");
    document().reset(Scene{}, {});
    ASSERT_TRUE(window_->openScene(dir.path() / "lit.json"));
    waitUntilIdle();
    EXPECT_TRUE(document().renderData().scene.volumes.empty()) << "the lit layer is left out, not drawn wrong";
    EXPECT_TRUE(document().layerError(0).contains(QStringLiteral("cannot be lit yet"))) << document().layerError(0).toStdString();
    viewImage();  // no render error
    EXPECT_TRUE(document().editLayer(0, QStringLiteral("Render mode"), [](VolumeLayer& v) { v.mode = RenderMode::Maximum; }))
        << "changing it to an unlit mode is allowed";
    EXPECT_EQ(document().renderData().scene.volumes.size(), 1u);
    EXPECT_TRUE(document().layerError(0).isEmpty());
}

TEST_F(ViewerBricksTest, ImportingASparseGridInALitModeFallsBackAndSaysSo) {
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
    EXPECT_EQ(document().scene().volumes[balls].mode, RenderMode::Maximum);
    const QString said = window_->statusBar()->currentMessage();
    EXPECT_TRUE(said.contains(QStringLiteral("kept as bricks")) && said.contains(QStringLiteral("Boundary"))) << said.toStdString();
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
