#include "viewer/CameraNavigator.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <glm/gtc/constants.hpp>

namespace bauvox::app::navigation {

namespace {

constexpr glm::dvec3 kVertical{0.0, 0.0, 1.0};

}  // namespace

Camera orbit(const Camera& camera, double yawRadians, double pitchRadians) {
    // Spherical coordinates of the camera about the target: azimuth phi, angle to the vertical polar.
    const glm::dvec3 offset = camera.position - camera.target;
    const double distance = glm::length(offset);
    const double polar = std::acos(std::clamp(offset.z / distance, -1.0, 1.0));
    double phi = std::atan2(offset.y, offset.x);
    if (std::hypot(offset.x, offset.y) < 1e-9 * distance) {
        // Straight above (below) the target the azimuth is where the screen's "down" ("up") points.
        const double sign = offset.z > 0.0 ? -1.0 : 1.0;
        phi = std::atan2(sign * camera.up.y, sign * camera.up.x);
    }
    const double limit = glm::radians(1.0);
    // Positive pitch (dragging down) raises the camera: its angle to the vertical shrinks.
    const double nextPolar = std::clamp(polar - pitchRadians, limit, glm::pi<double>() - limit);
    const double nextPhi = phi + yawRadians;
    Camera out = camera;
    out.position = camera.target + distance * glm::dvec3(std::sin(nextPolar) * std::cos(nextPhi),
                                                         std::sin(nextPolar) * std::sin(nextPhi), std::cos(nextPolar));
    out.up = kVertical;
    return out;
}

Camera pan(const Camera& camera, double dx, double dy) {
    Camera out = camera;
    const glm::dvec3 offset = camera.position - camera.target;
    const double distance = glm::length(offset);
    const glm::dvec3 forward = -offset / distance;
    const glm::dvec3 right = glm::normalize(glm::cross(forward, camera.up));
    const glm::dvec3 up = glm::cross(right, forward);
    const double viewHeight = 2.0 * distance * std::tan(0.5 * glm::radians(camera.fovYDegrees));
    const glm::dvec3 shift = (-dx * right + dy * up) * viewHeight;
    out.position += shift;
    out.target += shift;
    return out;
}

Camera zoom(const Camera& camera, double factor) {
    Camera out = camera;
    const glm::dvec3 offset = camera.position - camera.target;
    const double distance = glm::length(offset);
    const double next = std::max(distance * factor, 1e-3);
    out.position = camera.target + offset * (next / distance);
    return out;
}

Camera alongAxis(const Camera& camera, int axis) {
    Camera out = camera;
    const double distance = glm::length(camera.position - camera.target);
    glm::dvec3 direction(0.0);
    direction[axis] = 1.0;
    // Already looking along this axis from the positive side: go to the other side.
    const glm::dvec3 current = glm::normalize(camera.position - camera.target);
    if (glm::dot(current, direction) > 0.999) direction = -direction;
    out.position = camera.target + direction * distance;
    out.up = axis == 2 ? glm::dvec3(0.0, 1.0, 0.0) : kVertical;
    return out;
}

Camera fitClipPlanes(const Camera& camera, const Box3& bounds) {
    Camera out = camera;
    const double radius = bounds.empty() ? 1.0 : std::max(0.5 * glm::length(bounds.size()), 1e-3);
    const glm::dvec3 centre = bounds.empty() ? camera.target : bounds.center();
    const double distance = glm::length(camera.position - centre);
    out.farPlane = distance + 2.0 * radius;
    // Close to (or inside) the model the near plane must come close; D32F depth keeps the
    // precision at this ratio.
    out.nearPlane = std::clamp(distance - radius, out.farPlane * 1e-5, std::max(out.farPlane * 1e-5, 0.05));
    return out;
}

glm::dvec3 directionFromAngles(double azimuthDegrees, double elevationDegrees) {
    const double a = glm::radians(azimuthDegrees), e = glm::radians(elevationDegrees);
    return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
}

void anglesFromDirection(const glm::dvec3& direction, double& azimuthDegrees, double& elevationDegrees) {
    const glm::dvec3 d = glm::length(direction) > 0.0 ? glm::normalize(direction) : kVertical;
    elevationDegrees = glm::degrees(std::asin(std::clamp(d.z, -1.0, 1.0)));
    azimuthDegrees = (std::abs(d.x) < 1e-12 && std::abs(d.y) < 1e-12) ? 0.0 : glm::degrees(std::atan2(d.y, d.x));
}

}  // namespace bauvox::app::navigation
