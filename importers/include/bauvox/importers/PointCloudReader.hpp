#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>
#include <string>
#include <vector>

#include "bauvox/core/Box3.hpp"
#include "bauvox/core/PointCloud.hpp"
#include "bauvox/core/Progress.hpp"

namespace bauvox::importers {

/// Options of readPointCloud.
struct PointCloudReadOptions {
    /// Text formats only: the name of each column in order ("x,y,z,value" -> {"x","y","z","value"});
    /// an empty name or "-" skips the column. Empty: the file's header row names them, or without
    /// one the columns are x, y, z, column4, column5, ...
    std::vector<std::string> columns;
    ProgressCallback progress;
};

/// A point cloud as read from a file.
struct PointCloudFile {
    PointCloud cloud;
    /// "pcd", "ply", "las" or "text".
    std::string format;
    /// Points dropped because a coordinate was not finite (NaN marks "no return" in organised PCD scans).
    std::uint64_t invalidPoints = 0;
};

/// Reads a point cloud, recognised by its magic bytes first and its extension second:
/// - PCD v0.5-0.7 (`ascii`, `binary`, `binary_compressed`), any numeric field; `rgb`/`rgba` are
///   unpacked to red, green, blue (0-255); a field of COUNT n becomes name_0 ... name_{n-1}.
/// - PLY 1.0 (`ascii`, `binary_little_endian`, `binary_big_endian`): the `vertex` element; every
///   scalar property besides x, y, z becomes a field; other elements and list properties are skipped.
/// - LAS 1.0-1.4, point formats 0-10, uncompressed; scale and offset applied in double precision.
///   Fields: intensity, return_number, number_of_returns, classification, scan_angle (degrees),
///   user_data, point_source_id, and where the format has them gps_time, red, green, blue, nir.
///   LAZ is refused with "compressed LAS is not supported, decompress it first".
/// - Text (`.xyz`, `.csv`, `.txt`, `.pts`, `.asc`): delimiter (',', ';', tab, blanks) and header row
///   detected; see PointCloudReadOptions::columns.
/// @throws FileError naming the file and what is wrong (truncated data, header values that
///         contradict the file size, a garbage number with its line), LimitError past the memory cap.
PointCloudFile readPointCloud(const std::filesystem::path& file, const PointCloudReadOptions& options = {});

/// The point-cloud extensions, lower case with their dot (.pcd .ply .las .laz .xyz .csv .txt .pts .asc).
std::span<const std::string_view> pointCloudExtensions() noexcept;

/// True if @p file has one of pointCloudExtensions() (in any case).
bool hasPointCloudExtension(const std::filesystem::path& file);

/// What `bauvox info` reports for a point cloud.
struct PointCloudInfo {
    std::string format;
    /// Points with finite coordinates.
    std::uint64_t count = 0;
    std::uint64_t invalidPoints = 0;
    Box3 bounds;
    /// "x", "y", "z", then the scalar fields.
    std::vector<std::string> fields;
};

/// Reads @p file and summarises it. @throws as readPointCloud.
PointCloudInfo describePointCloud(const std::filesystem::path& file, const PointCloudReadOptions& options = {});

/// @p info as one JSON object: {"kind":"points","format":"ply","count":N,"invalid":M,
/// "bounds":[[minx,miny,minz],[maxx,maxy,maxz]],"fields":["x","y","z",...]}.
std::string pointCloudInfoJson(const PointCloudInfo& info);

}  // namespace bauvox::importers

namespace bauvox::importers {

/// Writes @p cloud as binary little-endian PLY: x, y, z as double (no precision lost), every
/// field as a float property of the same name. Written atomically. @throws FileError.
void writePly(const std::filesystem::path& file, const PointCloud& cloud);

}  // namespace bauvox::importers
