#include <gtest/gtest.h>

#include <fstream>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/Image.hpp"

using namespace bauvox;

TEST(Image, PngRoundTripIsExact) {
    test::TempDir dir;
    Image image(7, 5);
    for (int y = 0; y < 5; ++y) {
        for (int x = 0; x < 7; ++x) {
            std::uint8_t* p = image.pixel(x, y);
            p[0] = static_cast<std::uint8_t>(x * 30);
            p[1] = static_cast<std::uint8_t>(y * 50);
            p[2] = static_cast<std::uint8_t>(x * y);
            p[3] = static_cast<std::uint8_t>(255 - x);
        }
    }
    writePng(image, dir / "a.png");
    const Image back = readPng(dir / "a.png");
    EXPECT_EQ(back.width, 7);
    EXPECT_EQ(back.height, 5);
    EXPECT_EQ(back.rgba, image.rgba);
}

TEST(Image, BadFilesGiveFileErrors) {
    test::TempDir dir;
    std::ofstream(dir / "fake.png") << "this is not a png";
    EXPECT_THROW(readPng(dir / "fake.png"), FileError);
    EXPECT_THROW(readPng(dir / "missing.png"), FileError);
    EXPECT_THROW(writePng(Image(2, 2), dir / "no" / "such" / "folder.png"), FileError);
    // A PNG cut short.
    writePng(Image(64, 64), dir / "whole.png");
    std::ifstream in(dir / "whole.png", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dir / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    try {
        readPng(dir / "cut.png");
        FAIL();
    } catch (const FileError& e) {
        EXPECT_EQ(e.file(), dir / "cut.png");
    }
}
