#pragma once

#include <glm/vec3.hpp>

#include "bauvox/core/Box3.hpp"
#include "bauvox/core/Camera.hpp"

namespace bauvox::app {

/// Mouse navigation of a perspective camera around its target, in building coordinates (Z up):
/// a turntable orbit (dragging sideways turns about the vertical axis through the target, dragging
/// up and down tilts, stopping short of the poles), panning in the view plane, and zooming towards
/// the target. Pure functions of the camera, so they are tested without a window.
namespace navigation {

/// Turns the camera about the target: @p yawRadians about the vertical through the target,
/// @p pitchRadians about the camera's horizontal axis (clamped 1 degree short of straight up/down).
Camera orbit(const Camera& camera, double yawRadians, double pitchRadians);

/// Moves camera and target together in the view plane by @p dx, @p dy fractions of the view's
/// height at the target's distance (dragging the scene along with the mouse).
Camera pan(const Camera& camera, double dx, double dy);

/// Multiplies the distance to the target by @p factor (> 0; < 1 moves closer), never closer than
/// a millimetre.
Camera zoom(const Camera& camera, double factor);

/// Looks at the target along axis @p axis (0 x, 1 y, 2 z), keeping the distance. The camera sits
/// on the positive side of the axis, looking towards negative; if it is already there it moves to
/// the other side (VoluViz: pressing X twice flips the view by 180 degrees).
Camera alongAxis(const Camera& camera, int axis);

/// Sets near/far so that @p bounds (building coordinates; may be empty) fits between them.
Camera fitClipPlanes(const Camera& camera, const Box3& bounds);

/// Unit vector from the light's azimuth (degrees, counter-clockwise from +X) and elevation
/// (degrees above the horizontal plane).
glm::dvec3 directionFromAngles(double azimuthDegrees, double elevationDegrees);
/// The inverse of directionFromAngles (elevation in [-90, 90], azimuth in (-180, 180]).
void anglesFromDirection(const glm::dvec3& direction, double& azimuthDegrees, double& elevationDegrees);

}  // namespace navigation

}  // namespace bauvox::app
