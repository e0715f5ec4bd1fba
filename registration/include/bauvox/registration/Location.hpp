#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace bauvox::registration {

/// The prototype's manual "Location" adjustment of a registered volume: a shift, a rotation and a
/// uniform scale applied in building coordinates after the estimated local -> building transform,
/// turning and scaling about a pivot (normally the volume's centre) so the volume stays in place.
struct Location {
    /// Building metres added after rotation and scaling.
    glm::dvec3 translation{0.0};
    /// Rotation about the building X, Y and Z axes through the pivot, in degrees, applied in the
    /// order X, then Y, then Z.
    glm::dvec3 rotationDegrees{0.0};
    /// Uniform scale about the pivot (> 0).
    double scale = 1.0;
    /// The fixed point of rotation and scale, building coordinates.
    glm::dvec3 pivot{0.0};
};

/// T(translation) * T(pivot) * Rz * Ry * Rx * S(scale) * T(-pivot).
/// @throws Error if a value is not finite or the scale is not positive.
glm::dmat4 locationMatrix(const Location& location);

/// The adjustment applied after the estimated transform: locationMatrix(location) * estimated.
glm::dmat4 composeLocation(const Location& location, const glm::dmat4& estimated);

}  // namespace bauvox::registration
