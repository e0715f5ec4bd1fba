#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/TextFile.hpp"

using namespace bauvox;

namespace {

/// Expects @p read to throw a FileError that starts with @p file's path and contains @p fragment.
template <typename Read>
void expectFileError(Read read, const std::filesystem::path& file, const std::string& fragment) {
    try {
        read();
        ADD_FAILURE() << "expected a FileError about " << file;
    } catch (const FileError& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0u) << message;
        EXPECT_NE(message.find(fragment), std::string::npos) << message;
    }
}

}  // namespace

TEST(TextFile, ReadsTheWholeFileByteForByte) {
    test::TempDir dir;
    const std::string bytes = std::string("line one\r\nline two\n") + '\0' + "after a NUL\xff";
    std::ofstream(dir / "a.txt", std::ios::binary) << bytes;
    EXPECT_EQ(readSmallTextFile(dir / "a.txt", "test file"), bytes);
    std::ofstream(dir / "empty.txt", std::ios::binary).flush();
    EXPECT_EQ(readSmallTextFile(dir / "empty.txt", "test file"), "");
}

TEST(TextFile, RefusesWhatIsNotASmallRegularFile) {
    test::TempDir dir;
    expectFileError([&] { readSmallTextFile(dir / "missing.json", "scene file"); }, dir / "missing.json", "no such file");
    expectFileError([&] { readSmallTextFile(dir.path(), "scene file"); }, dir.path(), "is not a regular file, so not a scene file");
    // A FIFO would block an open() for reading until a writer came: refused before opening.
    ASSERT_EQ(mkfifo((dir / "pipe.json").c_str(), 0600), 0);
    expectFileError([&] { readSmallTextFile(dir / "pipe.json", "survey file"); }, dir / "pipe.json", "not a regular file");
    // One byte over the limit is refused, with both sizes named; exactly the limit is read.
    std::ofstream(dir / "big.csv", std::ios::binary) << std::string(101, 'x');
    expectFileError([&] { readSmallTextFile(dir / "big.csv", "track file", 100); }, dir / "big.csv",
                          "is 101 bytes; a track file is text of a few KiB (at most 100 bytes are read)");
    EXPECT_EQ(readSmallTextFile(dir / "big.csv", "track file", 101).size(), 101u);
}

TEST(TextFile, TheDefaultLimitIsSixtyFourMebibytes) {
    test::TempDir dir;
    // A sparse file: its size is over the limit without writing 64 MiB.
    { std::ofstream(dir / "huge.json", std::ios::binary).flush(); }
    std::filesystem::resize_file(dir / "huge.json", kMaxSmallTextFileBytes + 1);
    expectFileError([&] { readSmallTextFile(dir / "huge.json", "scene file"); }, dir / "huge.json",
                          "is 64 MiB; a scene file is text of a few KiB (at most 64 MiB are read)");
}
