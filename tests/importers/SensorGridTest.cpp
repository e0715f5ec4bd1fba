// Sensor grids (Radiance / Honeybee results with their .pts): generated files with closed-form
// checks, the classification rule (.pts and .csv alone stay point clouds), and bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "ImporterTestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/FileKind.hpp"
#include "bauvox/importers/MeasurementImport.hpp"
#include "bauvox/importers/SensorGrid.hpp"

using namespace bauvox;
using namespace bauvox::importers;
using bauvox::test::expectFileError;
using bauvox::test::TempDir;
using bauvox::test::writeFile;

namespace {

constexpr double kSpacing = 0.25;
constexpr double kPlaneZ = 0.8;
constexpr int kNx = 9, kNy = 6;
const glm::dvec3 kCorner{10.0, 20.0, kPlaneZ};

double linear(double x, double y) { return 3.0 + 2.0 * x - 1.5 * y; }

/// A work plane of kNx x kNy sensors facing up, as Honeybee writes it (x y z dx dy dz).
std::string planePoints() {
    std::string out;
    for (int j = 0; j < kNy; ++j) {
        for (int i = 0; i < kNx; ++i) {
            out += std::to_string(kCorner.x + kSpacing * i) + " " + std::to_string(kCorner.y + kSpacing * j) + " " +
                   std::to_string(kPlaneZ) + " 0 0 1\n";
        }
    }
    return out;
}

/// One row per sensor of planePoints(): @p columns values from @p value(x, y, column), joined by @p separator.
template <class F> std::string planeResults(int columns, const std::string& separator, F value) {
    std::string out;
    for (int j = 0; j < kNy; ++j) {
        for (int i = 0; i < kNx; ++i) {
            for (int c = 0; c < columns; ++c) {
                char number[64];
                std::snprintf(number, sizeof number, "%.9g", value(kSpacing * i, kSpacing * j, c));
                out += (c ? separator : std::string()) + number;
            }
            out += "\n";
        }
    }
    return out;
}

MeasurementImportOptions onSensorSpacing() {
    MeasurementImportOptions options;
    options.resample.voxelSize = kSpacing;
    return options;
}

}  // namespace

TEST(SensorGrid, LinearFieldOnAWorkPlaneIsReproducedAtTheSensorsOnAOneVoxelSlab) {
    TempDir dir;
    writeFile(dir / "room.pts", planePoints());
    const auto res = writeFile(dir / "room.res", planeResults(1, " ", [](double x, double y, int) { return linear(x, y); }));
    ASSERT_EQ(fileKindOf(res).id, FileKindId::SensorGrid);
    const MeasurementImport imported = importMeasurement(res, onSensorSpacing());
    const Volume& v = *imported.volume;
    ASSERT_EQ(v.dims(), (Dims3{kNx, kNy, 2}));
    EXPECT_EQ(v.timeStepCount(), 1u);
    EXPECT_TRUE(v.times().empty());
    // The slab is one voxel thick, centred on the plane.
    EXPECT_NEAR(v.origin().x, kCorner.x, 1e-12);
    EXPECT_NEAR(v.origin().y, kCorner.y, 1e-12);
    EXPECT_NEAR(v.origin().z, kPlaneZ - 0.5 * kSpacing, 1e-12);
    EXPECT_NEAR(v.spacing().z, kSpacing, 1e-12);
    const auto values = v.values<float>();
    for (std::uint64_t j = 0; j < kNy; ++j) {
        for (std::uint64_t i = 0; i < kNx; ++i) {
            const double expected = linear(kSpacing * static_cast<double>(i), kSpacing * static_cast<double>(j));
            for (std::uint64_t z = 0; z < 2; ++z) EXPECT_NEAR(values[v.linearIndex(i, j, z)], expected, 1e-5) << i << " " << j << " " << z;
        }
    }
}

