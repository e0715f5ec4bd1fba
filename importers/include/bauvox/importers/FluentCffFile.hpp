#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"
#include "bauvox/importers/VtkFile.hpp"

namespace bauvox::importers {

/// Options for readFluentCff.
struct FluentReadOptions {
    /// The cell field (`SV_T`), or `SV_BF_V[k]` for one component of a multi-component field (a
    /// multi-component field named alone gives its magnitude). Empty: `SV_T` if present, else the
    /// first single-component field.
    std::string field;
    /// Sample spacing of the raster in the case's units (metres); 0: automatic, about 16 samples
    /// per average cell.
    double spacing = 0.0;
    /// Reports progress; returning false cancels with Cancelled.
    ProgressCallback progress;
};

/// True if @p file is an ANSYS Fluent CFF (HDF5) case or data file: /settings/Origin names
/// ANSYS_FLUENT. Never throws (false for unreadable files).
bool isFluentCff(const std::filesystem::path& file) noexcept;

/// Reads a cell field of a 2-D Fluent CFF case (`.cas.h5`, the mesh) and its data file (`.dat.h5`,
/// the results): either may be given, the other is found beside it (the data file's
/// `/settings/Case File`, else the name with `.dat.h5` <-> `.cas.h5`). The unstructured cells are
/// rasterised onto a regular grid over the mesh's bounding box: each sample takes the value of
/// the cell containing it; samples outside every cell are NaN ("no data"). The 2-D result is a
/// slab of two identical layers one sample apart (z = 0 and z = spacing) so that it renders.
/// @throws FileError (3-D cases, a missing partner file, a missing field, inconsistent mesh
///         ids, too large); Cancelled.
std::shared_ptr<Volume> readFluentCff(const std::filesystem::path& file, const FluentReadOptions& options = {});

/// The cell fields of a Fluent CFF data file (or of the data file beside a case), as arrays of
/// kind "cell_data". @throws FileError.
std::vector<VtkArrayInfo> listFluentFields(const std::filesystem::path& file);

}  // namespace bauvox::importers
