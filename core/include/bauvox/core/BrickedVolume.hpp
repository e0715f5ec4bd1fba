#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "bauvox/core/ScalarType.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox {

/// Edge of a brick in voxels. 32 because: the one-voxel border costs (34/32)^3 = 1.20x the voxels
/// (16: 1.42x; 64 saves only to 1.10x but stores 8x the voxels around a thin surface); it is a
/// multiple of OpenVDB's 8^3 leaves and divides its 128^3 and 4096^3 tiles; and a 4096^3 box
/// needs a page table of 128^3 = 2 Mi entries (8 MiB), where 16^3 bricks would need 64 MiB.
inline constexpr std::uint64_t kBrickSize = 32;
/// Voxels of neighbouring data stored on every side of a brick.
inline constexpr std::uint64_t kBrickBorder = 1;
/// Edge of a stored brick: kBrickSize plus the border on both sides.
inline constexpr std::uint64_t kStoredBrickSize = kBrickSize + 2 * kBrickBorder;
/// Voxels in one stored brick (kStoredBrickSize^3).
inline constexpr std::uint64_t kStoredBrickVoxels = kStoredBrickSize * kStoredBrickSize * kStoredBrickSize;

/// One time step of a volume kept as bricks: only the bricks whose voxels are not all one value
/// are stored; every other brick is one entry of the page table naming its constant value.
///
/// The grid, its scalar types, geometry (spacing, origin, direction, local -> building) and
/// sampling are those of `Volume`: voxel (x, y, z) of the bricked volume is voxel (x, y, z) of the
/// dense one, and sampleIndex/sampleLocal give bit for bit what sampleTrilinear gives for the
/// dense volume.
///
/// Layout (the contract the GPU brick pool copies; docs/design.md, "Bricked volumes"):
/// - brick (bx, by, bz) owns voxels [b * kBrickSize, (b + 1) * kBrickSize) on each axis (fewer in
///   the last brick of an axis); the brick grid is ceil(dims / kBrickSize), x fastest;
/// - a stored brick holds kStoredBrickSize^3 values, x fastest: stored voxel (i, j, k) is volume
///   voxel (bx * kBrickSize - 1 + i, ...), each coordinate clamped to [0, dims - 1] (so a brick at
///   the volume's faces repeats its edge voxels, as GL's clamp-to-edge would);
/// - the page table holds one 32-bit entry per brick: the index of its stored brick, or
///   kUniformBrick | u where u indexes uniformValue(u), the value of every voxel of the brick and of
///   its border (a NaN-only brick is uniform too);
/// - a brick is uniform exactly when its stored voxels (border included) are bit for bit equal, so a
///   trilinear sample whose lower corner lies in the brick reads nothing but that value.
///
/// Memory: storedBytes() (stored bricks, page table, per-brick ranges, uniform values) is what the
/// memory cap counts; every allocation is checked against volumeMemoryLimit() first.
class BrickedVolume {
public:
    /// The page-table flag of a brick that is not stored (its low bits index uniformValue()).
    static constexpr std::uint32_t kUniformBrick = 0x8000'0000u;

    /// A volume of @p dims voxels of @p type whose bricks are all uniform with value 0, ready for
    /// setBrick / setUniformBrick. Allocates only the page table.
    /// @throws LimitError if a dimension is 0, a size overflows, or the page table exceeds the cap.
    BrickedVolume(const Dims3& dims, ScalarType type);

    /// Bricks step @p step of @p volume, keeping its geometry, name and unit; uniform bricks are
    /// not stored. @throws LimitError if the stored bricks exceed the memory cap.
    static BrickedVolume fromVolume(const Volume& volume, std::size_t step = 0);

    /// The dense volume with the same voxels, geometry, name and unit (one time step).
    /// @throws LimitError if the dense volume exceeds the memory cap.
    Volume toVolume() const;

    const Dims3& dims() const noexcept { return dims_; }
    ScalarType scalarType() const noexcept { return type_; }
    /// Bricks along each axis: ceil(dims / kBrickSize).
    const Dims3& brickGrid() const noexcept { return brickGrid_; }
    /// Index of brick (bx, by, bz) in the page table. Precondition: inside brickGrid().
    std::uint64_t brickIndex(std::uint64_t bx, std::uint64_t by, std::uint64_t bz) const noexcept {
        return bx + brickGrid_[0] * (by + brickGrid_[1] * bz);
    }

    /// One entry per brick, x fastest (see the class comment for the encoding).
    std::span<const std::uint32_t> pageTable() const noexcept { return pageTable_; }
    /// True when @p entry names a stored brick.
    static bool isStored(std::uint32_t entry) noexcept { return (entry & kUniformBrick) == 0; }
    /// The constant of uniform-value index @p index (entry & ~kUniformBrick), converted to double.
    double uniformValue(std::uint32_t index) const noexcept;
    /// The scalarSize() raw bytes of uniform-value index @p index (what setUniformBrick takes).
    std::span<const std::byte> uniformValueBytes(std::uint32_t index) const noexcept;
    /// How many distinct uniform values the page table uses.
    std::size_t uniformValueCount() const noexcept { return uniformValues_.size() / scalarSize(type_); }

