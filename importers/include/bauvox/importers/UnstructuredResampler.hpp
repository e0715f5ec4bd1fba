#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/Box3.hpp"
#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"
#include "bauvox/importers/UnstructuredMesh.hpp"

namespace bauvox::importers {

/// How a sample inside a cell gets its value.
enum class CellInterpolation {
    /// The value of the cell the sample lies in (what OpenFOAM's `probes` report with
    /// `interpolationScheme cell`); point data is averaged over the cell's points first.
    Cell,
    /// Interpolated from the cell's point values with its shape functions (tetra: barycentric;
    /// hexahedron, wedge, pyramid: isoparametric; polyhedron: the tetrahedra from its point mean
    /// to each face's point mean and edge). Exact for linear point fields. Cell data is averaged
    /// to the points first (each point: the mean of the cells that use it).
    Point,
};

/// "cell", "point".
std::string_view cellInterpolationName(CellInterpolation interpolation) noexcept;
std::optional<CellInterpolation> cellInterpolationFromName(std::string_view name) noexcept;

/// Options of resampleUnstructured.
struct UnstructuredResampleOptions {
    /// The field: `name`, or `name[k]` for component k; a vector named alone gives its magnitude.
    /// Empty: the mesh's first field. A name held by a cell and a point field (as foamToVTK
    /// writes) picks the one of the interpolation's location.
    std::string field;
    /// Only this time step (the volume has one step); nullopt: every step of the mesh.
    std::optional<std::size_t> timeStep;
    /// nullopt: by the field's location (cell field: Cell, point field: Point; a name held by both:
    /// the cell field, the solver's own values).
    std::optional<CellInterpolation> interpolation;
    /// Sample spacing; 0: samplesAlongLongestAxis when set, else half the median cell size,
    /// widened if needed to keep the grid under maxAutoVoxels.
    double spacing = 0.0;
    /// Number of samples along the box's longest axis (>= 2), when spacing is 0.
    std::uint64_t samplesAlongLongestAxis = 0;
    /// The box sampled; nullopt: the mesh's bounds. Samples sit on grid points from box.min on.
    std::optional<Box3> box;
    /// Cap on the voxel count when the spacing is chosen automatically.
    std::uint64_t maxAutoVoxels = std::uint64_t{1} << 24;
    /// Worker threads; 0: all hardware threads.
    unsigned threads = 0;
    /// Called from the calling thread about every 0.1 s; returning false cancels (Cancelled).
    ProgressCallback progress;
};

/// The resampled volume and what it covers.
struct UnstructuredResampleResult {
    /// float32, one step per selected time step, NaN outside the mesh.
    std::shared_ptr<Volume> volume;
    /// The field resampled, as selected (`U`, `U[2]`).
    std::string field;
    /// Where the field's values sit, and the interpolation used.
    FieldLocation location = FieldLocation::Cell;
    CellInterpolation interpolation = CellInterpolation::Cell;
    /// The sample spacing used.
    double spacing = 0.0;
    /// Samples inside some cell (the others are NaN).
    std::uint64_t filledVoxels = 0;
};

/// Resamples one field of @p mesh onto a regular float32 volume (one step per selected time
/// step, with the mesh's times). Each cell's bounding box is rasterised into the samples it
/// covers and each of those is tested against the cell exactly; a sample in no cell is NaN. Where
/// cells touch, the lowest cell id wins, so the result does not depend on the thread count.
/// Multithreaded over slabs of the grid; cancellable.
/// @throws Error for an inconsistent mesh, an unknown field or component, a missing time step or a
///         non-positive spacing; LimitError when the grid or its buffers exceed the memory cap;
///         Cancelled.
UnstructuredResampleResult resampleUnstructured(const UnstructuredMesh& mesh, const UnstructuredResampleOptions& options);

/// resampleUnstructured for a mesh read from @p file, as the readers call it: a problem of the
/// mesh (an inconsistent cell, an unknown field) becomes a FileError naming the file, its message
/// first passed through @p describeProblem when given (Fluent renumbers cells as its files count
/// them); the memory cap, cancelling and errors that already name a file pass unchanged.
UnstructuredResampleResult resampleUnstructuredFile(const std::filesystem::path& file, const UnstructuredMesh& mesh,
                                                    const UnstructuredResampleOptions& options,
                                                    const std::function<std::string(const std::string&)>& describeProblem = {});

/// The field's values at arbitrary @p positions (NaN outside every cell), the same rules as the
/// resampler, at options.timeStep (nullopt: the first step); for checks against a solver's probes. Each position scans every cell's bounding
/// box: meant for a few hundred positions, not a grid.
/// @throws as resampleUnstructured.
std::vector<double> sampleUnstructured(const UnstructuredMesh& mesh, std::span<const glm::dvec3> positions,
                                       const UnstructuredResampleOptions& options);

/// Median of the cells' bounding-box longest edges (over up to 100 000 cells); 0 for no cells.
double medianCellSize(const UnstructuredMesh& mesh);

}  // namespace bauvox::importers
