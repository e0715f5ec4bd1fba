#pragma once

#include <filesystem>
#include <memory>

#include "bauvox/core/Volume.hpp"
#include "bauvox/importers/VolumeImporter.hpp"

namespace bauvox::importers {

/// Reads a volume file of any supported format (OpenVDB, HDF5, NRRD, MetaImage, VTK legacy and
/// XML ImageData, raw + JSON sidecar), recognised by its magic bytes first and its extension
/// second. @throws FileError naming the file and what is wrong with it; Cancelled.
std::shared_ptr<Volume> readVolume(const std::filesystem::path& file, const VolumeReadOptions& options = {});

}  // namespace bauvox::importers
