#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <numbers>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/DztFile.hpp"
#include "bauvox/importers/FileKind.hpp"
#include "bauvox/importers/GprProcessing.hpp"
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
    EXPECT_EQ(describeGprCoverage(r.plan), "lines: 5, one direction; columns reached: 100.0 % of 405");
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

// Surveys in two directions and lines with recorded tracks, built from the real FILE____032.DZT
// (1040 traces 0.02 m apart, 512 samples of 0.09375 ns) placed as several lines.
namespace {

constexpr double kDuneLength = 20.78;  // 1039 traces x 0.02 m

/// The survey header shared by the dune cases: velocity 0.1 m/ns and a depth step of 10 samples
/// (2 x 0.046875 m / 0.1 m/ns = 0.9375 ns), so every level falls on a sample.
std::string duneSurvey(const std::string& lines, const std::string& extra = "") {
    return R"({"bauvox_gpr_survey": 1, "name": "dune", "velocity": 0.1, )" + extra +
           R"("grid": {"along": 0.1, "across": 0.1, "depth": 0.046875, "max_depth": 2.34375},
              "processing": {"gain": "none"}, "lines": [)" + lines + "]}";
}

std::string jsonNumber(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", v);
    return text;
}

std::string straightLine(double x0, double y0, double x1, double y1) {
    const fs::path dzt = test::sharedData("gpr/gssi_single/FILE____032.DZT");
    return "{\"file\": \"" + dzt.string() + "\", \"start\": [" + jsonNumber(x0) + ", " + jsonNumber(y0) + "], \"end\": [" + jsonNumber(x1) +
           ", " + jsonNumber(y1) + "]}";
}

/// The real profile as the survey processes it (what every line of the dune survey holds).
GprProfile processedDune(const GprSurvey& survey) {
    GprProfile p = std::move(readDzt(test::sharedData("gpr/gssi_single/FILE____032.DZT")).channels.at(0));
    processProfile(p, survey.processing, 0.1, kDuneLength / 1039.0);
    return p;
}

/// Amplitude of @p p at trace @p trace and grid level @p k of the dune grid (50 levels above the
/// deepest): sample 10 x (50 - k).
double duneAt(const GprProfile& p, std::size_t trace, std::uint64_t k) { return p.trace(trace)[10 * (50 - k)]; }

/// Expects column (i, j) of @p v to hold @p expected(k) at every level.
void expectColumn(const Volume& v, std::uint64_t i, std::uint64_t j, const std::function<double(std::uint64_t)>& expected) {
    for (std::uint64_t k = 0; k < v.dims()[2]; ++k) {
        const double want = expected(k);
        EXPECT_NEAR(v.valueAt(i, j, k), want, 1e-3 * (1.0 + std::abs(want))) << "column (" << i << ", " << j << "), level " << k;
    }
}

void expectEmptyColumn(const Volume& v, std::uint64_t i, std::uint64_t j) {
    for (std::uint64_t k = 0; k < v.dims()[2]; ++k) EXPECT_TRUE(std::isnan(v.valueAt(i, j, k))) << "column (" << i << ", " << j << ")";
}

/// Two lines along x at y = 0 (forwards) and y = 1 (backwards), two along y at x = 5 (backwards)
/// and x = 10 (forwards), each the whole real profile; the grid runs x 0..20.7, y -10..10.7.
std::string crossedLines() {
    return straightLine(0, 0, kDuneLength, 0) + ",\n" + straightLine(kDuneLength, 1, 0, 1) + ",\n" +
           straightLine(5, kDuneLength - 10, 5, -10) + ",\n" + straightLine(10, -10, 10, kDuneLength - 10);
}

}  // namespace

