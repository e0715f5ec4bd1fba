#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::render {

/// The gradient of one time step of @p volume in index space: central differences of the value
/// normalised by the volume's value range ((v - min) / (max - min)), one-sided at the borders and
/// next to NaN voxels, zero at NaN voxels. One vector per voxel, x fastest. Both renderers shade
/// the lit modes with it (the GPU keeps it as a half-float texture).
std::vector<glm::vec3> computeGradient(const Volume& volume, std::size_t step);

/// A gradient laid out as BrickedVolume lays out values: per brick of kBrickSize^3 voxels, the
/// kStoredBrickSize^3 gradients of its bordered voxels (coordinates clamped into the grid, x
/// fastest), kept only where they are not all equal; a brick whose bordered gradients are all
/// equal keeps that one vector. What the GPU's gradient pool holds (VolumeTextureCache).
struct BrickedGradient {
    /// Voxels of the grid and bricks per axis (ceil(dims / kBrickSize)).
    Dims3 dims{0, 0, 0}, grid{0, 0, 0};
    /// Per brick (x fastest): its index in `bricks`, or -1 when its gradients are all `uniform[b]`.
    std::vector<std::int32_t> stored;
    /// Per brick: its one gradient when not stored (zero for stored bricks).
    std::vector<glm::vec3> uniform;
    /// The stored bricks, kStoredBrickVoxels gradients each, in brick order.
    std::vector<std::vector<glm::vec3>> bricks;

    /// Bytes held: the stored bricks and the per-brick tables.
    std::uint64_t bytes() const noexcept;
    /// Trilinear interpolation at continuous index @p q, as the renderers sample a dense gradient
    /// (q clamped to [0, dims - 1], lower corner min(floor(q), dims - 2), the same products).
    glm::vec3 sampleIndex(glm::vec3 q) const noexcept;
};

/// Bricks @p gradient (computeGradient of @p volume, one vector per voxel). @throws Error when
/// its size is not the volume's.
BrickedGradient brickGradient(const Volume& volume, const std::vector<glm::vec3>& gradient);

/// The gradient of @p bricks computed from the bricks alone, never densified: equal, value for
/// value, to brickGradient(dense, computeGradient(dense, 0)) of the equivalent dense volume (the
/// same formula and value range). A uniform brick whose 26 neighbours are the same uniform brick
/// has a zero gradient without being computed; every other brick gathers its 36^3 neighbourhood
/// from the page table. Multithreaded over bricks. @throws LimitError when the stored gradient
/// bricks would exceed the memory cap (checkAllocation).
BrickedGradient computeBrickedGradient(const BrickedVolume& bricks);

}  // namespace bauvox::render
