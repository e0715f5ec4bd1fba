#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bauvox/core/Box3.hpp"
#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"
#include "bauvox/importers/UnstructuredResampler.hpp"
#include "bauvox/importers/VolumeImporter.hpp"
#include "bauvox/importers/VtkFile.hpp"

namespace bauvox::importers {

/// Options for readFluentCff.
struct FluentReadOptions {
    /// The cell field (`SV_T`), or `SV_BF_V[k]` for one component of a multi-component field (a
    /// multi-component field named alone gives its magnitude). Empty: `SV_T` if present, else the
    /// first single-component field.
    std::string field;
    /// Sample spacing of the raster in the case's units (metres); 0: automatic (2-D: about 16
    /// samples per average cell; 3-D: the unstructured resampler's choice, half the median cell).
    double spacing = 0.0;
    /// Reports progress; returning false cancels with Cancelled.
    ProgressCallback progress;
    /// 3-D cases: cell (the default: the value of the cell a sample lies in) or point (the cell
    /// values averaged to the nodes, then interpolated inside each cell). 2-D cases: cell only.
    std::optional<CellInterpolation> interpolation{};
    /// 3-D cases: the box sampled, in the case's coordinates; nullopt: the mesh's bounds (of the
    /// zones read).
    std::optional<Box3> box{};
    /// Only this step of the case's data files in flow-time order; nullopt: every one.
    std::optional<std::size_t> timeStep{};
    /// Only the cells of these cell zones (by name; samples elsewhere NaN); empty: every cell.
    std::vector<std::string> zones{};
};

/// True if @p file is an ANSYS Fluent CFF (HDF5) case or data file: /settings/Origin names
/// ANSYS_FLUENT. Never throws (false for unreadable files).
bool isFluentCff(const std::filesystem::path& file) noexcept;

/// Reads a cell field of a 2-D or 3-D Fluent CFF case (`.cas.h5`, the mesh) and its data files
/// (`.dat.h5`, the results): either may be given, the others are found beside it (the data file's
/// `/settings/Case File`, else the name with `.dat.h5` <-> `.cas.h5`). Every data file of the case
/// in its folder (its `/settings/Case File` names the case, or, when the case it names is not there,
/// it is named `<stem>.dat.h5` or `<stem>-<digits>.dat.h5`) is one time step, ordered by the flow
/// time of its `/settings/Data Variables`.
/// 2-D: the cells are rasterised onto a regular grid over the mesh's bounding box, each sample
/// taking the value of the cell containing it; the result is a slab of two identical layers one
/// sample apart (z = 0 and z = spacing) so that it renders.
/// 3-D: every cell is built from its faces (c0/c1) into an UnstructuredMesh (tetrahedra,
/// hexahedra, wedges and pyramids as those shapes, polyhedra as polyhedra) and resampled with
/// resampleUnstructured.
/// Samples outside every cell are NaN ("no data").
/// @throws FileError (a missing partner file, a missing field, inconsistent mesh ids, hanging
///         nodes or non-conformal interfaces in 3-D, too large, an unknown zone, data files of a
///         series without or with equal flow times or of another mesh); Cancelled.
std::shared_ptr<Volume> readFluentCff(const std::filesystem::path& file, const FluentReadOptions& options = {});

/// The cell fields of a Fluent CFF data file (or of the data file beside a case), as arrays of
/// kind "cell_data". @throws FileError.
std::vector<VtkArrayInfo> listFluentFields(const std::filesystem::path& file);

/// The cell zones of a Fluent case (either file): /meshes/1/cells/zoneTopology, or one zone `all`
/// of every cell when the case has none. A case file needs no data file for this.
/// @throws FileError.
std::vector<CellZoneInfo> listFluentZones(const std::filesystem::path& file);

/// The mesh of a 3-D Fluent case (either file of the pair) with every cell field of its data file
/// (phase-1) at each of its data files' flow times, in bauvox's unstructured model: what
/// readFluentCff resamples.
/// @throws FileError (also for a 2-D case: it has no 3-D cells); Cancelled.
UnstructuredMesh readFluentMesh(const std::filesystem::path& file, const ProgressCallback& progress = {});

}  // namespace bauvox::importers