TEST(GprSurvey, LinesInTwoDirectionsAreGriddedOntoOneVolume) {
    test::TempDir dir;
    GprSurvey survey = readGprSurvey(test::writeFile(dir / "survey.json", duneSurvey(crossedLines())));
    const GprProfile line = processedDune(survey);
    const GprVolumeResult r = buildGprVolume(survey);
    const Volume& v = *r.volume;
    ASSERT_EQ(v.dims(), (Dims3{208, 208, 51}));
    EXPECT_NEAR(v.origin().y, -10.0, 1e-12);
    EXPECT_EQ(r.plan.alongLines, 2u);
    EXPECT_EQ(r.plan.acrossLines, 2u);
    EXPECT_DOUBLE_EQ(r.plan.lineSpacing, 1.0);
    EXPECT_DOUBLE_EQ(r.plan.acrossLineSpacing, 5.0);
    // Column (i, j) lies at x = 0.1 i, y = -10 + 0.1 j; on the line along x at y = 0 (j = 100) trace
    // 5 i, on the one at y = 1 (j = 110) trace 1039 - 5 i; on the line along y at x = 5 (i = 50)
    // trace 1039 - 5 j, at x = 10 (i = 100) trace 5 j.
    // Reached by one line only: that line's processed trace.
    expectColumn(v, 20, 100, [&](std::uint64_t k) { return duneAt(line, 100, k); });
    expectColumn(v, 50, 30, [&](std::uint64_t k) { return duneAt(line, 1039 - 150, k); });
    // Where an x line and a y line cross: the mean of both.
    expectColumn(v, 50, 100, [&](std::uint64_t k) { return 0.5 * (duneAt(line, 250, k) + duneAt(line, 1039 - 500, k)); });
    expectColumn(v, 100, 110, [&](std::uint64_t k) { return 0.5 * (duneAt(line, 1039 - 500, k) + duneAt(line, 550, k)); });
    // Between the two x lines (y = 0.5) and between the two y lines (x = 7, y = -5): linear in
    // the distance to each, every direction on its own.
    expectColumn(v, 20, 105, [&](std::uint64_t k) { return 0.5 * duneAt(line, 100, k) + 0.5 * duneAt(line, 1039 - 100, k); });
    expectColumn(v, 70, 50, [&](std::uint64_t k) { return 0.6 * duneAt(line, 1039 - 250, k) + 0.4 * duneAt(line, 250, k); });
    // Between the y lines and between the x lines: the mean of the two interpolations.
    expectColumn(v, 70, 105, [&](std::uint64_t k) {
        return 0.5 * (0.5 * duneAt(line, 350, k) + 0.5 * duneAt(line, 1039 - 350, k)) +
               0.5 * (0.6 * duneAt(line, 1039 - 525, k) + 0.4 * duneAt(line, 525, k));
    });
    // No line reaches x = 2, y = -5.
    expectEmptyColumn(v, 20, 50);

    // Coverage, exactly: the x lines reach y 0..1 (11 rows) over all 208 columns, the y lines
    // x 5..10 (51 columns) over all 208 rows.
    const double columns = 208.0 * 208.0;
    EXPECT_EQ(r.plan.coverage.columns, 208u * 208u);
    EXPECT_DOUBLE_EQ(r.plan.coverage.along, 11.0 * 208.0 / columns);
    EXPECT_DOUBLE_EQ(r.plan.coverage.across, 51.0 * 208.0 / columns);
    EXPECT_DOUBLE_EQ(r.plan.coverage.both, 11.0 * 51.0 / columns);
    EXPECT_DOUBLE_EQ(r.plan.coverage.used, (11.0 * 208.0 + 51.0 * 208.0 - 11.0 * 51.0) / columns);
    EXPECT_EQ(describeGprCoverage(r.plan),
              "lines: 2 along, 2 across (combine mean); columns reached: along 5.3 %, across 24.5 %, both 1.3 % of 43264");
    // What planGprGrid says from the headers alone is what was built.
    EXPECT_DOUBLE_EQ(planGprGrid(survey).coverage.both, r.plan.coverage.both);

    // "combine": "along" takes the x lines only, "across" the y lines only.
    survey.combine = GprCombine::Along;
    const GprVolumeResult alongOnly = buildGprVolume(survey);
    expectColumn(*alongOnly.volume, 50, 100, [&](std::uint64_t k) { return duneAt(line, 250, k); });
    expectColumn(*alongOnly.volume, 20, 105, [&](std::uint64_t k) { return 0.5 * duneAt(line, 100, k) + 0.5 * duneAt(line, 1039 - 100, k); });
    expectEmptyColumn(*alongOnly.volume, 50, 30);
    expectEmptyColumn(*alongOnly.volume, 70, 50);
    EXPECT_DOUBLE_EQ(alongOnly.plan.coverage.used, 11.0 * 208.0 / columns);
    survey.combine = GprCombine::Across;
    const GprVolumeResult acrossOnly = buildGprVolume(survey);
    expectColumn(*acrossOnly.volume, 50, 100, [&](std::uint64_t k) { return duneAt(line, 1039 - 500, k); });
    expectEmptyColumn(*acrossOnly.volume, 20, 100);
    EXPECT_DOUBLE_EQ(acrossOnly.plan.coverage.used, 51.0 * 208.0 / columns);
    EXPECT_EQ(alongOnly.volume->dims(), v.dims()) << "the choice changes values, not the grid";
}

