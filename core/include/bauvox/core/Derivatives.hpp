#pragma once

#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace bauvox {

// The derivative operators of derived layers, grad(a) and laplacian(a) (docs/scene-format.md,
// "Derived layers"), on a layer's own grid: finite differences along its grid axes with a step of
// one voxel (so each axis' step is that axis' voxel size in building metres), turned into building
// space with the grid's placement. The CPU renderers take them from here (T = float in the reference
// renderer, double on the grid); operandGradient and operandLaplacian in shaders/raycast/layers.glsl
// are their GLSL mirror, line by line.
//
// `sample(q)` is the layer's trilinear value at continuous grid index q (samples at integer indices),
// `dims` its grid size, `toBuilding` the matrix that turns an index-space gradient into a building
// one (transpose of the building -> index linear part; LayerSetup::normalMatrix). q lies in the box
// [0, dims - 1]; callers test that first (outside, the operand is no data).

/// |grad a| at q, data units per metre: central differences (q - e, q + e) along each grid axis,
/// one-sided within one voxel of a box face (the stencil clamped into the box, divided by the
/// distance it spans), so a linear field's gradient is exact everywhere in the box. An axis with a
/// single sample contributes 0. NaN if any sample is NaN.
template <class T, class Sample>
T gradientMagnitudeAt(Sample&& sample, glm::vec<3, T> q, const glm::vec<3, T>& dims, const glm::mat<3, 3, T>& toBuilding) {
    q = glm::clamp(q, glm::vec<3, T>(0), dims - T(1));
    glm::vec<3, T> g(0);
    for (int a = 0; a < 3; ++a) {
        if (dims[a] < T(2)) continue;
        glm::vec<3, T> lo = q, hi = q;
        lo[a] = glm::max(q[a] - T(1), T(0));
        hi[a] = glm::min(q[a] + T(1), dims[a] - T(1));
        const T upper = sample(hi), lower = sample(lo);
        if (std::isnan(upper) || std::isnan(lower)) return std::numeric_limits<T>::quiet_NaN();
        g[a] = (upper - lower) / (hi[a] - lo[a]);
    }
    return glm::length(toBuilding * g);
}

/// The Laplacian of a at q, data units per m^2: the sum over grid axes a, b of M_ab d2a/dq_a dq_b
/// with M = toBuilding^T toBuilding (the building metric of the grid axes), second differences one
/// voxel wide (mixed ones only where M_ab is not 0, i.e. for axes that are not perpendicular in the
/// building). The stencil's centre is q clamped to [1, dims - 2], so it stays in the box: within one
/// voxel of a face the value is that of the nearest full stencil. Exact for a quadratic field under
/// trilinear interpolation. An axis with fewer than 3 samples contributes 0. NaN if any sample is.
template <class T, class Sample>
T laplacianAt(Sample&& sample, glm::vec<3, T> q, const glm::vec<3, T>& dims, const glm::mat<3, 3, T>& toBuilding) {
    bool wide[3];
    for (int a = 0; a < 3; ++a) {
        wide[a] = dims[a] >= T(3);
        q[a] = wide[a] ? glm::clamp(q[a], T(1), dims[a] - T(2)) : glm::clamp(q[a], T(0), glm::max(dims[a] - T(1), T(0)));
    }
    const T centre = sample(q);
    T sum = centre - centre;  // NaN if the centre is
    for (int a = 0; a < 3; ++a) {
        if (!wide[a]) continue;
        glm::vec<3, T> e(0);
        e[a] = T(1);
        const T second = sample(q + e) - T(2) * centre + sample(q - e);
        sum += glm::dot(toBuilding[a], toBuilding[a]) * second;
        for (int b = a + 1; b < 3; ++b) {
            const T metric = glm::dot(toBuilding[a], toBuilding[b]);
            if (!wide[b] || metric == T(0)) continue;
            glm::vec<3, T> f(0);
            f[b] = T(1);
            const T mixed = (sample(q + e + f) - sample(q + e - f) - sample(q - e + f) + sample(q - e - f)) * T(0.25);
            sum += T(2) * metric * mixed;
        }
    }
    return std::isnan(sum) ? std::numeric_limits<T>::quiet_NaN() : sum;
}

}  // namespace bauvox
