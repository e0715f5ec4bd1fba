#include "bauvox/core/Camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace bauvox {

glm::dmat4 Camera::viewMatrix() const { return glm::lookAt(position, target, up); }

glm::dmat4 Camera::projectionMatrix(double aspect) const {
    return glm::perspective(glm::radians(fovYDegrees), aspect, nearPlane, farPlane);
}

Camera Camera::framing(const Box3& box, const glm::dvec3& viewDirection, double fovYDegrees, double aspect) {
    Camera camera;
    camera.fovYDegrees = fovYDegrees;
    const glm::dvec3 centre = box.empty() ? glm::dvec3(0.0) : box.center();
    const double radius = box.empty() ? 1.0 : std::max(0.5 * glm::length(box.size()), 1e-3);
    // The box's bounding sphere fits the narrower of the two half-angles.
    double halfAngle = 0.5 * glm::radians(fovYDegrees);
    if (aspect > 0.0 && aspect < 1.0) halfAngle = std::atan(std::tan(halfAngle) * aspect);
    const double distance = radius / std::sin(halfAngle);
    camera.target = centre;
    camera.position = centre - glm::normalize(viewDirection) * distance;
    camera.up = std::abs(glm::normalize(viewDirection).z) > 0.99 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    camera.nearPlane = std::max(distance - radius, distance * 1e-3);
    camera.farPlane = distance + 2.0 * radius;
    return camera;
}

}  // namespace bauvox