TEST(SensorGrid, ThreeColumnsBecomeThreeStepsMatchingEachColumn) {
    TempDir dir;
    writeFile(dir / "grid.pts", planePoints());
    const auto column = [](double x, double y, int c) { return 100.0 * (c + 1) + 10.0 * x + y; };
    // A CSV with a header row, comma-separated.
    const auto csv = writeFile(dir / "grid.csv", "h1,h2,h3\n" + planeResults(3, ",", column));
    const SensorGrid grid = readSensorGrid(csv);
    EXPECT_EQ(grid.columns, 3u);
    EXPECT_EQ(grid.columnNames, (std::vector<std::string>{"h1", "h2", "h3"}));
    const MeasurementImport imported = importMeasurement(csv, onSensorSpacing());
    const Volume& v = *imported.volume;
    ASSERT_EQ(v.timeStepCount(), 3u);
    EXPECT_TRUE(v.times().empty());  // the steps are the column index
    for (std::size_t c = 0; c < 3; ++c) {
        const auto values = v.values<float>(c);
        for (std::uint64_t j = 0; j < kNy; ++j) {
            for (std::uint64_t i = 0; i < kNx; ++i) {
                EXPECT_NEAR(values[v.linearIndex(i, j, 0)],
                            column(kSpacing * static_cast<double>(i), kSpacing * static_cast<double>(j), static_cast<int>(c)), 1e-4);
            }
        }
    }
}

TEST(SensorGrid, StepsFromOneTreeEqualEachColumnResampledAlone) {
    // A non-planar cloud, values between the sensors interpolated: the multi-step path must give
    // exactly what resamplePointCloud gives for each column.
    std::vector<glm::dvec3> positions;
    std::vector<float> values;
    std::vector<std::vector<double>> columns(4);
    for (int k = 0; k < 300; ++k) {
        const glm::dvec3 p{std::fmod(k * 0.618, 1.0), std::fmod(k * 0.414, 1.0), std::fmod(k * 0.732, 1.0)};
        positions.push_back(p);
        for (int c = 0; c < 4; ++c) {
            const double value = std::sin(3.0 * p.x + c) + p.y * c - p.z;
            values.push_back(static_cast<float>(value));
            columns[static_cast<std::size_t>(c)].push_back(static_cast<float>(value));
        }
    }
    const PointCloud cloud(positions);
    ResampleOptions options;
    options.voxelSize = 0.1;
    const ResampleResult steps = resamplePointSteps(cloud, values, 4, "steps", options);
    ASSERT_EQ(steps.volume->timeStepCount(), 4u);
    EXPECT_GT(steps.volume->dims()[2], 2u);
    for (std::size_t c = 0; c < 4; ++c) {
        PointCloud single(positions);
        single.addField("value", columns[c]);
        const ResampleResult one = resamplePointCloud(single, options);
        ASSERT_EQ(one.volume->dims(), steps.volume->dims());
        const auto a = one.volume->values<float>(), b = steps.volume->values<float>(c);
        for (std::size_t i = 0; i < a.size(); ++i) {
            if (std::isnan(a[i])) {
                EXPECT_TRUE(std::isnan(b[i]));
            } else {
                EXPECT_NEAR(a[i], b[i], 1e-5);
            }
        }
    }
    EXPECT_THROW(resamplePointSteps(cloud, values, 3, "steps", options), Error);
}

