#include "bauvox/registration/Location.hpp"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "bauvox/core/Error.hpp"

namespace bauvox::registration {

namespace {
bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

glm::dmat4 locationMatrix(const Location& l) {
    if (!finite(l.translation) || !finite(l.rotationDegrees) || !finite(l.pivot) || !std::isfinite(l.scale)) {
        throw Error("location: every value must be a finite number");
    }
    if (!(l.scale > 0.0)) throw Error("location: the scale must be positive");
    const glm::dvec3 radians = glm::radians(l.rotationDegrees);
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), l.translation + l.pivot);
    m = glm::rotate(m, radians.z, glm::dvec3(0, 0, 1));
    m = glm::rotate(m, radians.y, glm::dvec3(0, 1, 0));
    m = glm::rotate(m, radians.x, glm::dvec3(1, 0, 0));
    m = glm::scale(m, glm::dvec3(l.scale));
    return glm::translate(m, -l.pivot);
}

glm::dmat4 composeLocation(const Location& location, const glm::dmat4& estimated) {
    return locationMatrix(location) * estimated;
}

}  // namespace bauvox::registration
