#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/DztFile.hpp"
#include "bauvox/importers/FileKind.hpp"
#include "bauvox/importers/GprSurvey.hpp"
#include "bauvox/importers/MeasurementImport.hpp"

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

namespace {

constexpr double kVelocity = 0.1;  // m/ns, relative permittivity ~9 (concrete)

double ricker(double t, double t0, double f) {
    const double a = std::numbers::pi * f * (t - t0);
    return (1.0 - 2.0 * a * a) * std::exp(-a * a);
}

/// A line along x over a bar along y at (x = 0.4, depth 0.1): 81 traces 0.01 m apart, 256 samples
/// of 0.025 ns, a direct wave at 0.5 ns.
GprProfile barProfile() {
    GprProfile p;
    p.samplesPerTrace = 256;
    p.traceCount = 81;
    p.sampleIntervalNs = 0.025;
    p.amplitudes.resize(p.samplesPerTrace * p.traceCount);
    for (std::size_t t = 0; t < p.traceCount; ++t) {
        const double x = 0.01 * static_cast<double>(t);
        const double travel = 0.5 + 2.0 * std::hypot(0.1, x - 0.4) / kVelocity;
        for (std::size_t s = 0; s < p.samplesPerTrace; ++s) {
            const double time = static_cast<double>(s) * p.sampleIntervalNs;
            p.trace(t)[s] = static_cast<float>(8000.0 * ricker(time, 0.5, 1.6) + 3000.0 * ricker(time, travel, 1.6));
        }
    }
    return p;
}

/// Five lines at y = 0, 0.05, ... 0.2, alternately scanned forwards and backwards.
fs::path writeSurvey(const test::TempDir& dir, const std::string& extra = "") {
    DztHeader h;
    h.samplesPerTrace = 256;
    h.rangeNs = 256 * 0.025;
    h.relativePermittivity = 9.0;
    h.antennas = {"1.6GHz"};
    const GprProfile forward = barProfile();
    GprProfile backward = forward;
    for (std::size_t t = 0; t < forward.traceCount; ++t) {
        std::copy(forward.trace(t).begin(), forward.trace(t).end(), backward.trace(forward.traceCount - 1 - t).begin());
    }
    std::string lines;
    for (int i = 0; i < 5; ++i) {
        const std::string name = "line" + std::to_string(i) + ".dzt";
        writeDzt(dir / name, h, std::span<const GprProfile>(i % 2 ? &backward : &forward, 1));
        const double y = 0.05 * i;
        const std::string a = "[0, " + std::to_string(y) + "]", b = "[0.8, " + std::to_string(y) + "]";
        lines += std::string(i ? ",\n" : "") + "{\"file\": \"" + name + "\", \"start\": " + (i % 2 ? b : a) + ", \"end\": " + (i % 2 ? a : b) + "}";
    }
    return test::writeFile(dir / "survey.json", "{\"bauvox_gpr_survey\": 1, \"name\": \"bars\", \"velocity\": 0.1, " + extra +
                                             "\"grid\": {\"along\": 0.01, \"depth\": 0.005, \"max_depth\": 0.25},\n"
                                             "\"processing\": {\"migration\": {\"aperture\": 0.15}, \"envelope\": true, \"gain\": \"none\"},\n"
                                             "\"lines\": [" + lines + "]}");
}

std::string errorOf(const fs::path& survey) {
    try {
        buildGprVolume(readGprSurvey(survey));
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(GprSurvey, ParallelLinesBecomeAVolumeWithTheReflectorAtItsDepth) {
    test::TempDir dir;
    const GprSurvey survey = readGprSurvey(writeSurvey(dir));
    ASSERT_EQ(survey.lines.size(), 5u);
    const GprVolumeResult r = buildGprVolume(survey);
    const Volume& v = *r.volume;
    EXPECT_DOUBLE_EQ(r.velocity, 0.1);
    EXPECT_NEAR(r.lineSpacing, 0.05, 1e-12);
    EXPECT_EQ(v.dims(), (Dims3{81, 5, 51}));
    for (double t0 : r.timeZeroNs) EXPECT_NEAR(t0, 0.5, 0.01);
    // The brightest voxel of every line's column sits at the bar: x = 0.4, depth 0.1 below the surface,
    // the bar's top where the wave reflects (within two voxels).
    for (std::uint64_t j = 0; j < v.dims()[1]; ++j) {
        double best = -1.0;
        glm::dvec3 at{};
        for (std::uint64_t k = 0; k < v.dims()[2]; ++k) {
            for (std::uint64_t i = 0; i < v.dims()[0]; ++i) {
                const double value = v.valueAt(i, j, k);
                if (value > best) {
                    best = value;
                    at = glm::dvec3(v.indexToLocal() * glm::dvec4(i, j, k, 1.0));
                }
            }
        }
        EXPECT_NEAR(at.x, 0.4, 0.02) << "line " << j;
        EXPECT_NEAR(at.y, 0.05 * static_cast<double>(j), 1e-9) << "line " << j;
        EXPECT_NEAR(at.z, -0.1, 0.01) << "line " << j;
    }
    // Frame: i along x, j along y, k up; the surface (k = last) at z = 0.
    EXPECT_NEAR(glm::dvec3(v.indexToLocal() * glm::dvec4(0, 0, 50, 1)).z, 0.0, 1e-12);
    EXPECT_NEAR(glm::dvec3(v.indexToLocal() * glm::dvec4(0, 0, 0, 1)).z, -0.25, 1e-12);
}

TEST(GprSurvey, TheGridPlannedFromTheHeadersIsTheGridBuilt) {
    test::TempDir dir;
    GprSurvey survey = readGprSurvey(writeSurvey(dir));
    for (const double across : {0.0, 0.025}) {
        SCOPED_TRACE(across);
        survey.acrossSpacing = across;
        const GprGridPlan plan = planGprGrid(survey);  // headers only
        const GprVolumeResult built = buildGprVolume(survey);
        EXPECT_EQ(plan.dims, built.volume->dims());
        EXPECT_EQ(plan.spacing, built.volume->spacing());
        EXPECT_EQ(plan.origin, built.volume->origin());
        EXPECT_EQ(plan.direction, built.volume->direction());
        EXPECT_EQ(plan.velocity, built.velocity);
        EXPECT_EQ(plan.lineSpacing, built.lineSpacing);
        ASSERT_EQ(plan.lines.size(), 5u);
        for (std::size_t i = 1; i < plan.lines.size(); ++i) EXPECT_GT(plan.lines[i].across, plan.lines[i - 1].across);
        EXPECT_LT(plan.lines[1].step, 0.0) << "line 1 is scanned backwards";
    }
    // A line file that is not there is named before anything is read.
    survey.lines[3].file = dir / "lost.dzt";
    try {
        planGprGrid(survey);
        FAIL();
    } catch (const FileError& e) {
        EXPECT_EQ(std::string(e.what()), (dir / "lost.dzt").string() + ": no such file");
    }
}

TEST(GprSurvey, InterpolatesBetweenLinesOnAFinerCrossGrid) {
    test::TempDir dir;
    GprSurvey survey = readGprSurvey(writeSurvey(dir));
    survey.acrossSpacing = 0.025;
    const GprVolumeResult r = buildGprVolume(survey);
    EXPECT_EQ(r.volume->dims()[1], 9u);
    // Every line holds the same (reflected) data, so the in-between column equals its neighbours.
    for (std::uint64_t k = 0; k < r.volume->dims()[2]; k += 5) {
        EXPECT_NEAR(r.volume->valueAt(40, 1, k), r.volume->valueAt(40, 0, k), 1e-3 * (1.0 + std::abs(r.volume->valueAt(40, 0, k))));
    }
}

TEST(GprSurvey, BadSurveysGiveClearErrors) {
    test::TempDir dir;
    writeSurvey(dir);
    const auto survey = [&](const std::string& body) { return test::writeFile(dir / "bad.json", body); };
    EXPECT_NE(errorOf(survey(R"({"bauvox_gpr_survey": 1, "lines": []})")).find("lines: expected at least 1 elements"), std::string::npos);
    EXPECT_NE(errorOf(survey(R"({"bauvox_gpr_survey": 1, "lines": [{"file": "line0.dzt", "start": [0], "end": [1, 0]}]})"))
                  .find("lines[0].start: expected an array of 3 numbers"), std::string::npos);
    EXPECT_NE(errorOf(survey(R"({"bauvox_gpr_survey": 1, "velocity": 5, "lines": [{"file": "line0.dzt", "start": [0, 0], "end": [1, 0]}]})"))
                  .find("velocity: must be between"), std::string::npos);
    EXPECT_NE(errorOf(survey(R"({"bauvox_gpr_survey": 1, "processing": {"gain": "loud"}, "lines": [{"file": "line0.dzt", "start": [0, 0], "end": [1, 0]}]})"))
                  .find("processing.gain: unknown gain \"loud\""), std::string::npos);
    EXPECT_NE(errorOf(survey(R"({"bauvox_gpr_survey": 1, "lines": [{"file": "line0.dzt", "start": [0, 0], "end": [1, 0]},
                                                                    {"file": "line1.dzt", "start": [0, 0.1], "end": [1, 0.5]}]})"))
                  .find("line1.dzt: lines[1] runs at 21.8 degrees to lines[0]: neither parallel nor perpendicular to it (within 1 degree)"),
              std::string::npos);
    EXPECT_NE(errorOf(survey(R"({"bauvox_gpr_survey": 1, "lines": [{"file": "nope.dzt", "start": [0, 0], "end": [1, 0]}]})"))
                  .find("nope.dzt: no such file"), std::string::npos);
    EXPECT_NE(errorOf(survey(R"({"bauvox_gpr_survey": 1, "lines": [{"file": "line0.dzt", "start": [0, 0], "end": [1, 0], "channel": 2}]})"))
                  .find("has 1 channel(s), channel 2 was asked for"), std::string::npos);
    EXPECT_NE(errorOf(survey(R"({"bauvox_gpr_survey": 1, "lines": [{"file": "line0.dzt", "start": [0, 0, 0], "end": [0, 0, -1]}]})"))
                  .find("not perpendicular to the depth direction"), std::string::npos);
    EXPECT_NE(errorOf(survey(R"({"bauvox_gpr_survey": 2, "lines": []})")).find("newer"), std::string::npos);
    EXPECT_NE(errorOf(survey("{\"bauvox_gpr_survey\": 1,\n \"lines\": [}")).find("bad.json: invalid JSON at line 2"), std::string::npos);
}

TEST(MeasurementImport, ASingleDztProfileBecomesAOneLineVolume) {
    const fs::path file = test::sharedData("gpr/gssi_single/FILE____032.DZT");
    EXPECT_TRUE(fileKindOf(file).allows(FileUse::Measurement));
    MeasurementImportOptions options;
    options.processing.envelope = true;
    const MeasurementImport imported = importMeasurement(file, options);
    const Volume& v = *imported.volume;
    // 1040 traces at 50 per metre, velocity from the header's permittivity 6: c / sqrt(6) = 0.1224 m/ns.
    EXPECT_EQ(v.dims()[0], 1040u);
    EXPECT_EQ(v.dims()[1], 1u);
    EXPECT_DOUBLE_EQ(v.spacing().x, 0.02);
    EXPECT_NE(imported.report.at(0).find("velocity 0.1224 m/ns"), std::string::npos) << imported.report[0];
    EXPECT_TRUE(v.valueRange().valid());
}

TEST(MeasurementImport, GprMaxNeedsAVelocity) {
    const fs::path file = test::sharedData("gpr/gprmax_synthetic/cylinder_Bscan_2D.h5");
    EXPECT_TRUE(fileKindOf(file).allows(FileUse::Measurement));
    EXPECT_THROW(importMeasurement(file, {}), Error);
    MeasurementImportOptions options;
    options.relativePermittivity = 6.0;
    const MeasurementImport imported = importMeasurement(file, options);
    EXPECT_EQ(imported.volume->dims()[0], 64u);
    EXPECT_DOUBLE_EQ(imported.volume->spacing().x, 0.002);
}

TEST(MeasurementImport, PointCloudsAreResampledWithCoverageReported) {
    MeasurementImportOptions options;
    options.resample.voxelSize = 0.005;
    const MeasurementImport imported = importMeasurement(test::sharedData("pointcloud/bunny.ply"), options);
    EXPECT_EQ(imported.volume->name(), "confidence");
    EXPECT_NE(imported.report.at(0).find("read 35947 points (ply"), std::string::npos);
    EXPECT_NE(imported.report.at(2).find("coverage "), std::string::npos);
    const ValueRange range = imported.volume->valueRange();
    EXPECT_GE(range.min, 0.0);
    EXPECT_LE(range.max, 1.0);
}
