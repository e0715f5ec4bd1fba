#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/DztFile.hpp"

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

namespace {

std::string errorOf(const fs::path& file) {
    try {
        readDzt(file);
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(DztFile, RealGssiHeaderHasTheKnownValues) {
    const fs::path file = test::sharedData("gpr/gssi_single/FILE____032.DZT");
    const DztHeader h = readDztHeader(file);
    EXPECT_EQ(h.samplesPerTrace, 512u);
    EXPECT_EQ(h.bitsPerSample, 16u);
    EXPECT_EQ(h.channels, 1u);
    EXPECT_EQ(h.traceCount, 1040u);
    EXPECT_FLOAT_EQ(h.rangeNs, 48.0);
    EXPECT_FLOAT_EQ(h.positionNs, 0.0);
    EXPECT_EQ(h.dataOffset, 1024u);
    EXPECT_EQ(h.tag, 0x0700);
    EXPECT_FLOAT_EQ(h.scansPerSecond, 100.0);
    EXPECT_FLOAT_EQ(h.scansPerMetre, 50.0);
    EXPECT_FLOAT_EQ(h.metresPerMark, 0.5);
    EXPECT_FLOAT_EQ(h.relativePermittivity, 6.0);
    EXPECT_NEAR(h.topMetres, -0.294, 1e-3);
    EXPECT_NEAR(h.depthMetres, 2.939, 1e-3);
    ASSERT_EQ(h.antennas.size(), 1u);
    EXPECT_EQ(h.antennas[0], "400MHz");
    EXPECT_EQ(h.created.rfind("2017-03-21", 0), 0u) << h.created;

    const DztFile dzt = readDzt(file);
    ASSERT_EQ(dzt.channels.size(), 1u);
    const GprProfile& p = dzt.channels[0];
    EXPECT_EQ(p.samplesPerTrace, 512u);
    EXPECT_EQ(p.traceCount, 1040u);
    EXPECT_DOUBLE_EQ(p.sampleIntervalNs, 48.0 / 512.0);
    EXPECT_DOUBLE_EQ(p.traceSpacing, 0.02);
    EXPECT_DOUBLE_EQ(p.antennaFrequencyMHz, 400.0);
    // Unsigned 16-bit words centred on 0x8000 become signed amplitudes: the third sample of the
    // first trace is 0x7FFF on disk; the first two (trace marker words 0 and 0x6400) are replaced.
    EXPECT_FLOAT_EQ(p.trace(0)[2], -1.0f);
    EXPECT_FLOAT_EQ(p.trace(0)[0], p.trace(0)[2]);
    EXPECT_FLOAT_EQ(p.trace(0)[4], 0.0f);
    float peak = 0.0f;
    for (float v : p.amplitudes) peak = std::max(peak, std::abs(v));
    EXPECT_GT(peak, 10000.0f);
    EXPECT_LE(peak, 32768.0f);
}

TEST(DztFile, WritesAndReadsBackTwoInterleavedChannels) {
    test::TempDir dir;
    GprProfile a, b;
    for (GprProfile* p : {&a, &b}) {
        p->samplesPerTrace = 64;
        p->traceCount = 5;
        p->amplitudes.resize(64 * 5);
    }
    for (std::size_t i = 0; i < a.amplitudes.size(); ++i) {
        a.amplitudes[i] = static_cast<float>(static_cast<int>(i % 64) * 100 - 3000);
        b.amplitudes[i] = static_cast<float>(-static_cast<int>(i));
    }
    DztHeader h;
    h.samplesPerTrace = 64;
    h.rangeNs = 8.0;
    h.scansPerMetre = 200.0;
    h.relativePermittivity = 9.0;
    h.antennas = {"2GHz", "2GHz"};
    h.created = "2024-05-02 10:20:30";
    const GprProfile channels[] = {a, b};
    const fs::path file = dir / "two.dzt";
    writeDzt(file, h, channels);
    const DztFile read = readDzt(file);
    EXPECT_EQ(read.header.channels, 2u);
    EXPECT_EQ(read.header.dataOffset, 2048u);
    EXPECT_EQ(read.header.traceCount, 5u);
    EXPECT_EQ(read.header.created, "2024-05-02 10:20:30");
    ASSERT_EQ(read.channels.size(), 2u);
    EXPECT_DOUBLE_EQ(read.channels[0].antennaFrequencyMHz, 2000.0);
    EXPECT_DOUBLE_EQ(read.channels[1].relativePermittivity, 9.0);
    for (std::size_t t = 0; t < 5; ++t) {
        for (std::size_t s = 2; s < 64; ++s) {
            EXPECT_EQ(read.channels[0].trace(t)[s], a.trace(t)[s]);
            EXPECT_EQ(read.channels[1].trace(t)[s], b.trace(t)[s]);
        }
    }
}

TEST(DztFile, MarksAreTheTracesWhoseSecondWordIsSet) {
    // The real profile: a mark every 100 traces (every 2 m at 50 scans per metre).
    const fs::path real = test::sharedData("gpr/gssi_single/FILE____032.DZT");
    EXPECT_EQ(readDztMarks(real, readDztHeader(real)),
              (std::vector<std::uint64_t>{0, 100, 200, 300, 400, 500, 600, 700, 800, 900, 1000}));

    // bauvox's writer marks nothing; setting a trace's second word marks it.
    test::TempDir dir;
    GprProfile p;
    p.samplesPerTrace = 16;
    p.traceCount = 8;
    p.amplitudes.assign(16 * 8, 1000.0f);
    DztHeader h;
    h.samplesPerTrace = 16;
    h.rangeNs = 4.0;
    const fs::path file = dir / "line.dzt";
    writeDzt(file, h, std::span<const GprProfile>(&p, 1));
    const DztHeader written = readDztHeader(file);
    EXPECT_TRUE(readDztMarks(file, written).empty());
    {
        std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
        const std::uint16_t mark = 0x6400;
        f.seekp(static_cast<std::streamoff>(written.dataOffset + 5 * 16 * 2 + 2));
        f.write(reinterpret_cast<const char*>(&mark), 2);
    }
    EXPECT_EQ(readDztMarks(file, written), (std::vector<std::uint64_t>{5}));
}

TEST(DztFile, BadHeadersAndTruncationGiveClearErrors) {
    test::TempDir dir;
    const std::string real = test::readFile(test::sharedData("gpr/gssi_single/FILE____032.DZT"));
    const auto patched = [&](std::size_t at, std::uint16_t value) {
        std::string s = real;
        std::memcpy(s.data() + at, &value, 2);
        return s;
    };
    const fs::path truncated = test::writeFile(dir / "a.dzt", real.substr(0, real.size() - 100));
    EXPECT_EQ(errorOf(truncated), truncated.string() + ": truncated: 1064860 data bytes are not whole traces of 1024 bytes "
                                                       "(512 samples x 2 bytes x 1 channels)");
    EXPECT_NE(errorOf(test::writeFile(dir / "b.dzt", real.substr(0, 500))).find("shorter than a DZT header"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "c.dzt", patched(6, 12))).find("rh_bits = 12"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "d.dzt", patched(4, 0))).find("rh_nsamp = 0"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "e.dzt", patched(52, 60))).find("rh_nchan = 60"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "f.dzt", real.substr(0, 1024))).find("no traces"), std::string::npos);
    std::string range = real;
    const float badRange = -1.0f;
    std::memcpy(range.data() + 26, &badRange, 4);
    EXPECT_NE(errorOf(test::writeFile(dir / "g.dzt", range)).find("rhf_range"), std::string::npos);
    EXPECT_NE(errorOf(dir / "missing.dzt").find("no such file"), std::string::npos);
}
