#pragma once

#include <optional>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace bauvox::app {

/// A layer's manual placement as the Location panel shows it: a move, a rotation and a scale, the
/// latter two about a pivot (the volume's centre), so turning a volume does not swing it away.
struct Placement {
    /// Building metres.
    glm::dvec3 translation{0.0};
    /// Degrees about the building X, Y and Z axes, applied in that order (R = Rz Ry Rx).
    glm::dvec3 rotationDegrees{0.0};
    /// Factors along the volume's own axes (before rotation); positive.
    glm::dvec3 scale{1.0};
    bool operator==(const Placement&) const = default;
};

/// The layer transform for @p placement about @p pivot:
/// T(translation) T(pivot) Rz Ry Rx S T(-pivot).
glm::dmat4 composePlacement(const Placement& placement, const glm::dvec3& pivot);

/// The placement that composePlacement turns into @p transform about @p pivot; nullopt when the
/// transform is not of that form (shear, a mirror, a projective part): such a transform, e.g. an
/// affine registration, is shown as a matrix and only replaced on request.
std::optional<Placement> decomposePlacement(const glm::dmat4& transform, const glm::dvec3& pivot);

}  // namespace bauvox::app
