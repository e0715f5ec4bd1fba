#include <gtest/gtest.h>

#include "ImporterTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/importers/RawVolumeFile.hpp"
#include "bauvox/importers/VolumeReader.hpp"

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

namespace {
std::vector<std::int32_t> pattern(std::size_t n, int offset = 0) {
    std::vector<std::int32_t> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = offset - 1000 + 333 * static_cast<int>(i);
    return v;
}
}  // namespace

TEST(RawVolumeFile, ReadsDataBesideItsSidecarOrTheSidecarItself) {
    test::TempDir dir;
    const auto step0 = pattern(24), step1 = pattern(24, 7);
    test::writeFile(dir / "scan.raw", "HEADER" + test::swappedBytesOf(step0) + test::swappedBytesOf(step1));
    test::writeFile(dir / "scan.raw.json", R"({"bauvox_raw": 1, "dims": [4, 3, 2], "scalar_type": "int32", "endianness": "big",
        "spacing": [0.5, 1, 2], "origin": [1, 2, 3], "direction": [0, 1, 0, -1, 0, 0, 0, 0, 1], "header_offset": 6,
        "time_steps": 2, "times": [0, 60], "name": "ultrasound", "unit": "dB"})");
    for (const char* entry : {"scan.raw", "scan.raw.json"}) {
        SCOPED_TRACE(entry);
        const auto v = readVolume(dir / entry);
        EXPECT_EQ(v->dims(), (Dims3{4, 3, 2}));
        EXPECT_EQ(v->scalarType(), ScalarType::Int32);
        ASSERT_EQ(v->timeStepCount(), 2u);
        const auto a = v->values<std::int32_t>(0), b = v->values<std::int32_t>(1);
        EXPECT_EQ(std::vector<std::int32_t>(a.begin(), a.end()), step0);
        EXPECT_EQ(std::vector<std::int32_t>(b.begin(), b.end()), step1);
        EXPECT_EQ(v->spacing(), glm::dvec3(0.5, 1, 2));
        EXPECT_EQ(v->origin(), glm::dvec3(1, 2, 3));
        EXPECT_EQ(v->direction()[1], glm::dvec3(-1, 0, 0));
        EXPECT_EQ(v->times(), (std::vector<double>{0, 60}));
        EXPECT_EQ(v->name(), "ultrasound");
        EXPECT_EQ(v->unit(), "dB");
    }
    const auto second = readVolume(dir / "scan.raw", {.grid = "", .timeStep = 1, .progress = {}});
    ASSERT_EQ(second->timeStepCount(), 1u);
    EXPECT_EQ(second->values<std::int32_t>()[0], step1[0]);
    EXPECT_EQ(second->times(), (std::vector<double>{60}));
}

TEST(RawVolumeFile, GzipEncodedSeriesAndStemSidecar) {
    test::TempDir dir;
    const auto step0 = pattern(24), step1 = pattern(24, 99);
    test::writeFile(dir / "z.bin", test::compress(test::bytesOf(step0) + test::bytesOf(step1), true));
    test::writeFile(dir / "z.json", R"({"bauvox_raw": 1, "data_file": "z.bin", "dims": [4, 3, 2], "scalar_type": "int32", "encoding": "gzip", "time_steps": 2})");
    const auto v = readVolume(dir / "z.bin");
    ASSERT_EQ(v->timeStepCount(), 2u);
    EXPECT_EQ(v->values<std::int32_t>(1)[23], step1[23]);
    const auto last = readRawVolume(dir / "z.bin", {.timeStep = 1, .progress = {}});
    EXPECT_EQ(last->values<std::int32_t>()[5], step1[5]);
}

TEST(RawVolumeFile, EveryBadInputGivesAClearError) {
    test::TempDir dir;
    const std::string data = test::bytesOf(pattern(24));
    test::writeFile(dir / "d.raw", data);
    struct Case {
        std::string sidecar, fragment;
    };
    const std::vector<Case> cases{
        {R"({"bauvox_raw": 1, "data_file": "d.raw", "dims": [4, 3, 3], "scalar_type": "int32"})", "holds 96 bytes but s.json describes 144"},
        {R"({"bauvox_raw": 1, "data_file": "d.raw", "dims": [4, 3, 1], "scalar_type": "int32"})", "holds 96 bytes but s.json describes 48"},
        {R"({"bauvox_raw": 1, "data_file": "d.raw", "dims": [4294967296, 4294967296, 4294967296], "scalar_type": "int32"})", "overflows 64 bits"},
        {R"({"bauvox_raw": 1, "data_file": "d.raw", "dims": [100000, 100000, 1000], "scalar_type": "float64"})", "more than the memory limit"},
        {R"({"bauvox_raw": 1, "data_file": "d.raw", "dims": [4, 3, 2], "scalar_type": "complex64"})", "scalar_type: \"complex64\" is not one of"},
        {R"({"bauvox_raw": 1, "data_file": "d.raw", "dims": [4, "three", 2], "scalar_type": "int32"})", "dims: sizes must be integers >= 1"},
        {R"({"bauvox_raw": 1, "data_file": "d.raw", "dims": [4, 3, 2], "scalar_type": "int32", "colour": "red"})", "colour: unknown key"},
        {R"({"bauvox_raw": 2, "data_file": "d.raw", "dims": [4, 3, 2], "scalar_type": "int32"})", "bauvox_raw: must be present and 1"},
        {R"({"bauvox_raw": 1, "data_file": "gone.raw", "dims": [4, 3, 2], "scalar_type": "int32"})", "gone.raw: no such file"},
        {R"({"bauvox_raw": 1, "dims": [4, 3, 2], "scalar_type": "int32"})", "data_file: is required"},
        {R"({"bauvox_raw": 1, "data_file": "d.raw", "dims": [4, 3, 2], "scalar_type": "int32", "encoding": "gzip"})", "corrupt compressed data"},
        {R"({"bauvox_raw": 1, "data_file": "d.raw", "dims": [4, 3, 2], "scalar_type": "int32", "spacing": [1, 0, 1]})", "spacing: must be positive"},
        {R"({"bauvox_raw": 1, "data_file": "d.raw", "dims": [4, 3, 2)", "invalid JSON"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.sidecar);
        test::writeFile(dir / "s.json", c.sidecar);
        const bool aboutData = c.fragment.find("no such file") == std::string::npos && c.fragment.find("holds") != std::string::npos;
        const bool aboutGone = c.fragment.find("gone.raw") != std::string::npos;
        const bool aboutZlib = c.fragment.find("compressed") != std::string::npos;
        const fs::path named = aboutGone ? dir / "gone.raw" : (aboutData || aboutZlib) ? dir / "d.raw" : dir / "s.json";
        test::expectFileError([&] { readVolume(dir / "s.json"); }, named, aboutGone ? "no such file" : c.fragment);
    }
    test::writeFile(dir / "lonely.raw", data);
    test::expectFileError([&] { readVolume(dir / "lonely.raw"); }, dir / "lonely.raw", "raw data needs a JSON sidecar describing it: write lonely.raw.json");
    test::writeFile(dir / "head.raw", data);
    test::writeFile(dir / "head.mhd", "NDims = 3\n");
    test::expectFileError([&] { readVolume(dir / "head.raw"); }, dir / "head.raw", "it looks like the data of head.mhd, import that instead");
}
