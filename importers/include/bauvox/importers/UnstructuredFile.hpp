#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"
#include "bauvox/importers/UnstructuredMesh.hpp"
#include "bauvox/importers/UnstructuredResampler.hpp"

namespace bauvox::importers {

/// Options of readUnstructuredMesh.
struct UnstructuredReadOptions {
    /// Only this time step (OpenFOAM: index into the sorted time directories); nullopt: every step.
    std::optional<std::size_t> timeStep;
    /// Reports progress ("reading"); returning false cancels (Cancelled).
    ProgressCallback progress;
};

/// Reads a simulation result on an unstructured or curvilinear mesh through VTK's readers:
/// legacy `.vtk` UNSTRUCTURED_GRID / STRUCTURED_GRID, XML `.vtu`, `.vts`, `.pvtu`, `.pvts`, and
/// OpenFOAM cases (the case directory, its `system/controlDict`, or a `.foam` file in it; every
/// time directory a step, the internal mesh's volScalarFields and volVectorFields as cell fields).
/// Linear cells are kept (voxels as hexahedra, quadratic cells by their corners); 0-, 1- and 2-D
/// cells are skipped and counted.
/// @throws FileError naming the file and what is wrong (including what VTK reported); Cancelled.
UnstructuredMesh readUnstructuredMesh(const std::filesystem::path& file, const UnstructuredReadOptions& options = {});

/// Options of readUnstructuredVolume: the resampler's, with the file's time steps.
struct UnstructuredVolumeOptions {
    /// `name` or `name[k]`; empty: the file's first field (cell fields before point fields).
    std::string field;
    std::optional<std::size_t> timeStep;
    /// nullopt: by the field's location (cell data: cell, point data: point).
    std::optional<CellInterpolation> interpolation;
    /// 0: samplesAlongLongestAxis, else half the median cell size.
    double spacing = 0.0;
    std::uint64_t samplesAlongLongestAxis = 0;
    /// The box sampled, in the file's coordinates; nullopt: the mesh's bounds.
    std::optional<Box3> box{};
    ProgressCallback progress;
};

/// readUnstructuredMesh then resampleUnstructured (reading: the first 40% of the progress).
/// @throws FileError naming the file; Cancelled.
std::shared_ptr<Volume> readUnstructuredVolume(const std::filesystem::path& file, const UnstructuredVolumeOptions& options = {});

/// True if @p path is an OpenFOAM case: a directory with `system/controlDict`, that file itself,
/// or a `.foam` / `.openfoam` file beside `system/`.
bool isOpenFoamCase(const std::filesystem::path& path) noexcept;

}  // namespace bauvox::importers
