// Sensor grids (Radiance / Honeybee daylight and comfort results): a points file of sensors and a
// result file of one row per sensor, one column per time step.

#include "bauvox/importers/SensorGrid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "../ByteCursor.hpp"
#include "../io/InputFile.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SizeLimits.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;
using detail::LineCursor;

namespace {

/// An annual result has one column per hour of a 365-day year.
constexpr std::size_t kHoursPerYear = 8760;
/// Rows of 8760 values of a dozen characters each must fit; anything much longer is not text.
constexpr std::size_t kMaxLineBytes = std::size_t{16} << 20;
/// How far up from a result file Honeybee's model/grid folder and sun-up-hours.txt are looked for.
constexpr int kParentLevels = 4;

std::string extensionOf(const fs::path& file) { return delimited::lowerCase(file.extension().string()); }

/// The fields of a data row: at @p delimiter (kWhitespace: runs of blanks), trimmed. Views into
/// @p line, so that rows of thousands of values cost no allocation per value.
void splitRow(std::string_view line, char delimiter, std::vector<std::string_view>& out) {
    out.clear();
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
    std::size_t at = 0;
    if (delimiter == delimited::kWhitespace) {
        while (at < line.size()) {
            while (at < line.size() && blank(line[at])) ++at;
            const std::size_t begin = at;
            while (at < line.size() && !blank(line[at])) ++at;
            if (at > begin) out.push_back(line.substr(begin, at - begin));
        }
        return;
    }
    for (;;) {
        const std::size_t end = std::min(line.find(delimiter, at), line.size());
        std::string_view field = line.substr(at, end - at);
        while (!field.empty() && blank(field.front())) field.remove_prefix(1);
        while (!field.empty() && blank(field.back())) field.remove_suffix(1);
        out.push_back(field);
        if (end == line.size()) break;
        at = end + 1;
    }
}

/// The number in @p field, or a FileError saying where and why not (NaN and infinities by name).
double numberAt(const fs::path& file, std::size_t line, std::size_t column, std::string_view field) {
    if (const auto v = delimited::parseNumber(field)) return *v;
    const std::string where = "line " + std::to_string(line) + ", column " + std::to_string(column + 1) + ": ";
    if (delimited::lowerCase(field).find("nan") != std::string::npos) throw FileError(file, where + "the value is NaN");
    if (field.empty()) throw FileError(file, where + "the value is missing (empty field)");
    throw FileError(file, where + quoteForMessage(field) + " is not a finite number");
}

std::string readText(const fs::path& file) {
    io::InputFile in(file);
    if (in.size() == 0) throw FileError(file, "file is empty");
    return in.readAll();
}

struct Points {
    std::vector<glm::dvec3> positions;
    std::vector<glm::dvec3> normals;
};

Points readPoints(const fs::path& file) {
    const std::string text = readText(file);
    LineCursor lines(text, file, kMaxLineBytes);
    Points out;
    std::vector<std::string_view> fields;
    std::string_view line;
    char delimiter = 0;
    while (lines.next(line)) {
        if (delimited::isCommentOrBlank(line)) continue;
        if (delimiter == 0) delimiter = delimited::detectDelimiter(line);
        splitRow(line, delimiter, fields);
        if (fields.size() != 6 && fields.size() != 3) {
            throw FileError(file, "line " + std::to_string(lines.lineNumber()) + ": has " + std::to_string(fields.size()) +
                                      " values, a sensor needs 6 (x y z dx dy dz) or 3 (x y z)");
        }
        double v[6] = {0, 0, 0, 0, 0, 0};
        for (std::size_t i = 0; i < fields.size(); ++i) v[i] = numberAt(file, lines.lineNumber(), i, fields[i]);
        out.positions.emplace_back(v[0], v[1], v[2]);
        out.normals.emplace_back(v[3], v[4], v[5]);
    }
    if (out.positions.empty()) throw FileError(file, "has no sensors (only blank or comment lines)");
    return out;
}

/// A Radiance header ("#?RADIANCE" ... up to the first blank line): only one-component ASCII
/// matrices are results bauvox reads.
void skipRadianceHeader(const fs::path& file, LineCursor& lines) {
    std::string_view line;
    while (lines.next(line) && !line.empty()) {
        if (line.starts_with("FORMAT=") && line != "FORMAT=ascii") {
            throw FileError(file, "line " + std::to_string(lines.lineNumber()) + ": " + quoteForMessage(line) +
                                      ": only ASCII Radiance results are read (convert with rmtxop -fa)");
        }
        if (line.starts_with("NCOMP=") && line != "NCOMP=1") {
            throw FileError(file, "line " + std::to_string(lines.lineNumber()) + ": " + quoteForMessage(line) +
                                      ": one value per sensor and step expected (combine the channels with rmtxop -c 47.4 119.9 11.6)");
        }
    }
}

/// Hours of the year from Honeybee's sun-up-hours.txt beside the result or up to kParentLevels
/// folders up, when it lists exactly @p columns hours; else empty.
std::vector<double> sunUpHours(const fs::path& resultFile, std::size_t columns, fs::path& found) {
    fs::path folder = fs::absolute(resultFile).parent_path();
    for (int level = 0; level <= kParentLevels && !folder.empty(); ++level, folder = folder.parent_path()) {
        const fs::path candidate = folder / "sun-up-hours.txt";
        std::error_code ec;
        if (!fs::is_regular_file(candidate, ec)) {
            if (folder == folder.parent_path()) break;
            continue;
        }
        found = candidate;
        const std::string text = readText(candidate);
        LineCursor lines(text, candidate);
        std::vector<double> hours;
        std::string_view line;
        while (lines.next(line)) {
            if (delimited::isCommentOrBlank(line)) continue;
            hours.push_back(numberAt(candidate, lines.lineNumber(), 0, line));
            if (hours.size() > columns) return {};
        }
        return hours.size() == columns ? hours : std::vector<double>{};
    }
    return {};
}

}  // namespace