TEST(GprSurvey, TheCombineChoiceIsReadAndCheckedAndTheImportReportsCoverage) {
    test::TempDir dir;
    EXPECT_EQ(readGprSurvey(test::writeFile(dir / "a.json", duneSurvey(crossedLines(), R"("combine": "across", )"))).combine, GprCombine::Across);
    EXPECT_EQ(readGprSurvey(test::writeFile(dir / "m.json", duneSurvey(crossedLines()))).combine, GprCombine::Mean);
    EXPECT_EQ(errorOf(test::writeFile(dir / "x.json", duneSurvey(crossedLines(), R"("combine": "x", )"))),
              (dir / "x.json").string() + ": combine: unknown combine \"x\" (known: mean, along, across)");
    const MeasurementImport imported = importMeasurement(test::writeFile(dir / "survey.json", duneSurvey(crossedLines())), {});
    ASSERT_GE(imported.report.size(), 2u);
    EXPECT_EQ(imported.report[1], "lines: 2 along, 2 across (combine mean); columns reached: along 5.3 %, across 24.5 %, both 1.3 % of 43264");
}

TEST(GprSurvey, LinesNeitherParallelNorPerpendicularAreRefusedWithTheirNameAndAngle) {
    test::TempDir dir;
    const fs::path dzt = test::sharedData("gpr/gssi_single/FILE____032.DZT");
    const auto withThird = [&](double degrees) {
        const double a = degrees * std::numbers::pi / 180.0;
        return test::writeFile(dir / "survey.json",
                               duneSurvey(straightLine(0, 0, kDuneLength, 0) + ",\n" + straightLine(0, 1, kDuneLength, 1) + ",\n" +
                                          straightLine(5, -5, 5 + 10 * std::cos(a), -5 + 10 * std::sin(a))));
    };
    EXPECT_EQ(errorOf(withThird(30.0)),
              dzt.string() + ": lines[2] runs at 30.0 degrees to lines[0]: neither parallel nor perpendicular to it (within 1 degree)");
    EXPECT_NE(errorOf(withThird(-88.5)).find("lines[2] runs at 88.5 degrees"), std::string::npos);
    EXPECT_NE(errorOf(withThird(1.5)).find("lines[2] runs at 1.5 degrees"), std::string::npos);
    // Within the tolerance: parallel, or perpendicular, to lines[0].
    const GprGridPlan nearlyAcross = planGprGrid(readGprSurvey(withThird(90.8)));
    EXPECT_EQ(nearlyAcross.acrossLines, 1u);
    const GprGridPlan nearlyAlong = planGprGrid(readGprSurvey(withThird(180.7)));
    EXPECT_EQ(nearlyAlong.alongLines, 3u);
}

namespace {

/// The line along x at y = 0 given as a track of @p csv (written to track.csv).
fs::path trackSurvey(const test::TempDir& dir, const std::string& csv, bool secondBackwards = false, const std::string& extra = "") {
    test::writeFile(dir / "track.csv", csv);
    const fs::path dzt = test::sharedData("gpr/gssi_single/FILE____032.DZT");
    const std::string second = secondBackwards ? straightLine(kDuneLength, 1, 0, 1) : straightLine(0, 1, kDuneLength, 1);
    return test::writeFile(dir / "survey.json", duneSurvey("{\"file\": \"" + dzt.string() + "\", \"track\": \"track.csv\"},\n" + second, extra));
}

}  // namespace

