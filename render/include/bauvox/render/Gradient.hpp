#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/Volume.hpp"

namespace bauvox::render {

/// The gradient of one time step of @p volume in index space: central differences of the value
/// normalised by the volume's value range ((v - min) / (max - min)), one-sided at the borders and
/// next to NaN voxels, zero at NaN voxels. One vector per voxel, x fastest. Both renderers shade
/// the lit modes with it (the GPU keeps it as a half-float texture).
std::vector<glm::vec3> computeGradient(const Volume& volume, std::size_t step);

}  // namespace bauvox::render
