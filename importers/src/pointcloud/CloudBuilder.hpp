#pragma once

// Shared by the point-cloud readers: collects points and fields column by column, drops points
// with non-finite coordinates, and checks every reservation against the memory cap.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/PointCloud.hpp"
#include "bauvox/core/Progress.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/PointCloudReader.hpp"

namespace bauvox::importers::detail {

/// The most scalar fields one point may carry.
inline constexpr std::size_t kMaxPointFields = 64;

class CloudBuilder {
public:
    /// @throws FileError if there are more than kMaxPointFields names or a name repeats or is a coordinate.
    CloudBuilder(const std::filesystem::path& file, std::vector<std::string> fieldNames)
        : names_(std::move(fieldNames)), fields_(names_.size()) {
        if (names_.size() > kMaxPointFields) {
            throw FileError(file, "has " + std::to_string(names_.size()) + " scalar fields per point; at most " +
                                      std::to_string(kMaxPointFields) + " are read");
        }
        for (std::size_t i = 0; i < names_.size(); ++i) {
            if (names_[i] == "x" || names_[i] == "y" || names_[i] == "z") throw FileError(file, "field " + quoteForMessage(names_[i]) + " given twice");
            for (std::size_t j = 0; j < i; ++j) {
                if (names_[i] == names_[j]) throw FileError(file, "field " + quoteForMessage(names_[i]) + " given twice");
            }
        }
    }

    std::size_t fieldCount() const noexcept { return names_.size(); }

    /// Reserves room for @p count points after checking the bytes against the memory cap.
    void reserve(std::uint64_t count) {
        const std::uint64_t perPoint = sizeof(glm::dvec3) + sizeof(double) * names_.size();
        checkAllocation(checkedMultiply(count, perPoint, "point cloud size"),
                        "point cloud of " + std::to_string(count) + " points with " + std::to_string(names_.size()) +
                            " fields");
        positions_.reserve(static_cast<std::size_t>(count));
        for (auto& f : fields_) f.reserve(static_cast<std::size_t>(count));
    }

    /// Adds a point; @p values has fieldCount() entries. Points with a non-finite coordinate are counted, not kept.
    void add(const glm::dvec3& p, const double* values) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            ++invalid_;
            return;
        }
        if (positions_.size() == positions_.capacity()) {
            const std::uint64_t next = positions_.empty() ? 1024 : 2 * static_cast<std::uint64_t>(positions_.size());
            reserve(next);
        }
        positions_.push_back(p);
        for (std::size_t i = 0; i < fields_.size(); ++i) fields_[i].push_back(values[i]);
    }

    PointCloudFile finish(std::string format) {
        PointCloudFile out;
        out.cloud = PointCloud(std::move(positions_));
        for (std::size_t i = 0; i < names_.size(); ++i) out.cloud.addField(names_[i], std::move(fields_[i]));
        out.format = std::move(format);
        out.invalidPoints = invalid_;
        return out;
    }

private:
    std::vector<std::string> names_;
    std::vector<glm::dvec3> positions_;
    std::vector<std::vector<double>> fields_;
    std::uint64_t invalid_ = 0;
};

/// Reports progress every 2^16 points: fraction of @p total done.
inline void reportEvery(const ProgressCallback& progress, std::uint64_t done, std::uint64_t total) {
    if (progress && total > 0 && (done & 0xFFFF) == 0) reportProgress(progress, static_cast<double>(done) / static_cast<double>(total), "reading");
}

PointCloudFile readPcd(const std::filesystem::path& file, std::span<const char> bytes, const PointCloudReadOptions& options);
PointCloudFile readPly(const std::filesystem::path& file, std::span<const char> bytes, const PointCloudReadOptions& options);
PointCloudFile readLas(const std::filesystem::path& file, std::span<const char> bytes, const PointCloudReadOptions& options);
PointCloudFile readTextPoints(const std::filesystem::path& file, std::span<const char> bytes, const PointCloudReadOptions& options);

}  // namespace bauvox::importers::detail
