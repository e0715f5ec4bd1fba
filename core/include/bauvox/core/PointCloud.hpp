#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/Box3.hpp"

namespace bauvox {

/// One named scalar attribute of a point cloud ("intensity", "classification", "red"), one value
/// per point.
struct PointField {
    std::string name;
    std::vector<double> values;
    bool operator==(const PointField&) const = default;
};

/// Irregular measurement points with named scalar fields, as a scanner, a tomograph or a lidar
/// delivers them, in the instrument's (or a survey's) frame.
///
/// Coordinates are double precision: georeferenced clouds carry offsets of 10^5..10^7 m and must
/// keep millimetres until they are made local (the resampler subtracts the grid origin in double
/// before anything goes to single precision). Points whose coordinates are not finite are never
/// stored; readers count them separately.
class PointCloud {
public:
    PointCloud() = default;
    /// Takes the positions; fields are added with addField().
    /// @throws Error if a coordinate is not finite.
    explicit PointCloud(std::vector<glm::dvec3> positions);

    std::size_t size() const noexcept { return positions_.size(); }
    bool empty() const noexcept { return positions_.empty(); }
    const std::vector<glm::dvec3>& positions() const noexcept { return positions_; }

    /// Adds a field. @throws Error if the name is empty, "x"/"y"/"z", already present, or
    /// @p values does not have size() entries.
    void addField(std::string name, std::vector<double> values);
    const std::vector<PointField>& fields() const noexcept { return fields_; }
    /// The field called @p name, or nullptr.
    const PointField* field(std::string_view name) const noexcept;
    /// "x", "y", "z" followed by the field names in order.
    std::vector<std::string> columnNames() const;

    /// Box around every point (empty for an empty cloud). O(n), not cached.
    Box3 bounds() const noexcept;

    bool operator==(const PointCloud&) const = default;

private:
    std::vector<glm::dvec3> positions_;
    std::vector<PointField> fields_;
};

}  // namespace bauvox
