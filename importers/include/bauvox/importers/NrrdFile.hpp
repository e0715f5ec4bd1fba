#pragma once

#include <filesystem>
#include <memory>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::importers {

/// Options for readNrrd.
struct NrrdReadOptions {
    /// Reports progress; returning false cancels with Cancelled.
    ProgressCallback progress;
};

/// Reads a NRRD volume (Teem's "nearly raw raster data"): an attached `.nrrd` or a detached
/// `.nhdr` header with its data in one file, a `data file: LIST`, or a numbered series
/// (`data file: quarter.%d 1 93 1 [subdim]`). Encodings raw, gzip and ascii; either byte order;
/// 1-D to 3-D (a 4-D file whose first axis has size 1 too); geometry from `space directions` +
/// `space origin`, else `spacings` (+ `axis mins`). `byte skip` (also -1), `line skip`.
/// @throws FileError naming the header or data file and what is wrong; Cancelled.
std::shared_ptr<Volume> readNrrd(const std::filesystem::path& file, const NrrdReadOptions& options = {});

}  // namespace bauvox::importers