TEST(GprSurvey, AStraightTrackPlacesTracesAsStartAndEndDo) {
    test::TempDir dir;
    const GprVolumeResult straight = buildGprVolume(readGprSurvey(test::writeFile(
        dir / "straight.json", duneSurvey(straightLine(0, 0, kDuneLength, 0) + ",\n" + straightLine(0, 1, kDuneLength, 1)))));
    // Two marks at the ends, and five unevenly spaced marks on the same straight line (with a
    // header in another order, a z column and a comment).
    for (const std::string& csv : {std::string("distance,x,y\n0,0,0\n20.78,20.78,0\n"),
                                  std::string("# GNSS track\ny;x;z;distance\n0;0;0;0\n0;3.1;0;3.1\n0;10;0;10\n0;10.5;0;10.5\n0;20.78;0;20.78\n")}) {
        SCOPED_TRACE(csv);
        const GprSurvey survey = readGprSurvey(trackSurvey(dir, csv));
        ASSERT_FALSE(survey.lines[0].track.empty());
        const GprVolumeResult tracked = buildGprVolume(survey);
        ASSERT_EQ(tracked.volume->dims(), straight.volume->dims());
        EXPECT_EQ(tracked.volume->origin(), straight.volume->origin());
        const auto a = tracked.volume->values<float>();
        const auto b = straight.volume->values<float>();
        std::size_t compared = 0;
        for (std::size_t n = 0; n < a.size(); ++n) {
            ASSERT_EQ(std::isnan(a[n]), std::isnan(b[n])) << n;
            if (std::isnan(a[n])) continue;
            ASSERT_NEAR(a[n], b[n], 1e-3 * (1.0 + std::abs(b[n]))) << n;
            ++compared;
        }
        EXPECT_EQ(compared, 208u * 11u * 51u);
    }
}

TEST(GprSurvey, ABentTrackPutsTracesWhereItsMarksSay) {
    test::TempDir dir;
    // Out from (0, 0) to (10, 0.5) at distance 10 m (trace 500), back to y = 0 at the end; the
    // second line runs straight along y = 1, backwards (trace 1039 - 5 i at x = 0.1 i).
    const GprSurvey survey = readGprSurvey(trackSurvey(dir, "distance,x,y\n0,0,0\n10,10,0.5\n20.78,20.78,0\n", true));
    const GprProfile line = processedDune(survey);
    const GprVolumeResult r = buildGprVolume(survey);
    const Volume& v = *r.volume;
    ASSERT_EQ(v.dims(), (Dims3{208, 11, 51}));
    // At x = 10 the track is at y = 0.5 (row 5) with trace 500: that trace, unmixed.
    expectColumn(v, 100, 5, [&](std::uint64_t k) { return duneAt(line, 500, k); });
    // Below the track there (y = 0) no line reaches; above it (y = 0.7) 0.6 of the track, 0.4 of y = 1.
    expectEmptyColumn(v, 100, 0);
    expectColumn(v, 100, 7, [&](std::uint64_t k) { return 0.6 * duneAt(line, 500, k) + 0.4 * duneAt(line, 539, k); });
    // At x = 5 the track is halfway out (y = 0.25, trace 250): y = 0.3 lies 1/15 of the way to y = 1.
    expectColumn(v, 50, 3, [&](std::uint64_t k) { return (14.0 / 15.0) * duneAt(line, 250, k) + (1.0 / 15.0) * duneAt(line, 789, k); });
    // Outside the lines, within half a cell of the track: at x = 2.2 the track is at y = 0.11
    // (trace 110), so row 1 (y = 0.1) takes that trace and row 0 stays empty.
    expectColumn(v, 22, 1, [&](std::uint64_t k) { return duneAt(line, 110, k); });
    expectEmptyColumn(v, 22, 0);
    // At the start the track is at y = 0 again.
    expectColumn(v, 0, 0, [&](std::uint64_t k) { return duneAt(line, 0, k); });
    // The bent line's nodes: one per mark, at the traces their distances give.
    const GprPlacedLine& placed = r.plan.lines.front();
    ASSERT_EQ(placed.nodes.size(), 3u);
    EXPECT_NEAR(placed.nodes[1].trace, 500.0, 1e-9);
    EXPECT_NEAR(placed.nodes[1].across, 0.5, 1e-12);
    EXPECT_NEAR(placed.nodes[2].trace, 1039.0, 1e-9);
}

