#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/Box3.hpp"
#include "bauvox/core/Camera.hpp"
#include "bauvox/core/Scene.hpp"

namespace bauvox::app {

/// The clip plane handling of VoluViz's render window (Shift + mouse, Shift + X/Y/Z), as pure
/// functions of the plane, the camera and the scene's bounds.
namespace clip_tools {

/// A plane through the centre of @p bounds whose removed side faces the camera: a cutaway of the
/// half nearer the viewer. It cuts the model and no layer.
ClipPlane facingCamera(const Box3& bounds, const Camera& camera);

/// Turns the plane's normal: @p yawRadians about the vertical, @p pitchRadians about the camera's
/// horizontal axis; the plane keeps passing through the point of it nearest the bounds' centre.
ClipPlane turn(const ClipPlane& plane, double yawRadians, double pitchRadians, const Camera& camera, const Box3& bounds);

/// Moves the plane by @p distance metres along its (unit) normal.
ClipPlane slide(const ClipPlane& plane, double distance);

/// Points the normal along +axis (0 x, 1 y, 2 z); if it already does, along -axis (pressing twice
/// flips which side is removed). The plane keeps passing through its point.
ClipPlane alignWithAxis(const ClipPlane& plane, int axis);

/// The signed distance of the plane from the origin along its unit normal, and the range of that
/// distance over which the plane crosses @p bounds.
double offset(const ClipPlane& plane);
std::pair<double, double> offsetRange(const glm::dvec3& normal, const Box3& bounds);
/// The plane with unit normal @p normal at signed distance @p offset from the origin.
ClipPlane withOffset(const ClipPlane& plane, const glm::dvec3& normal, double offset);

/// Where the plane cuts the box @p bounds: the corners of that polygon in order around it (empty
/// when the plane misses the box). For drawing the plane in the view.
std::vector<glm::dvec3> sectionPolygon(const ClipPlane& plane, const Box3& bounds);

}  // namespace clip_tools

}  // namespace bauvox::app
