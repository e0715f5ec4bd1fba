#pragma once

#include <limits>

#include <glm/vec3.hpp>
#include <glm/mat4x4.hpp>

namespace bauvox {

/// An axis-aligned box in some metric frame (building or a volume's local frame). A default
/// constructed box is empty (min > max) and grows with extend().
struct Box3 {
    glm::dvec3 min{std::numeric_limits<double>::infinity()};
    glm::dvec3 max{-std::numeric_limits<double>::infinity()};

    /// True when nothing has been added (or the box is inverted on any axis).
    bool empty() const noexcept { return !(min.x <= max.x && min.y <= max.y && min.z <= max.z); }
    /// Grows the box to contain @p p.
    void extend(const glm::dvec3& p) noexcept {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    /// Grows the box to contain @p other (no-op when other is empty).
    void extend(const Box3& other) noexcept {
        if (other.empty()) return;
        extend(other.min);
        extend(other.max);
    }
    glm::dvec3 size() const noexcept { return empty() ? glm::dvec3(0.0) : max - min; }
    glm::dvec3 center() const noexcept { return 0.5 * (min + max); }
    bool contains(const glm::dvec3& p) const noexcept {
        return p.x >= min.x && p.y >= min.y && p.z >= min.z && p.x <= max.x && p.y <= max.y &&
               p.z <= max.z;
    }
    /// True when the two boxes share at least a point (touching counts); false if either is empty.
    bool intersects(const Box3& o) const noexcept {
        return !empty() && !o.empty() && min.x <= o.max.x && o.min.x <= max.x && min.y <= o.max.y && o.min.y <= max.y &&
               min.z <= o.max.z && o.min.z <= max.z;
    }
    /// The axis-aligned box around this box's eight corners mapped by the affine @p m.
    Box3 transformed(const glm::dmat4& m) const noexcept {
        Box3 out;
        if (empty()) return out;
        for (int c = 0; c < 8; ++c) {
            const glm::dvec3 corner{(c & 1) ? max.x : min.x, (c & 2) ? max.y : min.y,
                                    (c & 4) ? max.z : min.z};
            out.extend(glm::dvec3(m * glm::dvec4(corner, 1.0)));
        }
        return out;
    }
};

}  // namespace bauvox
