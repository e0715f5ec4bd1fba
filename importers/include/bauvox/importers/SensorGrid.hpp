#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/Box3.hpp"
#include "bauvox/core/PointCloud.hpp"
#include "bauvox/importers/MeasurementImport.hpp"

namespace bauvox::importers {

/// Extensions of sensor-grid result files (Radiance / Honeybee): ".res", ".ill", ".da", ".csv".
std::vector<std::string> sensorResultExtensions();

/// The points files a result file's sensors may be in, in the order they are tried (Honeybee's
/// layout, docs/formats.md "Sensor grids"): `<stem>.pts` beside it, then `model/grid/<stem>.pts`
/// in each of its first four parent folders.
std::vector<std::filesystem::path> sensorPointsCandidates(const std::filesystem::path& resultFile);

/// The first of sensorPointsCandidates that exists; empty when none does.
std::filesystem::path findSensorPoints(const std::filesystem::path& resultFile);

/// True if @p file has a result extension and a points file (the rule that makes a `.csv` a
/// sensor grid rather than a point cloud). @throws FileError for a `.res`, `.ill` or `.da` file
/// without one, naming every path tried (those extensions mean nothing else to bauvox).
bool isSensorResult(const std::filesystem::path& file);

/// A sensor grid and its results: one row of values per sensor, one column per time step.
struct SensorGrid {
    std::filesystem::path resultFile;
    std::filesystem::path pointsFile;
    /// Sensor positions (the cloud has no fields; the values are below).
    PointCloud sensors;
    /// The sensors' normals (dx dy dz); (0, 0, 0) where the points file gives only x y z.
    std::vector<glm::dvec3> normals;
    /// Sensor-major: sensor i's column c at i * columns + c.
    std::vector<float> values;
    std::size_t columns = 0;
    /// Column names from a CSV header row; empty when the file has none.
    std::vector<std::string> columnNames;
    /// "res", "ill", "da", "csv".
    std::string format;
    /// Time of each column in seconds, or empty (the steps are the column index): an annual file
    /// of 8760 columns gives hour h of the year the time (h + 0.5) x 3600 s from 1 January 00:00,
    /// the middle of the hour (the hour a weather file's row h + 1 covers); Honeybee's
    /// sun-up-hours.txt (beside the result or up to four folders up) listing exactly one hour per
    /// column gives each column hour x 3600 s.
    std::vector<double> times;
    /// Where the times come from, for the import report.
    std::string timesSource;
};

/// Reads a result file and its points file (findSensorPoints).
/// @throws FileError naming the file at fault and the line: a points line with other than 6 (or 3)
///         numbers, a non-numeric or NaN value, rows with differing column counts, row counts that
///         disagree between the two files, empty files, no points file; LimitError when sensors x
///         columns exceeds the memory cap.
SensorGrid readSensorGrid(const std::filesystem::path& resultFile);

/// What `bauvox info` reports about a sensor grid.
struct SensorGridInfo {
    std::string format;
    std::filesystem::path pointsFile;
    std::size_t sensors = 0;
    std::size_t columns = 0;
    Box3 bounds;
    /// All sensors in one axis-aligned plane (one bounding-box extent is zero).
    bool planar = false;
    /// The axis normal to that plane (0, 1, 2), -1 when not planar.
    int planeAxis = -1;
    /// Every sensor's normal when they all agree, else (0, 0, 0).
    glm::dvec3 commonNormal{0.0};
    /// Finite min and max over every value.
    double minValue = 0.0, maxValue = 0.0;
    std::vector<double> times;
};
SensorGridInfo describeSensorGrid(const SensorGrid& grid);
/// {"kind":"sensor-grid","format":"ill","points_file":...,"sensors":N,"columns":C,"timesteps":C,
///  "times":[...]|null,"time_unit":"s"|null,"bounds":[[..],[..]],"planar":true,"plane_axis":"z"|null,
///  "normal":[0,0,1]|null,"range":[min,max]}.
std::string sensorGridInfoJson(const SensorGridInfo& info);

/// Imports a sensor grid as a volume: every column resampled onto one grid (resamplePointSteps)
/// as one time step, with the grid's times; a planar grid gives a one-voxel-thick slab.
MeasurementImport importSensorGrid(const std::filesystem::path& resultFile, const MeasurementImportOptions& options);

}  // namespace bauvox::importers
