#include "bauvox/importers/PointCloudReader.hpp"

#include <algorithm>
#include <cstring>

#include <nlohmann/json.hpp>

#include "../ByteCursor.hpp"
#include "CloudBuilder.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/MessageText.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

bool startsWith(std::span<const char> bytes, std::string_view prefix) {
    return bytes.size() >= prefix.size() && std::memcmp(bytes.data(), prefix.data(), prefix.size()) == 0;
}

std::string extensionOf(const fs::path& file) { return delimited::lowerCase(file.extension().string()); }

constexpr std::string_view kTextExtensions[] = {".xyz", ".csv", ".txt", ".pts", ".asc"};
constexpr std::string_view kExtensions[] = {".pcd", ".ply", ".las", ".laz", ".xyz", ".csv", ".txt", ".pts", ".asc"};

bool isTextExtension(const std::string& ext) {
    return std::find(std::begin(kTextExtensions), std::end(kTextExtensions), ext) != std::end(kTextExtensions);
}

std::string extensionList() {
    std::string out;
    for (const std::string_view e : kExtensions) out += (out.empty() ? "" : " ") + std::string(e);
    return out;
}

}  // namespace

std::span<const std::string_view> pointCloudExtensions() noexcept { return kExtensions; }

bool hasPointCloudExtension(const fs::path& file) {
    const std::string ext = extensionOf(file);
    return std::find(std::begin(kExtensions), std::end(kExtensions), ext) != std::end(kExtensions);
}

PointCloudFile readPointCloud(const fs::path& file, const PointCloudReadOptions& options) {
    const std::vector<char> bytes = detail::readWholeFile(file);
    if (bytes.empty()) throw FileError(file, "file is empty");
    const std::string ext = extensionOf(file);
    PointCloudFile out;
    if (startsWith(bytes, "LASF")) {
        out = detail::readLas(file, bytes, options);
    } else if (startsWith(bytes, "ply\n") || startsWith(bytes, "ply\r\n")) {
        out = detail::readPly(file, bytes, options);
    } else if (startsWith(bytes, "# .PCD") || startsWith(bytes, "VERSION") || startsWith(bytes, "FIELDS") || ext == ".pcd") {
        out = detail::readPcd(file, bytes, options);
    } else if (ext == ".las" || ext == ".laz") {
        throw FileError(file, "not a LAS file (no \"LASF\" signature)");
    } else if (ext == ".ply") {
        throw FileError(file, "not a PLY file (the first line is not \"ply\")");
    } else if (isTextExtension(ext)) {
        out = detail::readTextPoints(file, bytes, options);
    } else {
        throw FileError(file, "unsupported point cloud format " + quoteForMessage(ext) + " (supported: " + extensionList() + ")");
    }
    if (out.cloud.empty()) {
        throw FileError(file, out.invalidPoints ? "has no point with finite coordinates (" + std::to_string(out.invalidPoints) + " invalid)"
                                                : "has no points");
    }
    reportProgress(options.progress, 1.0, "reading");
    return out;
}

PointCloudInfo describePointCloud(const fs::path& file, const PointCloudReadOptions& options) {
    const PointCloudFile read = readPointCloud(file, options);
    PointCloudInfo info;
    info.format = read.format;
    info.count = read.cloud.size();
    info.invalidPoints = read.invalidPoints;
    info.bounds = read.cloud.bounds();
    info.fields = read.cloud.columnNames();
    return info;
}

std::string pointCloudInfoJson(const PointCloudInfo& info) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    out["kind"] = "points";
    out["format"] = info.format;
    out["count"] = info.count;
    out["invalid"] = info.invalidPoints;
    out["bounds"] = {{info.bounds.min.x, info.bounds.min.y, info.bounds.min.z},
                     {info.bounds.max.x, info.bounds.max.y, info.bounds.max.z}};
    out["fields"] = info.fields;
    return out.dump();
}

}  // namespace bauvox::importers
