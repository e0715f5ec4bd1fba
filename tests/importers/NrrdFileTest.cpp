#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "ImporterTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/importers/NrrdFile.hpp"
#include "bauvox/importers/VolumeReader.hpp"

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

namespace {

/// 4 x 3 x 2 int16 values i * 7 - 50, a pattern with negative values.
std::vector<std::int16_t> pattern() {
    std::vector<std::int16_t> v(24);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::int16_t>(static_cast<int>(i) * 7 - 50);
    return v;
}

void expectPattern(const Volume& v) {
    ASSERT_EQ(v.dims(), (Dims3{4, 3, 2}));
    ASSERT_EQ(v.scalarType(), ScalarType::Int16);
    const auto values = v.values<std::int16_t>();
    EXPECT_EQ(std::vector<std::int16_t>(values.begin(), values.end()), pattern());
}

const std::string kHeader = "NRRD0004\n# a comment\ntype: short\ndimension: 3\nsizes: 4 3 2\n";

}  // namespace

TEST(NrrdFile, ReadsTheHeadsqSeriesOf93DetachedSlices) {
    const fs::path header = test::sharedData("volume/headsq/quarter.nhdr");
    const auto v = readVolume(header);
    EXPECT_EQ(v->dims(), (Dims3{64, 64, 93}));
    EXPECT_EQ(v->scalarType(), ScalarType::Int16);
    EXPECT_EQ(v->spacing(), glm::dvec3(3.2, 3.2, 1.5));
    EXPECT_EQ(v->origin(), glm::dvec3(0.0));
    const ValueRange r = v->valueRange();
    EXPECT_EQ(r.min, 0.0);
    EXPECT_EQ(r.max, 3926.0);
    // The volume is the slices 1 to 93 one after another (little-endian int16, as this machine).
    std::string slices;
    for (int i = 1; i <= 93; ++i) slices += test::readFile(header.parent_path() / ("quarter." + std::to_string(i)));
    ASSERT_EQ(slices.size(), v->bytes().size());
    EXPECT_EQ(std::memcmp(slices.data(), v->bytes().data(), slices.size()), 0);
}

TEST(NrrdFile, AttachedRawBigEndianWithSpaceDirectionsAndOrigin) {
    test::TempDir dir;
    const std::string header = kHeader + "endian: big\nencoding: raw\nspace: right-anterior-superior\n"
                               "space directions: (0,2,0) (-0.5,0,0) (0,0,3)\nspace origin: (10,-20,30.5)\n\n";
    test::writeFile(dir / "a.nrrd", header + test::swappedBytesOf(pattern()));
    const auto v = readNrrd(dir / "a.nrrd");
    expectPattern(*v);
    EXPECT_EQ(v->spacing(), glm::dvec3(2.0, 0.5, 3.0));
    EXPECT_EQ(v->direction()[0], glm::dvec3(0, 1, 0));
    EXPECT_EQ(v->direction()[1], glm::dvec3(-1, 0, 0));
    EXPECT_EQ(v->origin(), glm::dvec3(10, -20, 30.5));
    EXPECT_EQ(v->name(), "a");
}

TEST(NrrdFile, DetachedGzipAsciiListAndByteSkip) {
    test::TempDir dir;
    const auto values = pattern();
    // gzip, detached, with spacings.
    test::writeFile(dir / "g.raw.gz", test::compress(test::bytesOf(values), true));
    test::writeFile(dir / "g.nhdr", kHeader + "endian: little\nencoding: gzip\nspacings: 0.1 0.2 0.3\ndata file: g.raw.gz\n");
    auto v = readVolume(dir / "g.nhdr");
    expectPattern(*v);
    EXPECT_EQ(v->spacing(), glm::dvec3(0.1, 0.2, 0.3));

    // ascii, attached.
    std::string text;
    for (const auto x : values) text += std::to_string(x) + (x % 3 == 0 ? "\n" : " ");
    test::writeFile(dir / "t.nrrd", kHeader + "encoding: ascii\n\n" + text);
    expectPattern(*readNrrd(dir / "t.nrrd"));

    // LIST of two slab files (subdim 2 by default: one z-slice each), with a byte skip.
    const std::string bytes = test::bytesOf(values);
    test::writeFile(dir / "s0.raw", "HDR!" + bytes.substr(0, 24));
    test::writeFile(dir / "s1.raw", "HDR!" + bytes.substr(24));
    test::writeFile(dir / "l.nhdr", kHeader + "endian: little\nencoding: raw\nbyte skip: 4\ndata file: LIST\ns0.raw\ns1.raw\n");
    expectPattern(*readNrrd(dir / "l.nhdr"));

    // byte skip -1: the data is the end of the file.
    test::writeFile(dir / "e.raw", std::string(100, 'x') + bytes);
    test::writeFile(dir / "e.nhdr", kHeader + "endian: little\nencoding: raw\nbyte skip: -1\ndata file: e.raw\n");
    expectPattern(*readNrrd(dir / "e.nhdr"));

    // A numbered series with a format string, one file per slice, zero-padded names.
    test::writeFile(dir / "n007.raw", bytes.substr(0, 24));
    test::writeFile(dir / "n009.raw", bytes.substr(24));
    test::writeFile(dir / "n.nhdr", kHeader + "endian: little\nencoding: raw\ndata file: n%03d.raw 7 9 2\n");
    expectPattern(*readNrrd(dir / "n.nhdr"));
}