TEST(SensorGrid, AnAnnualIllHasTheHoursOfTheYearAsTimes) {
    TempDir dir;
    writeFile(dir / "a.pts", "0 0 0.8 0 0 1\n1 0 0.8 0 0 1\n0 1 0.8 0 0 1\n");
    std::string row;
    for (int h = 0; h < 8760; ++h) {
        if (h) row += '\t';
        row += std::to_string(h % 24);
    }
    const auto ill = writeFile(dir / "a.ill", row + "\n" + row + "\n" + row + "\n");
    const SensorGrid grid = readSensorGrid(ill);
    ASSERT_EQ(grid.times.size(), 8760u);
    EXPECT_DOUBLE_EQ(grid.times.front(), 1800.0);
    EXPECT_DOUBLE_EQ(grid.times.back(), 8759.5 * 3600.0);
    const auto info = nlohmann::json::parse(sensorGridInfoJson(describeSensorGrid(grid)));
    EXPECT_EQ(info["kind"], "sensor-grid");
    EXPECT_EQ(info["format"], "ill");
    EXPECT_EQ(info["sensors"], 3);
    EXPECT_EQ(info["timesteps"], 8760);
    EXPECT_EQ(info["time_unit"], "s");
    EXPECT_EQ(info["planar"], true);
    EXPECT_EQ(info["plane_axis"], "z");
    EXPECT_EQ(info["normal"], nlohmann::json::array({0.0, 0.0, 1.0}));
    EXPECT_EQ(info["range"], nlohmann::json::array({0.0, 23.0}));
}

TEST(SensorGrid, HoneybeeLayoutAndSunUpHours) {
    // results/__static_apertures__/default/total/room.ill with model/grid/room.pts and
    // results/sun-up-hours.txt, as honeybee-radiance's annual daylight recipe writes them.
    TempDir dir;
    std::filesystem::create_directories(dir / "model/grid");
    std::filesystem::create_directories(dir / "results/__static_apertures__/default/total");
    writeFile(dir / "model/grid/room.pts", "0 0 0.8 0 0 1\n1 0 0.8 0 0 1\n");
    writeFile(dir / "results/sun-up-hours.txt", "7.5\n8.5\n9.5\n");
    const auto ill = writeFile(dir / "results/__static_apertures__/default/total/room.ill", "1 2 3\n4 5 6\n");
    ASSERT_EQ(fileKindOf(ill).id, FileKindId::SensorGrid);
    const SensorGrid grid = readSensorGrid(ill);
    EXPECT_EQ(std::filesystem::weakly_canonical(grid.pointsFile), std::filesystem::weakly_canonical(dir / "model/grid/room.pts"));
    EXPECT_EQ(grid.times, (std::vector<double>{7.5 * 3600.0, 8.5 * 3600.0, 9.5 * 3600.0}));
    EXPECT_EQ(grid.values, (std::vector<float>{1, 2, 3, 4, 5, 6}));
}

TEST(SensorGrid, PtsAndCsvAloneStayPointClouds) {
    TempDir dir;
    const auto pts = writeFile(dir / "scan.pts", planePoints());
    EXPECT_EQ(fileKindOf(pts).id, FileKindId::PointCloud);
    const auto csv = writeFile(dir / "cloud.csv", "x,y,z,value\n0,0,0,1\n1,0,0,2\n");
    EXPECT_EQ(fileKindOf(csv).id, FileKindId::PointCloud);
    // With a <stem>.pts beside it the same CSV is a sensor grid's result.
    writeFile(dir / "cloud.pts", "0 0 0\n1 0 0\n");
    EXPECT_EQ(fileKindOf(csv).id, FileKindId::SensorGrid);
    // .res has no other meaning: without its points file it is an error naming every path tried.
    const auto res = writeFile(dir / "lonely.res", "1\n2\n");
    expectFileError([&] { fileKindOf(res); }, res, "lonely.pts");
    expectFileError([&] { fileKindOf(res); }, res, "model/grid/lonely.pts");
}

