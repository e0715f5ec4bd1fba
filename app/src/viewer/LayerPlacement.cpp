#include "viewer/LayerPlacement.hpp"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace bauvox::app {

namespace {

glm::dmat3 rotation(const glm::dvec3& degrees) {
    const glm::dmat4 rx = glm::rotate(glm::dmat4(1.0), glm::radians(degrees.x), glm::dvec3(1, 0, 0));
    const glm::dmat4 ry = glm::rotate(glm::dmat4(1.0), glm::radians(degrees.y), glm::dvec3(0, 1, 0));
    const glm::dmat4 rz = glm::rotate(glm::dmat4(1.0), glm::radians(degrees.z), glm::dvec3(0, 0, 1));
    return glm::dmat3(rz * ry * rx);
}

}  // namespace

glm::dmat4 composePlacement(const Placement& placement, const glm::dvec3& pivot) {
    glm::dmat3 linear = rotation(placement.rotationDegrees);
    for (int c = 0; c < 3; ++c) linear[c] *= placement.scale[c];
    glm::dmat4 m(linear);
    // translation = t + p - L p
    const glm::dvec3 t = placement.translation + pivot - linear * pivot;
    m[3] = glm::dvec4(t, 1.0);
    return m;
}

std::optional<Placement> decomposePlacement(const glm::dmat4& transform, const glm::dvec3& pivot) {
    constexpr double eps = 1e-9;
    if (std::abs(transform[0][3]) > eps || std::abs(transform[1][3]) > eps || std::abs(transform[2][3]) > eps ||
        std::abs(transform[3][3] - 1.0) > eps) {
        return std::nullopt;
    }
    const glm::dmat3 linear(transform);
    Placement out;
    glm::dmat3 r;
    for (int c = 0; c < 3; ++c) {
        out.scale[c] = glm::length(linear[c]);
        if (!(out.scale[c] > 1e-12)) return std::nullopt;
        r[c] = linear[c] / out.scale[c];
    }
    // A rotation: orthonormal columns and no mirror.
    const glm::dmat3 shouldBeIdentity = glm::transpose(r) * r;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            if (std::abs(shouldBeIdentity[i][j] - (i == j ? 1.0 : 0.0)) > 1e-6) return std::nullopt;
        }
    }
    if (glm::determinant(r) < 0.0) return std::nullopt;
    // R = Rz Ry Rx; element (row, col) is r[col][row].
    const double sy = -r[0][2];
    if (std::abs(sy) < 1.0 - 1e-9) {
        out.rotationDegrees = {glm::degrees(std::atan2(r[1][2], r[2][2])), glm::degrees(std::asin(sy)),
                               glm::degrees(std::atan2(r[0][1], r[0][0]))};
    } else {
        // Gimbal lock (Y at +-90 degrees): only X +- Z is defined; put it all in Z.
        out.rotationDegrees = {0.0, sy > 0 ? 90.0 : -90.0, glm::degrees(std::atan2(-r[1][0], r[1][1]))};
    }
    out.translation = glm::dvec3(transform[3]) - pivot + linear * pivot;
    return out;
}

}  // namespace bauvox::app