TEST(NrrdFile, TwoDimensionalAndFourDimensionalWithLeadingUnitAxis) {
    test::TempDir dir;
    const std::vector<float> values{1, 2, 3, 4, 5, 6};
    test::writeFile(dir / "2d.nrrd", "NRRD0005\ntype: float\ndimension: 2\nsizes: 3 2\nendian: little\nencoding: raw\n\n" + test::bytesOf(values));
    auto v = readNrrd(dir / "2d.nrrd");
    EXPECT_EQ(v->dims(), (Dims3{3, 2, 1}));
    EXPECT_EQ(v->values<float>()[5], 6.0f);
    test::writeFile(dir / "4d.nrrd", "NRRD0004\ntype: float\ndimension: 4\nsizes: 1 3 2 1\nendian: little\nencoding: raw\n\n" + test::bytesOf(values));
    v = readNrrd(dir / "4d.nrrd");
    EXPECT_EQ(v->dims(), (Dims3{3, 2, 1}));
    EXPECT_EQ(v->values<float>()[4], 5.0f);
}

TEST(NrrdFile, EveryBadInputGivesAClearError) {
    test::TempDir dir;
    const std::string bytes = test::bytesOf(pattern());
    const auto read = [&](const std::string& name) { return [&dir, name] { readVolume(dir / name); }; };
    struct Case {
        std::string name, content, fragment;
    };
    const std::vector<Case> cases{
        {"empty.nrrd", "", "file is empty"},
        {"random.nrrd", "\x13\x98garbage bytes that are not a header", "not a valid NRRD file: it does not start with \"NRRD000\""},
        {"truncated.nrrd", kHeader + "endian: little\nencoding: raw\n\n" + bytes.substr(0, 30), "truncated: the data needs 48 bytes at offset"},
        {"overflow.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 4294967296 4294967296 4294967296\nendian: little\nencoding: raw\n\n",
         "overflows 64 bits"},
        {"huge.nrrd", "NRRD0004\ntype: double\ndimension: 3\nsizes: 100000 100000 1000\nendian: little\nencoding: raw\n\n",
         "more than the memory limit"},
        {"type.nrrd", "NRRD0004\ntype: block\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n\n", "type: \"block\" is not supported"},
        {"encoding.nrrd", kHeader + "endian: little\nencoding: bzip2\n\n", "encoding: \"bzip2\" is not supported"},
        {"garbage.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 three 2\nencoding: raw\n\n", "sizes: \"three\" is not a non-negative integer"},
        {"endian.nrrd", kHeader + "encoding: raw\n\n" + bytes, "required field \"endian\" is missing"},
        {"nodata.nhdr", kHeader + "endian: little\nencoding: raw\ndata file: missing.raw\n", "missing.raw: no such file"},
        {"ascii.nrrd", kHeader + "encoding: ascii\n\n1 2 3 x", "value 3 \"x\" is not an integer"},
        {"short.nrrd", kHeader + "encoding: ascii\n\n1 2 3", "the data ends after 3 of 24 values"},
        {"range.nrrd", kHeader + "encoding: ascii\n\n40000", "\"40000\" is out of range for int16"},
        {"gzip.nrrd", kHeader + "endian: little\nencoding: gzip\n\nnot gzip at all", "corrupt compressed data"},
        {"list.nhdr", kHeader + "endian: little\nencoding: raw\ndata file: LIST\na.raw\n", "LIST names 1 files but the sizes need 2"},
        {"series.nhdr", kHeader + "endian: little\nencoding: raw\ndata file: s%d.raw 1 1000000000000 1\n", "the series names 1000000000000 files but the sizes need 2"},
        {"line.nrrd", "NRRD0004\nthis is not a field\n", "is not a \"field: value\" line"},
        {"dimension.nrrd", "NRRD0004\ntype: short\ndimension: 5\nsizes: 1 1 1 1 1\nencoding: raw\n\n", "dimension 5 is not supported"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        test::writeFile(dir / c.name, c.content);
        // Errors about a data file name that file; all others the header.
        const fs::path named = c.name == "nodata.nhdr" ? dir / "missing.raw" : dir / c.name;
        test::expectFileError(read(c.name), named, c.fragment);
    }
}