TEST(SensorGrid, BadInputNamesTheFileAndWhatIsWrong) {
    TempDir dir;
    const auto pts = writeFile(dir / "g.pts", "0 0 0.8 0 0 1\n1 0 0.8 0 0 1\n0 1 0.8 0 0 1\n");
    const auto res = dir / "g.res";
    const auto read = [&] { readSensorGrid(res); };

    writeFile(res, "1\n2\n");
    try {
        readSensorGrid(res);
        ADD_FAILURE() << "a row count mismatch was accepted";
    } catch (const FileError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("has 2 result rows"), std::string::npos) << m;
        EXPECT_NE(m.find(pts.string() + " has 3 sensors"), std::string::npos) << m;
    }
    writeFile(res, "1\n2\n3\n4\n");
    expectFileError(read, res, "has 4 result rows");
    writeFile(res, "1\nabc\n3\n");
    expectFileError(read, res, "line 2, column 1: \"abc\" is not a finite number");
    writeFile(res, "1\n2\nnan\n");
    expectFileError(read, res, "line 3, column 1: the value is NaN");
    writeFile(res, "1 2\n3 4\n5\n");
    expectFileError(read, res, "line 3: has 1 values, expected 2 as in the first row");
    writeFile(res, "");
    expectFileError(read, res, "file is empty");
    writeFile(res, "# only a comment\n\n");
    expectFileError(read, res, "has no result rows");
    writeFile(res, "#?RADIANCE\nNCOMP=3\nFORMAT=ascii\n\n1 1 1\n2 2 2\n3 3 3\n");
    expectFileError(read, res, "NCOMP=3");

    writeFile(res, "1\n2\n3\n");
    writeFile(pts, "0 0 0.8 0 0 1\n1 0 0.8 0 1\n0 1 0.8 0 0 1\n");
    expectFileError(read, pts, "line 2: has 5 values, a sensor needs 6 (x y z dx dy dz) or 3 (x y z)");
    writeFile(pts, "0 0 0.8 0 0 1\n1 0 x 0 0 1\n0 1 0.8 0 0 1\n");
    expectFileError(read, pts, "line 2, column 3: \"x\" is not a finite number");
    writeFile(pts, "");
    expectFileError(read, pts, "file is empty");
    writeFile(pts, "# no sensors\n");
    expectFileError(read, pts, "has no sensors");

    // Absurd columns: sensors x columns over the memory cap is refused before it is allocated.
    writeFile(pts, "0 0 0.8\n1 0 0.8\n0 1 0.8\n");
    std::string wide;
    for (int c = 0; c < 20000; ++c) wide += "1 ";
    writeFile(res, wide + "\n" + wide + "\n" + wide + "\n");
    {
        // The text (120 kB) fits, its 60000 float values (240 kB) do not.
        const bauvox::test::ScopedMemoryLimit limit(200 * 1000);
        try {
            readSensorGrid(res);
            ADD_FAILURE() << "values over the memory cap were allocated";
        } catch (const LimitError& e) {
            EXPECT_EQ(std::string(e.what()).rfind(res.string() + ": ", 0), 0u) << e.what();
            EXPECT_NE(std::string(e.what()).find("3 sensors x 20000 columns"), std::string::npos) << e.what();
        }
    }
    EXPECT_EQ(readSensorGrid(res).columns, 20000u);
}

TEST(SensorGrid, ANonPlanarGridIsAVolume) {
    TempDir dir;
    std::string pts, res;
    for (int k = 0; k < 3; ++k) {
        for (int j = 0; j < 3; ++j) {
            for (int i = 0; i < 3; ++i) {
                pts += std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(k) + " 0 0 1\n";
                res += std::to_string(i + 10 * j + 100 * k) + "\n";
            }
        }
    }
    writeFile(dir / "cube.pts", pts);
    const auto file = writeFile(dir / "cube.da", res);
    const SensorGridInfo info = describeSensorGrid(readSensorGrid(file));
    EXPECT_FALSE(info.planar);
    EXPECT_EQ(info.planeAxis, -1);
    EXPECT_DOUBLE_EQ(info.maxValue, 222.0);
    MeasurementImportOptions options;
    options.resample.voxelSize = 1.0;
    const MeasurementImport imported = importMeasurement(file, options);
    ASSERT_EQ(imported.volume->dims(), (Dims3{3, 3, 3}));
    EXPECT_FLOAT_EQ(imported.volume->values<float>()[imported.volume->linearIndex(2, 1, 2)], 212.0f);
}
