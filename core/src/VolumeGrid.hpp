#pragma once

// Rules shared by Volume and BrickedVolume, so that a dense and a bricked copy of one grid have
// the same geometry checks, the same index -> local matrix and the same trilinear arithmetic.

#include <algorithm>
#include <array>
#include <cstdint>

#include <glm/common.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "bauvox/core/SizeLimits.hpp"

namespace bauvox::detail {

/// @throws Error unless every component of @p spacing is finite and > 0.
void checkSpacing(const glm::dvec3& spacing);
/// @throws Error unless @p origin is finite.
void checkOrigin(const glm::dvec3& origin);
/// @throws Error if @p direction is singular or not finite.
void checkDirection(const glm::dmat3& direction);
/// @throws Error unless @p m is an invertible affine.
void checkLocalToBuilding(const glm::dmat4& m);
/// Continuous grid index -> local position: columns direction * spacing, then the origin.
glm::dmat4 indexToLocalMatrix(const glm::dvec3& spacing, const glm::dvec3& origin, const glm::dmat3& direction) noexcept;

/// The cell a trilinear sample at continuous index q reads: its lower and upper corner on each
/// axis and the weights of the upper ones.
struct TrilinearCell {
    std::array<std::uint64_t, 3> lower;
    std::array<std::uint64_t, 3> upper;
    glm::dvec3 weight;
};

/// q clamped to [0, dims - 1]; the lower corner floor(q), but the last cell's at the upper face
/// (dims - 2), so a sample on the face is the upper corner with weight 1.
inline TrilinearCell trilinearCell(const Dims3& dims, glm::dvec3 q) noexcept {
    const glm::dvec3 hi(static_cast<double>(dims[0] - 1), static_cast<double>(dims[1] - 1), static_cast<double>(dims[2] - 1));
    q = glm::clamp(q, glm::dvec3(0.0), hi);
    TrilinearCell c{};
    for (int a = 0; a < 3; ++a) {
        const std::uint64_t n = dims[static_cast<std::size_t>(a)];
        const auto s = static_cast<std::size_t>(a);
        c.lower[s] = std::min(static_cast<std::uint64_t>(q[a]), n >= 2 ? n - 2 : 0);
        c.upper[s] = std::min(c.lower[s] + 1, n - 1);
        c.weight[a] = q[a] - static_cast<double>(c.lower[s]);
    }
    return c;
}

/// Interpolates the cell's corner values @p v (index x + 2 y + 4 z: bit set = upper corner).
/// Written as products with every weight, so a NaN corner gives NaN even at weight 0.
inline double interpolateCell(const TrilinearCell& c, const std::array<double, 8>& v) noexcept {
    const glm::dvec3& f = c.weight;
    const double c00 = v[0] * (1 - f[0]) + v[1] * f[0];
    const double c10 = v[2] * (1 - f[0]) + v[3] * f[0];
    const double c01 = v[4] * (1 - f[0]) + v[5] * f[0];
    const double c11 = v[6] * (1 - f[0]) + v[7] * f[0];
    return (c00 * (1 - f[1]) + c10 * f[1]) * (1 - f[2]) + (c01 * (1 - f[1]) + c11 * f[1]) * f[2];
}

}  // namespace bauvox::detail