TEST(GprSurvey, TracesBeyondTheTracksLastMarkAreRefused) {
    test::TempDir dir;
    // 1040 traces 0.02 m apart reach 20.78 m; the track ends at 20 m.
    const fs::path survey = trackSurvey(dir, "distance,x,y\n0,0,0\n20,20,0\n", false, R"("trace_spacing": 0.02, )");
    EXPECT_EQ(errorOf(survey), (dir / "track.csv").string() + ": the 1040 traces of " + test::sharedData("gpr/gssi_single/FILE____032.DZT").string() +
                                   " reach 20.78 m along the track, beyond its last mark (row 3, 20 m from the first): extend the track or correct \"trace_spacing\"");
    // A track longer than the traces is cut where the last trace lies.
    const GprGridPlan plan = planGprGrid(readGprSurvey(trackSurvey(dir, "distance,x,y\n0,0,0\n30,30,0\n", false, R"("trace_spacing": 0.02, )")));
    const GprPlacedLine& tracked = plan.lines.front();
    ASSERT_EQ(tracked.nodes.size(), 2u);
    EXPECT_NEAR(tracked.nodes[1].along, kDuneLength, 1e-9);
    EXPECT_NEAR(tracked.nodes[1].trace, 1039.0, 1e-9);
    EXPECT_EQ(plan.dims[0], 208u);
}

TEST(GprSurvey, BadTracksNameTheFileAndTheRow) {
    test::TempDir dir;
    const std::string track = (dir / "track.csv").string();
    const auto error = [&](const std::string& csv) { return errorOf(trackSurvey(dir, csv)); };
    EXPECT_EQ(error("distance,x,z\n0,0,0\n20.78,20.78,0\n"),
              track + ": row 1: the header lacks the column \"y\" (a track has the columns distance, x, y and optionally z)");
    EXPECT_EQ(error("distance,x,y\n0,0,0\n20.78,20.78\n"), track + ": row 3: has 2 fields, column \"y\" is missing");
    EXPECT_EQ(error("distance,x,y\n0,0,0\n5,5,0\n5,6,0\n20.78,20.78,0\n"), track + ": row 4: distance 5 m does not increase (row 3 has 5 m)");
    EXPECT_EQ(error("distance,x,y\n0,0,0\n10,nan,0\n20.78,20.78,0\n"), track + ": row 3: x: \"nan\" is not a finite number");
    EXPECT_EQ(error("distance,x,y\n0,0,0\n10,1e999,0\n"), track + ": row 3: x: \"1e999\" is not a finite number");
    EXPECT_EQ(error("distance,x,y\n0,0,\x1b[2J\n"), track + ": row 2: y: \"\\x1B[2J\" is not a finite number");
    EXPECT_EQ(error("0,0\n1,1\n"), track + ": row 1: has 2 fields: a track without a header has the columns distance, x, y and optionally z");
    EXPECT_EQ(error("distance,x,y\n0,0,0\n"), track + ": has 1 mark(s): a track needs at least 2 rows of distance, x, y[, z]");
    EXPECT_EQ(error("distance,x,y\n0,0,0\n10,10,0\n12,9,0\n20.78,20.78,0\n"),
              track + ": row 4: the track turns back (every mark must advance along lines[0]'s direction)");
    EXPECT_EQ(error("distance,x,y,z\n0,0,0,0\n10,10,0,0.5\n20.78,20.78,0,0\n"),
              track + ": row 3: the mark lies 0.5 m off the surface of lines[0] (the lines must lie on one surface)");
    EXPECT_EQ(error("distance,x,y\n0,0,0\n20.78,0,0\n"), track + ": the track's first and last marks coincide: the line direction is undefined");
    // The same for a track that is not lines[0].
    test::writeFile(dir / "loop.csv", "distance,x,y\n0,3,2\n5,5,2\n10,3,2\n");
    EXPECT_EQ(errorOf(test::writeFile(dir / "loop.json", duneSurvey(straightLine(0, 0, kDuneLength, 0) + R"(, {"file": ")" +
                                                                      test::sharedData("gpr/gssi_single/FILE____032.DZT").string() +
                                                                      R"(", "track": "loop.csv"})"))),
              (dir / "loop.csv").string() + ": the track's first and last marks coincide: the line direction is undefined");
    std::string many = "distance,x,y\n";
    for (std::size_t n = 0; n <= kMaxGprTrackMarks; ++n) many += std::to_string(n) + ",0,0\n";
    EXPECT_EQ(error(many), track + ": row " + std::to_string(kMaxGprTrackMarks + 2) + ": more than 1000000 marks");
    // A headerless track reads distance, x, y[, z] in that order.
    EXPECT_EQ(readGprSurvey(trackSurvey(dir, "0 0 0 0\n20.78 20.78 0 0\n")).lines[0].track.size(), 2u);
    // A track and start/end together, or a missing track file.
    const fs::path dzt = test::sharedData("gpr/gssi_single/FILE____032.DZT");
    const fs::path both = test::writeFile(dir / "both.json", duneSurvey("{\"file\": \"" + dzt.string() + "\", \"track\": \"track.csv\", \"start\": [0, 0]}"));
    EXPECT_EQ(errorOf(both), (dir / "both.json").string() + ": lines[0]: give either \"track\" or \"start\" and \"end\", not both");
    const fs::path lost = test::writeFile(dir / "lost.json", duneSurvey("{\"file\": \"" + dzt.string() + "\", \"track\": \"lost.csv\"}"));
    EXPECT_EQ(errorOf(lost), (dir / "lost.csv").string() + ": no such file");
}

