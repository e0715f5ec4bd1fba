#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "bauvox/core/Box3.hpp"

#include "bauvox/core/SceneSchema.hpp"

namespace bauvox {

/// A perspective camera in building coordinates.
struct Camera {
    glm::dvec3 position{5.0, -5.0, 5.0};
    glm::dvec3 target{0.0, 0.0, 0.0};
    /// Up hint; need not be orthogonal to the view direction, must not be parallel to it.
    glm::dvec3 up{0.0, 0.0, 1.0};
    /// Vertical field of view in degrees, in (0, 180).
    double fovYDegrees = schema::kFovY.defaultValue;
    /// Distances of the near and far clip planes, 0 < near < far.
    double nearPlane = 0.05;
    double farPlane = 500.0;

    /// World -> eye (OpenGL convention: the camera looks down -Z).
    glm::dmat4 viewMatrix() const;
    /// Eye -> clip for an image of @p aspect = width / height.
    glm::dmat4 projectionMatrix(double aspect) const;

    bool operator==(const Camera&) const = default;

    /// A camera that looks at @p box from the direction @p viewDirection (from the camera towards
    /// the box) so the whole box fits in view, near/far planes enclosing it. An @p aspect (width /
    /// height) below 1 narrows the horizontal view, and the camera steps back so the box still fits.
    static Camera framing(const Box3& box, const glm::dvec3& viewDirection, double fovYDegrees = 45.0, double aspect = 1.0);
};

}  // namespace bauvox
