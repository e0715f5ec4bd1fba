#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::importers {

/// What one grid of a .vdb file holds (from its metadata; the voxels are not read).
struct VdbGridInfo {
    std::string name;
    /// OpenVDB value type ("float", "double", "int32", "int64", "bool", ...).
    std::string valueType;
    std::uint64_t activeVoxelCount = 0;
    /// Inclusive index bounding box of the active voxels: min x, y, z, max x, y, z.
    std::array<std::int64_t, 6> indexBox{};
    glm::dvec3 voxelSize{1.0};
    /// Time step this grid holds in a bauvox time series, or -1.
    int timeStep = -1;
};

/// Lists the grids of a .vdb file (from the file's per-grid statistics; grids written without
/// them are read to count their active voxels). @throws FileError.
std::vector<VdbGridInfo> listVdbGrids(const std::filesystem::path& file);

/// Options for readVdb.
struct VdbReadOptions {
    /// Grid name, or the name `<name>` of a bauvox time series (`<name>.t0000`, ...); empty: the
    /// first grid (with its whole series if it is a step of one).
    std::string grid;
    /// Read only this step of a time series; nullopt: all of them.
    std::optional<std::size_t> timeStep;
    /// Reports progress; returning false cancels with Cancelled.
    ProgressCallback progress;
};

/// Reads grid @p gridName (empty: the first grid) of a .vdb file into a dense Volume.
///
/// bauvox's own files (written by writeVdb) come back bit-exact: scalar type, dims, transforms,
/// name, unit, time steps. For other files the volume spans the grid's active bounding box, inactive
/// voxels take the background value, and the grid transform becomes the index -> local map (the
/// local -> building transform is identity). float, double, int32, int64 (as float64) and bool (as
/// uint8) grids are read. A bauvox time series (grids `<name>.t0000`, `<name>.t0001`, ...) is read
/// as one volume with several time steps when the grid asked for is `<name>`.
///
/// Memory: the volume itself plus at most a 16 MiB slab for type conversion.
/// @throws FileError (missing grid, unsupported value type, non-affine transform, active box over
///         the memory limit, corrupt file); Cancelled.
std::shared_ptr<Volume> readVdb(const std::filesystem::path& file, const VdbReadOptions& options);

/// readVdb with only a grid name.
std::shared_ptr<Volume> readVdb(const std::filesystem::path& file, const std::string& gridName = {},
                                const ProgressCallback& progress = {});

/// Reads one grid (or one time step of a bauvox time series) of a .vdb file into bricks, from the
/// tree's leaf nodes and tiles, without ever allocating its dense box: what a sparse grid costs is
/// its stored bricks (BrickedVolume::storedBytes()), not its active bounding box.
///
/// The bricked volume spans the same box with the same geometry, name and unit as readVdb's, and
/// every voxel has readVdb's value (inactive voxels and the space outside the tree take the
/// background value; bricks it fills, and bricks inside one tile, are stored as uniform entries).
/// float, double, int32, int64 (as float64) and bool (as uint8) grids are read, as by readVdb.
///
/// Memory: the OpenVDB tree while reading, the stored bricks, and one byte per brick of the box.
/// @throws FileError (the same messages as readVdb; a time series without options.timeStep; a page
///         table or stored bricks over the memory limit); Cancelled.
std::shared_ptr<BrickedVolume> readVdbBricked(const std::filesystem::path& file, const VdbReadOptions& options);

/// What readVdb would allocate for the grid (or time series) @p options selects, learnt from the
/// grids' metadata (the tree is read only when the file lacks OpenVDB's per-grid statistics).
struct VdbGridShape {
    /// The box readVdb and readVdbBricked span (bauvox's recorded box, else the active voxels' box).
    Dims3 dims{};
    ScalarType scalarType = ScalarType::Float32;
    /// Active voxels of the first selected grid.
    std::uint64_t activeVoxels = 0;
    /// Grids selected: 1, or a time series' steps.
    std::size_t timeSteps = 1;
};

/// The shape of the volume @p options selects (the same selection and messages as readVdb).
/// @throws FileError (missing grid, unsupported value type, no active voxels, corrupt file).
VdbGridShape vdbGridShape(const std::filesystem::path& file, const VdbReadOptions& options);

/// Writes @p volumes (each with all its time steps) to one .vdb file, atomically. Each volume's
/// name() is its grid name and must be unique and non-empty. @p sourceFile is recorded as metadata.
/// @throws FileError.
void writeVdb(const std::filesystem::path& file, std::span<const Volume* const> volumes,
              const std::string& sourceFile = {}, const ProgressCallback& progress = {});

}  // namespace bauvox::importers
