#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "ProgressBar.hpp"

using bauvox::app::ProgressBar;

namespace {

/// Output of a ProgressBar into memory, read back as a string.
class Captured {
public:
    Captured() : file_(open_memstream(&buffer_, &size_)) {}
    ~Captured() {
        std::fclose(file_);
        std::free(buffer_);
    }
    Captured(const Captured&) = delete;
    Captured& operator=(const Captured&) = delete;
    std::FILE* file() const { return file_; }
    std::string text() {
        std::fflush(file_);
        return std::string(buffer_, size_);
    }

private:
    char* buffer_ = nullptr;
    std::size_t size_ = 0;
    std::FILE* file_;
};

}  // namespace

TEST(ProgressBar, StaysQuietForTheFirstSecond) {
    Captured out;
    double now = 0.0;
    ProgressBar bar(out.file(), true, [&] { return now; });
    const auto progress = bar.callback();
    now = 0.5;
    EXPECT_TRUE(progress(0.9, "reading"));
    bar.finish();
    EXPECT_EQ(out.text(), "");
    EXPECT_FALSE(bar.drawn());
}

TEST(ProgressBar, DrawsAfterASecondAtMostTenTimesASecondAndClearsItsLine) {
    Captured out;
    double now = 0.0;
    ProgressBar bar(out.file(), true, [&] { return now; });
    const auto first = bar.callback(0.0, 0.5), second = bar.callback(0.5, 1.0);
    now = 1.5;
    first(0.5, "reading");
    const std::string once = out.text();
    EXPECT_NE(once.find("[========"), std::string::npos) << once;
    EXPECT_NE(once.find(" 25% reading"), std::string::npos) << once;
    now = 1.55;
    first(0.6, "reading");  // within 0.1 s of the last draw: skipped
    EXPECT_EQ(out.text(), once);
    now = 1.7;
    second(1.0, "writing");  // done: always drawn
    EXPECT_NE(out.text().find("100% writing"), std::string::npos);
    bar.finish();
    const std::string all = out.text();
    EXPECT_EQ(all.back(), '\r') << "the line is blanked and the cursor back at its start";
    EXPECT_TRUE(bar.drawn());
}

TEST(ProgressBar, DisabledDrawsNothing) {
    Captured out;
    double now = 5.0;
    ProgressBar bar(out.file(), false, [&] { return now; });
    now = 100.0;
    bar.callback()(0.5, "reading");
    EXPECT_EQ(out.text(), "");
    setenv("BAUVOX_PROGRESS", "always", 1);
    EXPECT_TRUE(ProgressBar::interactive(out.file()));
    setenv("BAUVOX_PROGRESS", "never", 1);
    EXPECT_FALSE(ProgressBar::interactive(out.file()));
    unsetenv("BAUVOX_PROGRESS");
    EXPECT_FALSE(ProgressBar::interactive(out.file()));  // memory is not a terminal
}