    /// How many bricks are stored.
    std::size_t storedBrickCount() const noexcept { return storedRanges_.size(); }
    /// Bytes of one stored brick: kStoredBrickVoxels * scalarSize(scalarType()).
    std::size_t storedBrickBytes() const noexcept { return kStoredBrickVoxels * scalarSize(type_); }
    /// The values of stored brick @p index (kStoredBrickVoxels of scalarType(), x fastest).
    std::span<const std::byte> storedBrick(std::uint32_t index) const noexcept;
    /// Finite min/max of stored brick @p index, border included (NaN ignored; invalid when all NaN).
    const ValueRange& storedBrickRange(std::uint32_t index) const noexcept { return storedRanges_[index]; }
    /// Finite min/max over the voxels (border included) of brick (bx, by, bz), stored or uniform:
    /// what a trilinear sample whose lower corner lies in the brick can reach.
    ValueRange brickRange(std::uint64_t bx, std::uint64_t by, std::uint64_t bz) const noexcept;
    /// Finite min/max over every voxel (NaN and infinities ignored; invalid when none is finite): the
    /// same as Volume::valueRange of the dense volume, from the bricks' ranges (the border repeats
    /// voxels of the volume, so it adds none). Cached until a brick is set, as are the line sums
    /// (resolveLayer asks for both on every frame).
    ValueRange valueRange() const noexcept;
    /// Per axis, the largest sum of finite values along one grid line: what Volume::largestLineSums
    /// gives for the dense volume (a uniform brick adds its value times its length to all its lines at
    /// once, so the cost is the stored voxels plus one step per brick).
    std::array<double, 3> largestLineSums() const;
    /// The box [0, dims - 1] of continuous indices in the local frame (as Volume::localBounds).
    Box3 localBounds() const noexcept;
    /// Bytes held: stored bricks, page table, ranges and uniform values. What the memory cap counts.
    std::uint64_t storedBytes() const noexcept;

    /// Sets brick (bx, by, bz) from its kStoredBrickVoxels bordered values (layout as a stored
    /// brick), storing it unless they are all bit for bit equal (then the brick is uniform with that
    /// value). Precondition: the brick is not stored yet. Returns true when stored.
    /// @throws LimitError if storing it would exceed the memory cap.
    bool setBrick(std::uint64_t bx, std::uint64_t by, std::uint64_t bz, std::span<const std::byte> bordered);
    /// Makes brick (bx, by, bz) uniform with the value whose scalarSize() bytes are @p value.
    /// Precondition: the brick is not stored.
    void setUniformBrick(std::uint64_t bx, std::uint64_t by, std::uint64_t bz, std::span<const std::byte> value);

    /// The value of voxel (x, y, z), converted to double. Precondition: inside dims.
    double valueAt(std::uint64_t x, std::uint64_t y, std::uint64_t z) const noexcept;
    /// Trilinear at continuous index @p q, exactly as sampleTrilinear(const Volume&, ...).
    double sampleIndex(const glm::dvec3& q) const noexcept;
    /// Trilinear at local position @p p, exactly as sampleLocal(const Volume&, ...).
    double sampleLocal(const glm::dvec3& p) const noexcept;

    /// Distance between samples along each local axis. @throws Error unless finite and > 0.
    const glm::dvec3& spacing() const noexcept { return spacing_; }
    void setSpacing(const glm::dvec3& spacing);
    /// Local position of voxel (0, 0, 0). @throws Error unless finite.
    const glm::dvec3& origin() const noexcept { return origin_; }
    void setOrigin(const glm::dvec3& origin);
    /// Local directions of the i, j, k axes. @throws Error if singular or not finite.
    const glm::dmat3& direction() const noexcept { return direction_; }
    void setDirection(const glm::dmat3& direction);
    /// Places the local frame in building coordinates. @throws Error unless an invertible affine.
    const glm::dmat4& localToBuilding() const noexcept { return localToBuilding_; }
    void setLocalToBuilding(const glm::dmat4& m);
    /// Continuous grid index -> local position (the same matrix as Volume::indexToLocal).
    glm::dmat4 indexToLocal() const noexcept;
    const std::string& name() const noexcept { return name_; }
    void setName(std::string name) { name_ = std::move(name); }
    const std::string& unit() const noexcept { return unit_; }
    void setUnit(std::string unit) { unit_ = std::move(unit); }

private:
    /// Index of the uniform value with bytes @p value, added if new.
    std::uint32_t uniformIndex(std::span<const std::byte> value);
    /// Address of stored brick @p index's first byte.
    std::byte* brickData(std::uint32_t index) noexcept;
    const std::byte* brickData(std::uint32_t index) const noexcept;
    /// A short description for LimitError messages ("bricked volume 40 x 40 x 40 of float32").
    std::string describe() const;

    Dims3 dims_;
    ScalarType type_;
    Dims3 brickGrid_;
    std::vector<std::uint32_t> pageTable_;
    /// Stored bricks in chunks of kBricksPerChunk, so growing never copies (or doubles) the bricks.
    std::vector<std::unique_ptr<std::byte[]>> chunks_;
    std::vector<ValueRange> storedRanges_;
    /// The uniform values' raw bytes (scalarSize each), and their index by bit pattern.
    std::vector<std::byte> uniformValues_;
    std::unordered_map<std::uint64_t, std::uint32_t> uniformLookup_;
    glm::dvec3 spacing_{1.0};
    glm::dvec3 origin_{0.0};
    glm::dmat3 direction_{1.0};
    glm::dmat4 localToBuilding_{1.0};
    std::string name_;
    std::string unit_;
    StepRangeCache rangeCache_;
};

/// Trilinear value of step @p step of @p volume at continuous index @p q: q is clamped to
/// [0, dims - 1], the cell's lower corner is floor(q) (the last cell's at the upper face), and a
/// NaN corner makes the result NaN (even with weight 0, as the GPU's filtering does). The
/// reference that BrickedVolume::sampleIndex matches.
double sampleTrilinear(const Volume& volume, const glm::dvec3& q, std::size_t step = 0) noexcept;

/// sampleTrilinear at local position @p p (through the inverse of volume.indexToLocal()).
double sampleLocal(const Volume& volume, const glm::dvec3& p, std::size_t step = 0) noexcept;

}  // namespace bauvox
