// Crash recovery (viewer/SceneRecovery): a session that ends without closing leaves its autosave
// for the next start; one that is still running, or closed cleanly, leaves nothing to offer. A
// crash is a forked child that saves and then _exit()s without running any destructor.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <memory>
#include <set>
#include <vector>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "viewer/SceneRecovery.hpp"

using namespace bauvox;
using app::SceneRecovery;
namespace fs = std::filesystem;

namespace {

Scene twoLayerScene(const fs::path& dataFolder) {
    Scene s;
    s.name = "Room 1.02";
    VolumeLayer air;
    air.name = "air";
    air.file = dataFolder / "air.vdb";
    air.mode = RenderMode::Boundary;
    VolumeLayer heat = air;
    heat.name = "heat";
    heat.file = dataFolder / "heat.h5";
    heat.mode = RenderMode::Maximum;
    s.volumes = {air, heat};
    return s;
}

/// Runs @p body in a child process that then ends abruptly (no destructors, no clean-up), as a
/// crash would.
void inCrashingProcess(const std::function<void()>& body) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        body();
        ::_exit(0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
}

std::size_t filesIn(const fs::path& folder) {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(folder), fs::directory_iterator()));
}

}  // namespace

TEST(SceneRecovery, ASessionThatEndedWithoutClosingIsOfferedWithItsScene) {
    test::TempDir dir;
    const fs::path folder = dir / "recovery";
    const Scene scene = twoLayerScene(dir / "data");
    inCrashingProcess([&] {
        auto* recovery = new SceneRecovery(folder);  // never deleted: the process "crashes"
        recovery->save(scene, dir / "project" / "scene.json");
    });

    const SceneRecovery next(folder);
    const auto orphans = next.orphans();
    ASSERT_EQ(orphans.size(), 1u);
    EXPECT_EQ(orphans[0].sceneFile, dir / "project" / "scene.json");
    EXPECT_EQ(orphans[0].sceneName, "Room 1.02");
    EXPECT_EQ(orphans[0].layers, 2u);
    EXPECT_EQ(orphans[0].savedAt.size(), 16u) << orphans[0].savedAt;  // "YYYY-MM-DD HH:MM"
    EXPECT_EQ(SceneRecovery::read(orphans[0]), scene) << "absolute paths: the scene reads back unchanged";

    SceneRecovery::forget(orphans[0]);
    EXPECT_TRUE(next.orphans().empty());
    EXPECT_EQ(filesIn(folder), 1u) << "only this session's lock is left";
}

TEST(SceneRecovery, ARunningSessionIsNotAnOrphanAndAlwaysIsAfterItEnds) {
    test::TempDir dir;
    const fs::path folder = dir / "recovery";
    const Scene scene = twoLayerScene(dir.path());
    auto running = std::make_unique<SceneRecovery>(folder);
    running->save(scene, {});
    ASSERT_TRUE(fs::exists(running->file()));
    const SceneRecovery other(folder);
    EXPECT_TRUE(other.orphans().empty()) << "its lock is held: the other viewer is still open";

    // A clean end removes the autosave: nothing to offer afterwards either.
    const fs::path file = running->file();
    running.reset();
    EXPECT_FALSE(fs::exists(file));
    EXPECT_TRUE(other.orphans().empty());
}

TEST(SceneRecovery, SessionsOpenedWithinOneMillisecondEachGetTheirOwnLock) {
    // Names once were the process id and the time in ms: two sessions opened in the same
    // millisecond shared a lock file, and the second failed to take it.
    test::TempDir dir;
    const fs::path folder = dir / "recovery";
    std::vector<std::unique_ptr<SceneRecovery>> open;
    std::set<fs::path> files;
    for (int i = 0; i < 64; ++i) {
        open.push_back(std::make_unique<SceneRecovery>(folder));
        files.insert(open.back()->file());
    }
    EXPECT_EQ(files.size(), open.size());
    EXPECT_EQ(filesIn(folder), open.size()) << "one lock each";
    EXPECT_TRUE(open.front()->orphans().empty()) << "every other session is alive";
}

TEST(SceneRecovery, DiscardRemovesTheAutosaveAndANewSceneHasNoOrigin) {
    test::TempDir dir;
    const fs::path folder = dir / "recovery";
    inCrashingProcess([&] {
        auto* recovery = new SceneRecovery(folder);
        recovery->save(twoLayerScene(dir.path()), dir / "a.json");
        recovery->save(twoLayerScene(dir.path()), {});  // saved as a new scene since: no origin
    });
    inCrashingProcess([&] {
        auto* recovery = new SceneRecovery(folder);
        recovery->save(twoLayerScene(dir.path()), dir / "b.json");
        recovery->discard();  // saved by the user before the crash
    });
    const SceneRecovery next(folder);
    const auto orphans = next.orphans();
    ASSERT_EQ(orphans.size(), 1u);
    EXPECT_TRUE(orphans[0].sceneFile.empty());
    EXPECT_EQ(filesIn(folder), 3u) << "the discarded session's stale lock was cleared: this lock, the orphan's file and lock";
}

TEST(SceneRecovery, ADamagedAutosaveIsNotOfferedAndIsLeftAlone) {
    test::TempDir dir;
    const fs::path folder = dir / "recovery";
    fs::path written;
    inCrashingProcess([&] {
        auto* recovery = new SceneRecovery(folder);
        recovery->save(twoLayerScene(dir.path()), {});
    });
    for (const auto& e : fs::directory_iterator(folder)) {
        if (e.path().extension() == ".json") written = e.path();
    }
    ASSERT_FALSE(written.empty());
    std::ofstream(written, std::ios::trunc) << "{\"bauvox_scene\": 1, \"volumes\": [";  // cut off mid-write
    const SceneRecovery next(folder);
    EXPECT_TRUE(next.orphans().empty());
    EXPECT_TRUE(fs::exists(written));
}

TEST(SceneRecovery, AFolderThatCannotBeMadeIsAnErrorNamingIt) {
    test::TempDir dir;
    std::ofstream(dir / "plain-file") << "x";
    try {
        SceneRecovery r(dir / "plain-file" / "recovery");
        FAIL() << "expected FileError";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("plain-file"), std::string::npos) << e.what();
    }
}