std::vector<std::string> sensorResultExtensions() { return {".res", ".ill", ".da", ".csv"}; }

std::vector<fs::path> sensorPointsCandidates(const fs::path& resultFile) {
    const fs::path name = resultFile.stem().string() + ".pts";
    std::vector<fs::path> out{resultFile.parent_path() / name};
    fs::path folder = resultFile.parent_path();
    for (int level = 0; level < kParentLevels; ++level) {
        folder = folder.empty() ? fs::path("..") : folder / "..";
        out.push_back((folder / "model" / "grid" / name).lexically_normal());
    }
    return out;
}

fs::path findSensorPoints(const fs::path& resultFile) {
    for (const fs::path& candidate : sensorPointsCandidates(resultFile)) {
        std::error_code ec;
        if (fs::is_regular_file(candidate, ec)) return candidate;
    }
    return {};
}

namespace {

[[noreturn]] void throwNoPoints(const fs::path& file) {
    std::string tried;
    for (const fs::path& candidate : sensorPointsCandidates(file)) tried += (tried.empty() ? "" : ", ") + candidate.string();
    throw FileError(file, "a sensor-grid result needs its sensor points file; none of these exists: " + tried);
}

}  // namespace

bool isSensorResult(const fs::path& file) {
    const std::string ext = extensionOf(file);
    const auto known = sensorResultExtensions();
    if (std::find(known.begin(), known.end(), ext) == known.end()) return false;
    if (!findSensorPoints(file).empty()) return true;
    if (ext == ".csv") return false;  // a point cloud as text
    throwNoPoints(file);
}

SensorGrid readSensorGrid(const fs::path& resultFile) {
    SensorGrid grid;
    grid.resultFile = resultFile;
    grid.format = extensionOf(resultFile).substr(1);
    grid.pointsFile = findSensorPoints(resultFile);
    if (grid.pointsFile.empty()) throwNoPoints(resultFile);
    Points points = readPoints(grid.pointsFile);
    const std::size_t sensors = points.positions.size();

    const std::string text = readText(resultFile);
    LineCursor lines(text, resultFile, kMaxLineBytes);
    if (std::string_view(text).starts_with("#?RADIANCE")) skipRadianceHeader(resultFile, lines);
    std::vector<std::string_view> fields;
    std::string_view line;
    char delimiter = 0;
    std::size_t rows = 0;
    while (lines.next(line)) {
        if (delimited::isCommentOrBlank(line)) continue;
        if (delimiter == 0) {
            delimiter = delimited::detectDelimiter(line);
            splitRow(line, delimiter, fields);
            const bool numbers = std::all_of(fields.begin(), fields.end(), [](std::string_view f) { return delimited::parseNumber(f).has_value(); });
            if (!numbers && grid.format == "csv") {
                for (const std::string& name : delimited::splitFields(line, delimiter)) grid.columnNames.push_back(name);
                grid.columns = grid.columnNames.size();
                continue;
            }
        }
        splitRow(line, delimiter, fields);
        if (grid.columns == 0) {
            grid.columns = fields.size();
            try {
                const std::uint64_t count = checkedMultiply(sensors, grid.columns, "sensors x columns");
                checkAllocation(checkedMultiply(count, sizeof(float), "sensor values"),
                                "values of " + std::to_string(sensors) + " sensors x " + std::to_string(grid.columns) + " columns");
                grid.values.reserve(static_cast<std::size_t>(count));
            } catch (const LimitError& e) {
                throw LimitError(resultFile.string() + ": " + e.what());  // which file asked for it
            }
        }
        if (fields.size() != grid.columns) {
            throw FileError(resultFile, "line " + std::to_string(lines.lineNumber()) + ": has " + std::to_string(fields.size()) +
                                            " values, expected " + std::to_string(grid.columns) + " as in the first row");
        }
        ++rows;
        if (rows > sensors) continue;  // counted for the message below, not stored
        for (std::size_t c = 0; c < fields.size(); ++c) {
            grid.values.push_back(static_cast<float>(numberAt(resultFile, lines.lineNumber(), c, fields[c])));
        }
    }
    if (rows == 0) throw FileError(resultFile, "has no result rows (only blank, comment or header lines)");
    if (rows != sensors) {
        throw FileError(resultFile, "has " + std::to_string(rows) + " result rows, but " + grid.pointsFile.string() + " has " +
                                        std::to_string(sensors) + " sensors (one row per sensor expected)");
    }
    grid.sensors = PointCloud(std::move(points.positions));
    grid.normals = std::move(points.normals);

    fs::path hoursFile;
    const std::vector<double> hours = sunUpHours(resultFile, grid.columns, hoursFile);
    if (!hours.empty()) {
        for (double h : hours) grid.times.push_back(h * 3600.0);
        grid.timesSource = "hours of the year from " + hoursFile.string();
    } else if (grid.columns == kHoursPerYear) {
        for (std::size_t h = 0; h < kHoursPerYear; ++h) grid.times.push_back((static_cast<double>(h) + 0.5) * 3600.0);
        grid.timesSource = "the 8760 hours of the year, mid-hour";
    } else {
        grid.timesSource = "the column index (no times)";
    }
    return grid;
}

