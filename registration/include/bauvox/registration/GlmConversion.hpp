#pragma once

#include <Eigen/Core>
#include <glm/mat4x4.hpp>

namespace bauvox::registration {

/// The same 4x4 matrix in GLM's column-major type (what core's Volume and Scene hold).
inline glm::dmat4 toGlm(const Eigen::Matrix4d& m) noexcept {
    glm::dmat4 out;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) out[c][r] = m(r, c);
    }
    return out;
}

/// The same 4x4 matrix as an Eigen matrix.
inline Eigen::Matrix4d toEigen(const glm::dmat4& m) noexcept {
    Eigen::Matrix4d out;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) out(r, c) = m[c][r];
    }
    return out;
}

}  // namespace bauvox::registration
