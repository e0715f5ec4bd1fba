#pragma once

// The registered volume importers (one per format, each defined beside its reader) and helpers
// they share. Private to the importers library.

#include <filesystem>
#include <string_view>

#include "bauvox/importers/UnstructuredFile.hpp"
#include "bauvox/importers/VolumeImporter.hpp"

namespace bauvox::importers::detail {

const VolumeImporter& vdbImporter();
const VolumeImporter& hdf5Importer();
const VolumeImporter& fluentImporter();
const VolumeImporter& nrrdImporter();
const VolumeImporter& metaImageImporter();
const VolumeImporter& vtkLegacyImporter();
const VolumeImporter& vtiImporter();
const VolumeImporter& rawImporter();
const VolumeImporter& vtuImporter();
const VolumeImporter& vtsImporter();
const VolumeImporter& pvtuImporter();
const VolumeImporter& pvtsImporter();
const VolumeImporter& openFoamImporter();
const VolumeImporter& pvdImporter();
const VolumeImporter& meshSeriesImporter();

/// The registry's common options as the unstructured reader's. @throws FileError for an unknown
/// interpolation name.
UnstructuredVolumeOptions unstructuredVolumeOptions(const std::filesystem::path& file, const VolumeReadOptions& options);

/// The fields (as VTK arrays) and the mesh summary of a mesh file. @throws FileError.
VolumeFileContents unstructuredContents(const std::filesystem::path& file);

/// True if @p file is a legacy VTK file whose DATASET is UNSTRUCTURED_GRID (read as a mesh).
bool isLegacyUnstructuredGrid(const std::filesystem::path& file);

/// For formats that hold one volume of one time step: a selection or a time step other than 0 is
/// an error naming the file. @throws FileError.
void requireSingleVolume(const std::filesystem::path& file, std::string_view format, const VolumeReadOptions& options);

/// True if @p head begins (after optional whitespace and a UTF-8 byte order mark) with @p prefix.
bool startsWithText(std::string_view head, std::string_view prefix) noexcept;

}  // namespace bauvox::importers::detail