SensorGridInfo describeSensorGrid(const SensorGrid& grid) {
    SensorGridInfo info;
    info.format = grid.format;
    info.pointsFile = grid.pointsFile;
    info.sensors = grid.sensors.size();
    info.columns = grid.columns;
    info.bounds = grid.sensors.bounds();
    const glm::dvec3 size = info.bounds.size();
    const double largest = std::max({size.x, size.y, size.z});
    for (int a = 0; a < 3; ++a) {
        if (size[a] <= 1e-9 * largest && largest > 0.0) {
            info.planar = true;
            info.planeAxis = a;
            break;
        }
    }
    info.commonNormal = grid.normals.front();
    for (const glm::dvec3& n : grid.normals) {
        if (n != info.commonNormal) {
            info.commonNormal = glm::dvec3(0.0);
            break;
        }
    }
    info.minValue = std::numeric_limits<double>::infinity();
    info.maxValue = -std::numeric_limits<double>::infinity();
    for (float v : grid.values) {
        info.minValue = std::min(info.minValue, static_cast<double>(v));
        info.maxValue = std::max(info.maxValue, static_cast<double>(v));
    }
    info.times = grid.times;
    return info;
}

std::string sensorGridInfoJson(const SensorGridInfo& info) {
    using json = nlohmann::ordered_json;
    const auto vec = [](const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); };
    json out = json::object();
    out["kind"] = "sensor-grid";
    out["format"] = info.format;
    out["points_file"] = info.pointsFile.string();
    out["sensors"] = info.sensors;
    out["columns"] = info.columns;
    out["timesteps"] = info.columns;
    out["times"] = info.times.empty() ? json(nullptr) : json(info.times);
    out["time_unit"] = info.times.empty() ? json(nullptr) : json("s");
    out["bounds"] = json::array({vec(info.bounds.min), vec(info.bounds.max)});
    out["planar"] = info.planar;
    out["plane_axis"] = info.planeAxis >= 0 ? json(std::string(1, static_cast<char>('x' + info.planeAxis))) : json(nullptr);
    out["normal"] = info.commonNormal == glm::dvec3(0.0) ? json(nullptr) : vec(info.commonNormal);
    out["range"] = json::array({info.minValue, info.maxValue});
    return out.dump();
}

MeasurementImport importSensorGrid(const fs::path& resultFile, const MeasurementImportOptions& options) {
    const SensorGrid grid = readSensorGrid(resultFile);
    ResampleOptions resample = options.resample;
    resample.progress = options.progress;
    const ResampleResult r = resamplePointSteps(grid.sensors, grid.values, grid.columns, resultFile.stem().string(), resample);
    MeasurementImport out;
    out.volume = r.volume;
    if (grid.format == "ill") out.volume->setUnit("lx");
    if (!grid.times.empty()) out.volume->setTimes(grid.times);
    const SensorGridInfo info = describeSensorGrid(grid);
    char line[512];
    std::snprintf(line, sizeof line, "read %zu sensors from %s, %zu column(s) from %s (%s)", info.sensors,
                  grid.pointsFile.string().c_str(), grid.columns, resultFile.string().c_str(),
                  info.planar ? "planar: a one-voxel-thick slab" : "not planar");
    out.report.emplace_back(line);
    out.report.push_back("steps: " + grid.timesSource + (grid.times.empty() ? "" : ", times in seconds from 1 January 00:00"));
    std::snprintf(line, sizeof line, "resampled with the %s kernel, radius %.6g, voxel %.6g (median sensor spacing %.6g) -> %llu x %llu x %llu voxels x %zu step(s)",
                  std::string(resampleKernelName(resample.kernel)).c_str(), r.radius, r.voxelSize, r.medianSpacing,
                  static_cast<unsigned long long>(r.volume->dims()[0]), static_cast<unsigned long long>(r.volume->dims()[1]),
                  static_cast<unsigned long long>(r.volume->dims()[2]), r.volume->timeStepCount());
    out.report.emplace_back(line);
    std::snprintf(line, sizeof line, "coverage %.2f %% (the rest are empty)", 100.0 * r.coverage);
    out.report.emplace_back(line);
    return out;
}

}  // namespace bauvox::importers
