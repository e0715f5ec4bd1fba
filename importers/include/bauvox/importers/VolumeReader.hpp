#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::importers {

/// Options common to every volume reader.
struct VolumeReadOptions {
    /// Grid (VDB), dataset (HDF5) or array (VTK) to read; empty: the file's first.
    std::string grid;
    ProgressCallback progress;
};

/// Reads a volume file of any supported format, recognised by its magic bytes first and its
/// extension second. @throws FileError naming the file and what is wrong with it.
std::shared_ptr<Volume> readVolume(const std::filesystem::path& file, const VolumeReadOptions& options = {});

}  // namespace bauvox::importers
