// The viewer's Animation dock: keyframes recorded from the view, the preview and the export, checked
// against the core's evaluation and against `bauvox animate`.

#include <QSignalSpy>

#include <fstream>
#include <iterator>

#include "ViewerFixture.hpp"
#include "bauvox/core/Animation.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "viewer/ImportDialog.hpp"
#include "viewer/AnimationPanel.hpp"
#include "viewer/BackgroundTask.hpp"

namespace bauvox::test {
namespace {

namespace fs = std::filesystem;

class AnimationPanelTest : public ViewerTest {
protected:
    app::AnimationPanel* panel() { return window_->animationPanel(); }

    /// Records two keys from two views: the sample's camera at 0 s, the view along X at 2 s.
    void recordTwoViews() {
        ASSERT_TRUE(panel()->addCameraKeyframe());
        first_ = view()->currentCamera();
        view()->viewAlongAxis(0);
        second_ = view()->currentCamera();
        ASSERT_NE(first_.position, second_.position);
        ASSERT_TRUE(panel()->addCameraKeyframe());
        ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    }

    static std::string bytesOf(const fs::path& file) {
        std::ifstream in(file, std::ios::binary);
        return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    }

    Camera first_, second_;
};

void expectView(const CameraView& key, const Camera& camera) {
    EXPECT_EQ(key.position, camera.position);
    EXPECT_EQ(key.target, camera.target);
    EXPECT_EQ(key.up, camera.up);
    EXPECT_EQ(key.fovYDegrees, camera.fovYDegrees);
}

TEST_F(AnimationPanelTest, twoViewsBecomeTwoCameraKeysAndUndoRemovesOne) {
    openSample();
    ASSERT_FALSE(document().scene().animation);
    const int undoBefore = document().undoStack()->count();
    recordTwoViews();
    const auto& animation = document().scene().animation;
    ASSERT_TRUE(animation);
    ASSERT_EQ(animation->camera.size(), 2u);
    EXPECT_EQ(animation->camera[0].at, 0.0);
    EXPECT_EQ(animation->camera[1].at, app::kKeyframeSpacing);
    expectView(animation->camera[0].view, first_);
    expectView(animation->camera[1].view, second_);
    // The sample's layers have one time step each: no time keys.
    EXPECT_TRUE(animation->time.empty());
    // The video reaches the last key: 2 s at 25 frames/s, frames 0..50.
    EXPECT_EQ(animation->fps, 25);
    EXPECT_EQ(animation->frameCount, 51);
    EXPECT_EQ(document().undoStack()->count(), undoBefore + 2);
    EXPECT_EQ(panel()->rows().size(), 2u);

    // Saved, the scene file holds the keys as `bauvox animate` reads them.
    TempDir dir;
    const fs::path saved = dir / "keyed.json";
    ASSERT_TRUE(window_->saveAs(saved));
    EXPECT_EQ(readSceneFile(saved).animation, animation);

    document().undoStack()->undo();
    ASSERT_TRUE(document().scene().animation);
    ASSERT_EQ(document().scene().animation->camera.size(), 1u);
    expectView(document().scene().animation->camera[0].view, first_);
    EXPECT_EQ(panel()->rows().size(), 1u);
}

TEST_F(AnimationPanelTest, retimingAndDeletingKeysAreOneUndoStepEach) {
    openSample();
    recordTwoViews();
    const int undoBefore = document().undoStack()->count();
    // Onto the other key's time: refused, nothing changes.
    EXPECT_FALSE(panel()->setKeyTime(1, 0.0));
    EXPECT_EQ(errors_.size(), 1);
    errors_.clear();
    // The first key after the second: the list re-sorts.
    ASSERT_TRUE(panel()->setKeyTime(0, 3.0));
    const auto& keys = document().scene().animation->camera;
    ASSERT_EQ(keys.size(), 2u);
    EXPECT_EQ(keys[0].at, 2.0);
    expectView(keys[0].view, second_);
    EXPECT_EQ(keys[1].at, 3.0);
    expectView(keys[1].view, first_);
    EXPECT_EQ(document().scene().animation->frameCount, 76);
    panel()->removeKey(0);
    ASSERT_EQ(document().scene().animation->camera.size(), 1u);
    expectView(document().scene().animation->camera[0].view, first_);
    EXPECT_EQ(document().undoStack()->count(), undoBefore + 2);
    EXPECT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
}

TEST_F(AnimationPanelTest, previewShowsTheCoreEvaluationAndStopRestoresTheView) {
    openSample();
    recordTwoViews();
    const Scene before = document().scene();
    const int undoBefore = document().undoStack()->count();
    const Animation animation = *document().scene().animation;
    const Camera base = view()->currentCamera();

    const long long midpoint = animation.frameCount / 2;  // frame 25: video time 1 s, between the keys
    panel()->showPreviewFrame(midpoint);
    const FrameState expected = frameState(animation, base, document().scene().time.current, midpoint);
    ASSERT_TRUE(view()->animationFrame());
    const Camera shown = view()->shownCamera();
    EXPECT_EQ(shown.position, expected.camera.position);
    EXPECT_EQ(shown.target, expected.camera.target);
    EXPECT_EQ(shown.up, expected.camera.up);
    EXPECT_EQ(shown.fovYDegrees, expected.camera.fovYDegrees);
    EXPECT_EQ(shown.nearPlane, base.nearPlane);
    // Between the keys, on neither.
    EXPECT_NE(shown.position, first_.position);
    EXPECT_NE(shown.position, second_.position);
    // The view draws that frame: at full quality once still, it matches the CPU reference of the
    // scene with the frame applied (as `bauvox animate` applies it).
    const Image shownImage = viewImage();
    SceneData data = document().renderData();
    applyFrameState(expected, data.scene);
    const Image reference = render::ReferenceRenderer().render(render::prepareFrame(data, view()->width(), view()->height()));
    ASSERT_EQ(shownImage.width, reference.width);
    ASSERT_EQ(shownImage.height, reference.height);
    const ImageDifference d = compareImages(shownImage, reference);
    EXPECT_LE(d.meanAbs, 1.0) << "preview frame vs CPU reference";
    EXPECT_LE(d.fractionOver8, 0.02);

    panel()->stopPreview();
    EXPECT_FALSE(view()->animationFrame());
    EXPECT_EQ(view()->shownCamera().position, second_.position);
    // The preview is no edit.
    EXPECT_EQ(document().scene(), before);
    EXPECT_EQ(document().undoStack()->count(), undoBefore);

    // Played: it runs to the last frame and gives the view back.
    document().edit(QStringLiteral("short"), [](Scene& s) {
        s.animation->fps = 50;
        s.animation->frameCount = 4;
    });
    panel()->startPreview();
    EXPECT_TRUE(panel()->isPreviewing());
    ASSERT_TRUE(QTest::qWaitFor([&] { return !panel()->isPreviewing(); }, 10000));
    EXPECT_FALSE(view()->animationFrame());
    EXPECT_EQ(view()->shownCamera().position, second_.position);
}

TEST_F(AnimationPanelTest, exportedPngsAreTheBytesBauvoxAnimateWrites) {
    openSample();
    recordTwoViews();
    // Three frames: 0 s (first key), 1 s (between), 2 s (second key).
    document().edit(QStringLiteral("three frames"), [](Scene& s) {
        s.animation->fps = 1;
        s.animation->frameCount = 3;
    });
    TempDir dir;
    const fs::path scene = dir / "keyed.json";
    ASSERT_TRUE(window_->saveAs(scene));

    app::BackgroundTask* task = panel()->startExport((dir / "viewer_%04d.png").string(), 96, 64);
    ASSERT_TRUE(task) << errors_.join("\n").toStdString();
    bool done = false, succeeded = false;
    QObject::connect(task, &app::BackgroundTask::succeeded, [&] { succeeded = true; });
    QObject::connect(task, &app::BackgroundTask::finished, [&] { done = true; });
    ASSERT_TRUE(QTest::qWaitFor([&] { return done; }, 300000));
    ASSERT_TRUE(succeeded) << errors_.join("\n").toStdString();

    const CommandResult r = runBauvox({"animate", scene.string(), "-o", (dir / "cli_%04d.png").string(), "--size", "96x64"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (int f = 0; f < 3; ++f) {
        const std::string n = std::to_string(f);
        const fs::path mine = dir / ("viewer_000" + n + ".png"), theirs = dir / ("cli_000" + n + ".png");
        ASSERT_TRUE(fs::exists(mine)) << mine;
        ASSERT_TRUE(fs::exists(theirs)) << theirs;
        const Image image = readPng(mine);
        EXPECT_EQ(image.width, 96);
        EXPECT_EQ(image.height, 64);
        // The last key looks along X at the room's outer wall: a plain picture.
        if (f < 2) {
            EXPECT_GT(distinctColours(image), 8u) << "frame " << f << " is nearly blank";
        }
        if (f > 0) {
            EXPECT_GT(compareImages(image, readPng(dir / ("viewer_000" + std::to_string(f - 1) + ".png"))).meanAbs, 1.0) << "frame " << f;
        }
        EXPECT_EQ(bytesOf(mine), bytesOf(theirs)) << "frame " << f;
    }
    EXPECT_FALSE(fs::exists(dir / "viewer_0003.png"));
    // For looking at: BAUVOX_KEEP_ANIMATION_FRAMES=DIR copies the frames there.
    if (const char* keep = std::getenv("BAUVOX_KEEP_ANIMATION_FRAMES")) {
        for (int f = 0; f < 3; ++f) {
            const std::string name = "viewer_000" + std::to_string(f) + ".png";
            fs::copy_file(dir / name, fs::path(keep) / name, fs::copy_options::overwrite_existing);
        }
    }
}

TEST_F(AnimationPanelTest, aSceneWithTimeStepsGetsTimeKeysThatThePreviewFollows) {
    openSample();
    // A two-step series inside the room.
    TempDir dir;
    Volume series({12, 10, 8}, ScalarType::Float32, 2);
    for (std::size_t step = 0; step < 2; ++step) {
        const auto values = series.mutableValues<float>(step);
        for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(step) + 0.5f;
    }
    series.setName("series");
    series.setSpacing(glm::dvec3(0.2));
    series.setOrigin(glm::dvec3(1.0, 1.0, 0.5));
    series.setTimes({0.0, 60.0});
    importVolumeAsLayer(series, dir.path() / "series.vdb", RenderMode::Maximum);

    document().edit(QStringLiteral("time"), [](Scene& s) { s.time.current = 10.0; });
    ASSERT_TRUE(panel()->addCameraKeyframe());
    view()->viewAlongAxis(0);
    document().edit(QStringLiteral("time"), [](Scene& s) { s.time.current = 50.0; });
    ASSERT_TRUE(panel()->addCameraKeyframe());
    const Animation animation = *document().scene().animation;
    EXPECT_EQ(animation.time, (std::vector<ValueKeyframe>{{0.0, 10.0}, {2.0, 50.0}}));
    EXPECT_EQ(panel()->rows().size(), 4u);

    panel()->showPreviewFrame(25);
    ASSERT_TRUE(view()->animationFrame());
    EXPECT_DOUBLE_EQ(view()->animationFrame()->sceneTime, 30.0) << "halfway between the time keys";
    EXPECT_EQ(view()->animationFrame()->sceneTime, frameState(animation, view()->currentCamera(), 50.0, 25).sceneTime);
    EXPECT_EQ(document().scene().time.current, 50.0) << "the preview does not move the document's time";
    panel()->stopPreview();
    EXPECT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
}

TEST_F(AnimationPanelTest, anMp4ExportWritesAVideoAndACancelledOneLeavesNothing) {
    openSample();
    recordTwoViews();
    document().edit(QStringLiteral("short"), [](Scene& s) {
        s.animation->fps = 2;
        s.animation->frameCount = 5;
    });
    TempDir dir;
    const auto run = [&](const fs::path& file, bool cancel) {
        app::BackgroundTask* task = panel()->startExport(file.string(), 64, 48);
        EXPECT_TRUE(task) << errors_.join("\n").toStdString();
        if (!task) return std::string("none");
        std::string outcome;
        QObject::connect(task, &app::BackgroundTask::succeeded, [&] { outcome = "succeeded"; });
        QObject::connect(task, &app::BackgroundTask::cancelled, [&] { outcome = "cancelled"; });
        QObject::connect(task, &app::BackgroundTask::failed, [&](const QString& m) { outcome = "failed: " + m.toStdString(); });
        if (cancel) task->cancel();
        EXPECT_TRUE(QTest::qWaitFor([&] { return !outcome.empty(); }, 300000));
        return outcome;
    };
    EXPECT_EQ(run(dir / "film.mp4", false), "succeeded");
    EXPECT_GT(fs::file_size(dir / "film.mp4"), 0u);
    EXPECT_EQ(run(dir / "cancelled.mp4", true), "cancelled");
    EXPECT_FALSE(fs::exists(dir / "cancelled.mp4"));
    EXPECT_FALSE(fs::exists(dir / "cancelled.mp4.partial"));
    // An unwritable place fails with a message.
    EXPECT_EQ(run(dir / "no such folder" / "film.mp4", false).rfind("failed: ", 0), 0u);
    EXPECT_EQ(errors_.size(), 1) << errors_.join("\n").toStdString();
}

TEST_F(AnimationPanelTest, exportErrorsAreReported) {
    openSample();
    EXPECT_FALSE(panel()->startExport("/tmp/none.mp4", 96, 64));  // no animation yet
    ASSERT_EQ(errors_.size(), 1);
    errors_.clear();
    recordTwoViews();
    EXPECT_FALSE(panel()->startExport("/tmp/frames.png", 96, 64));  // no %d
    EXPECT_FALSE(panel()->startExport("/tmp/odd.mp4", 95, 64));     // odd width for 4:2:0
    EXPECT_FALSE(panel()->startExport("/tmp/film.avi", 96, 64));
    EXPECT_EQ(errors_.size(), 3) << errors_.join("\n").toStdString();
}

}  // namespace
}  // namespace bauvox::test
