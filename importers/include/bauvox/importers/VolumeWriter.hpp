#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::importers {

/// True if @p file's extension names a format writeVolumes writes (.vdb, .h5, .hdf5).
bool isWritableVolumeFile(const std::filesystem::path& file);

/// @p name made storable as a volume name in bauvox's files: '/' (a group separator in both
/// formats) becomes '_'; an empty name becomes @p input's stem.
std::string storableVolumeName(std::string name, const std::filesystem::path& input);

/// Writes @p volumes to @p file in the format its extension names: bauvox's OpenVDB file (.vdb,
/// writeVdb) or HDF5 file (.h5 / .hdf5, writeHdf5), atomically. @p sourceFile is recorded.
/// @throws FileError (unknown extension, unwritable folder, bad volume names); Cancelled.
void writeVolumes(const std::filesystem::path& file, std::span<const Volume* const> volumes,
                  const std::string& sourceFile = {}, const ProgressCallback& progress = {});

}  // namespace bauvox::importers