TEST(GprSurvey, SizesAreGuarded) {
    test::TempDir dir;
    // More lines than a survey may hold: refused before any line file is read.
    std::string lines;
    for (std::size_t n = 0; n <= kMaxGprLines; ++n) lines += std::string(n ? "," : "") + R"({"file": "x.dzt", "start": [0, 0], "end": [1, 0]})";
    EXPECT_EQ(errorOf(test::writeFile(dir / "many.json", duneSurvey(lines))),
              (dir / "many.json").string() + ": lines: has 100001 lines, more than the 100000 a survey may hold");
    // A grid whose extent and spacing ask for more than the memory cap: refused from the headers.
    const fs::path fine = test::writeFile(dir / "fine.json", R"({"bauvox_gpr_survey": 1, "velocity": 0.1,
        "grid": {"along": 0.0001, "across": 0.0001, "depth": 0.001},
        "lines": [)" + crossedLines() + "]}");
    setVolumeMemoryLimit(256u << 20);
    try {
        planGprGrid(readGprSurvey(fine));
        ADD_FAILURE() << "no error";
    } catch (const LimitError& e) {
        EXPECT_NE(std::string(e.what()).find("a GPR volume of 207801 x 207801 x 2396 float32 voxels"), std::string::npos) << e.what();
    }
    setVolumeMemoryLimit(0);
}

TEST(GprSurvey, ALineBetweenTheGridsColumnsFillsTheNearestOne) {
    test::TempDir dir;
    // One line along y at x = 5.03: column i = 50 (x = 5.0) is 0.03 m from it, i = 51 0.07 m.
    const GprVolumeResult r = buildGprVolume(readGprSurvey(test::writeFile(
        dir / "survey.json", duneSurvey(straightLine(0, 0, kDuneLength, 0) + ",\n" + straightLine(kDuneLength, 1, 0, 1) + ",\n" +
                                        straightLine(5.03, kDuneLength - 10, 5.03, -10)))));
    const GprProfile line = processedDune(readGprSurvey(dir / "survey.json"));
    expectColumn(*r.volume, 50, 30, [&](std::uint64_t k) { return duneAt(line, 1039 - 150, k); });
    expectEmptyColumn(*r.volume, 51, 30);
    expectEmptyColumn(*r.volume, 49, 30);
    EXPECT_DOUBLE_EQ(r.plan.coverage.across, 208.0 / (208.0 * 208.0));
    EXPECT_DOUBLE_EQ(r.plan.coverage.both, 11.0 / (208.0 * 208.0));
}
