#include <gtest/gtest.h>

#include <cstring>

#include "ImporterTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/importers/MetaImageFile.hpp"
#include "bauvox/importers/VolumeReader.hpp"

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

namespace {

std::vector<std::uint16_t> pattern() {
    std::vector<std::uint16_t> v(4 * 3 * 2);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::uint16_t>(1000 + 997 * i);
    return v;
}

void expectPattern(const Volume& v) {
    ASSERT_EQ(v.dims(), (Dims3{4, 3, 2}));
    ASSERT_EQ(v.scalarType(), ScalarType::UInt16);
    const auto values = v.values<std::uint16_t>();
    EXPECT_EQ(std::vector<std::uint16_t>(values.begin(), values.end()), pattern());
}

const std::string kHeader = "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_USHORT\n";

}  // namespace

TEST(MetaImageFile, ReadsTheMrHeadWithItsDetachedRawFile) {
    const fs::path header = test::sharedData("volume/metaimage/HeadMRVolume.mhd");
    const auto v = readVolume(header);
    EXPECT_EQ(v->dims(), (Dims3{48, 62, 42}));
    EXPECT_EQ(v->scalarType(), ScalarType::UInt8);
    EXPECT_EQ(v->spacing(), glm::dvec3(4.0));
    const ValueRange r = v->valueRange();
    EXPECT_EQ(r.min, 0.0);
    EXPECT_EQ(r.max, 255.0);
    const std::string raw = test::readFile(header.parent_path() / "HeadMRVolume.raw");
    ASSERT_EQ(raw.size(), v->bytes().size());
    EXPECT_EQ(std::memcmp(raw.data(), v->bytes().data(), raw.size()), 0);
}

TEST(MetaImageFile, LocalCompressedBigEndianWithOffsetAndTransform) {
    test::TempDir dir;
    const std::string header = kHeader +
                               "ElementSpacing = 0.5 0.25 2\nOffset = 1 2 3\nTransformMatrix = 0 1 0 -1 0 0 0 0 1\n"
                               "ElementByteOrderMSB = True\nCompressedData = True\nElementDataFile = LOCAL\n";
    test::writeFile(dir / "a.mha", header + test::compress(test::swappedBytesOf(pattern())));
    const auto v = readMetaImage(dir / "a.mha");
    expectPattern(*v);
    EXPECT_EQ(v->spacing(), glm::dvec3(0.5, 0.25, 2));
    EXPECT_EQ(v->origin(), glm::dvec3(1, 2, 3));
    EXPECT_EQ(v->direction()[0], glm::dvec3(0, 1, 0));  // axis i points along +y
    EXPECT_EQ(v->direction()[1], glm::dvec3(-1, 0, 0));
}

TEST(MetaImageFile, AsciiListSeriesAndHeaderSize) {
    test::TempDir dir;
    const auto values = pattern();
    std::string text;
    for (const auto x : values) text += std::to_string(x) + "\n";
    test::writeFile(dir / "t.mha", kHeader + "BinaryData = False\nElementDataFile = LOCAL\n" + text);
    expectPattern(*readMetaImage(dir / "t.mha"));

    const std::string bytes = test::bytesOf(values);
    test::writeFile(dir / "z0.raw", "12345678" + bytes.substr(0, 24));
    test::writeFile(dir / "z1.raw", "12345678" + bytes.substr(24));
    test::writeFile(dir / "l.mhd", kHeader + "HeaderSize = 8\nElementDataFile = LIST\nz0.raw\nz1.raw\n");
    expectPattern(*readMetaImage(dir / "l.mhd"));
    test::writeFile(dir / "p.mhd", kHeader + "HeaderSize = 8\nElementDataFile = z%d.raw 0 1 1\n");
    expectPattern(*readMetaImage(dir / "p.mhd"));
    test::writeFile(dir / "end.raw", std::string(33, '#') + bytes);
    test::writeFile(dir / "end.mhd", kHeader + "HeaderSize = -1\nElementDataFile = end.raw\n");
    expectPattern(*readMetaImage(dir / "end.mhd"));
}

TEST(MetaImageFile, EveryBadInputGivesAClearError) {
    test::TempDir dir;
    const std::string bytes = test::bytesOf(pattern());
    struct Case {
        std::string name, content, fragment;
    };
    const std::vector<Case> cases{
        {"empty.mha", "", "file is empty"},
        {"random.mha", "\x01\x02\x03 random binary bytes", "not a valid MetaImage file"},
        {"truncated.mha", kHeader + "ElementDataFile = LOCAL\n" + bytes.substr(0, 40), "truncated: the data needs 48 bytes"},
        {"overflow.mha", "NDims = 3\nDimSize = 4294967296 4294967296 4294967296\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", "overflows 64 bits"},
        {"huge.mha", "NDims = 3\nDimSize = 100000 100000 1000\nElementType = MET_DOUBLE\nElementDataFile = LOCAL\n", "more than the memory limit"},
        {"type.mha", "NDims = 3\nDimSize = 4 3 2\nElementType = MET_STRING\nElementDataFile = LOCAL\n", "ElementType \"MET_STRING\" is not supported"},
        {"garbage.mha", "NDims = 3\nDimSize = 4 3 2\nElementSpacing = 1 x 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", "ElementSpacing: \"x\" is not a number"},
        {"channels.mha", kHeader + "ElementNumberOfChannels = 3\nElementDataFile = LOCAL\n", "ElementNumberOfChannels 3 is not supported"},
        {"nodata.mha", kHeader, "required key \"ElementDataFile\" is missing"},
        {"ndims.mha", "NDims = 5\nDimSize = 1 1 1 1 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", "NDims 5 is not supported"},
        {"zlib.mha", kHeader + "CompressedData = True\nElementDataFile = LOCAL\nxxxxxxxxxxxxxxxxxxxxx", "corrupt compressed data"},
        {"longzlib.mha", kHeader + "CompressedData = True\nElementDataFile = LOCAL\n" + test::compress(bytes + "extra"), "decompresses to more data than the header describes"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        test::writeFile(dir / c.name, c.content);
        test::expectFileError([&] { readVolume(dir / c.name); }, dir / c.name, c.fragment);
    }
    test::writeFile(dir / "missing.mhd", kHeader + "ElementDataFile = missing.raw\n");
    test::expectFileError([&] { readVolume(dir / "missing.mhd"); }, dir / "missing.raw", "no such file");
}
