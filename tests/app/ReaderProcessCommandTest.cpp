// The two library crashes of docs/fuzzing.md through the commands: `info`, `import` and
// `render` of a scene naming the file end in exit 1 and one clean message, never a signal.

#include <gtest/gtest.h>

#include <filesystem>

#include "DamagedFiles.hpp"
#include "TestSupport.hpp"

using namespace bauvox;
namespace fs = std::filesystem;

namespace {

/// A scene whose one layer shows @p volume.
fs::path sceneNaming(const fs::path& folder, const fs::path& volume) {
    return test::writeFile(folder / "scene.json",
                           "{\"bauvox_scene\": 1, \"volumes\": [{\"name\": \"damaged\", \"file\": \"" + volume.filename().string() +
                               "\", \"mode\": \"maximum\"}], \"render\": {\"size\": [32, 24]}}");
}

/// Every command on @p file: exit 1 and @p message after "bauvox: error: FILE: ".
void expectCleanErrors(const fs::path& folder, const fs::path& file, const std::string& message) {
    const std::string expected = "bauvox: error: " + file.string() + ": " + message;
    const auto info = test::runBauvox({"info", file.string()});
    EXPECT_EQ(info.exitCode, 1) << info.err;
    EXPECT_NE(info.err.find(expected), std::string::npos) << info.err;
    const auto import = test::runBauvox({"import", file.string(), "-o", (folder / "out.vdb").string()});
    EXPECT_EQ(import.exitCode, 1) << import.err;
    EXPECT_NE(import.err.find(expected), std::string::npos) << import.err;
    EXPECT_FALSE(fs::exists(folder / "out.vdb"));
    const auto render = test::runBauvox({"render", sceneNaming(folder, file).string(), "-o", (folder / "out.png").string(), "--reference"});
    EXPECT_EQ(render.exitCode, 1) << render.err;
    EXPECT_NE(render.err.find(message), std::string::npos) << render.err;
    EXPECT_FALSE(fs::exists(folder / "out.png"));
}

}  // namespace

TEST(ReaderProcessCommands, TheHdf5LibraryCrashIsACleanError) {
    test::TempDir dir;
    const fs::path file = test::damagedHdf5(dir.path());
    test::withPerturbedHeap();
    // In this process's reading the library takes bauvox down (the reason for the reader process).
    const auto trusted = test::runBauvox({"info", file.string(), "--trusted"});
    EXPECT_TRUE(trusted.exitCode == -1 || trusted.exitCode == 128 + 11) << "killed by SIGSEGV: " << trusted.exitCode << " " << trusted.err;
    expectCleanErrors(dir.path(), file, "the HDF5 library crashed while reading it (SIGSEGV); the file is probably damaged");
}

TEST(ReaderProcessCommands, OpenVdbTrustingACorruptLengthIsACleanError) {
    test::TempDir dir;
    const fs::path file = test::damagedVdb(dir.path());
    // The cap bounds the reader process: OpenVDB's 4 GiB allocation fails at once and cleanly.
    ::setenv("BAUVOX_MEMORY_LIMIT_MB", "256", 1);
    expectCleanErrors(dir.path(), file, "cannot read OpenVDB file: out of memory (a corrupt size in the file?)");
    ::unsetenv("BAUVOX_MEMORY_LIMIT_MB");
}
