#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::importers {

/// One point-data array of a VTK file.
struct VtkArrayInfo {
    std::string name;
    /// Sample type as bauvox names it ("float32", "uint8", "int64", "bit").
    std::string type;
    int components = 1;
    /// Where it was declared: "scalars", "vectors", "normals", "tensors", "field", "color_scalars",
    /// "texture_coordinates" (legacy), or "point_data" (XML).
    std::string kind;
};

/// Options for the VTK readers.
struct VtkReadOptions {
    /// The point-data array: its name, or `name[k]` for component k of a multi-component array
    /// (a multi-component array named alone gives its magnitude). Empty: the first SCALARS array
    /// (legacy) / the PointData's active Scalars (XML), else the first array.
    std::string array;
    /// STRUCTURED_GRID and RECTILINEAR_GRID with uneven spacing are resampled onto a regular grid
    /// whose step is the smallest spacing of each axis, but with at most this many times the
    /// original number of cells per axis.
    int maxUpsampling = 4;
    /// Reports progress; returning false cancels with Cancelled.
    ProgressCallback progress;
    /// Curvilinear STRUCTURED_GRIDs and UNSTRUCTURED_GRIDs are read as meshes through VTK and
    /// resampled (readUnstructuredVolume): the sample spacing (0: from the cells) and
    /// "cell"/"point" interpolation (empty: by the array's location).
    double meshSpacing = 0.0;
    std::string meshInterpolation{};
    /// The box those meshes are sampled over (nullopt: their bounds). A regular grid given one is
    /// refused: it is not resampled.
    std::optional<Box3> meshBox{};
};

/// Reads a legacy VTK file (`.vtk`): DATASET STRUCTURED_POINTS, or STRUCTURED_GRID /
/// RECTILINEAR_GRID on axis-aligned grids (resampled to a regular grid when spacing varies);
/// UNSTRUCTURED_GRID and curvilinear STRUCTURED_GRID go to readUnstructuredVolume (cell data too);
/// ASCII or BINARY (big-endian); POINT_DATA arrays from SCALARS, VECTORS, NORMALS, TENSORS,
/// TEXTURE_COORDINATES, COLOR_SCALARS and FIELD.
/// @throws FileError naming the file and what is wrong (a curvilinear grid, a missing array, ...).
std::shared_ptr<Volume> readVtkLegacy(const std::filesystem::path& file, const VtkReadOptions& options = {});

/// Reads a VTK XML ImageData file (`.vti`): DataArrays inline (ascii or base64 binary) or appended
/// (raw or base64), uncompressed or vtkZLibDataCompressor, UInt32 or UInt64 headers, either byte
/// order, one or several Pieces; WholeExtent, Origin, Spacing and Direction give the geometry.
/// @throws FileError.
std::shared_ptr<Volume> readVti(const std::filesystem::path& file, const VtkReadOptions& options = {});

/// The point-data arrays of a legacy `.vtk` or XML `.vti` file. @throws FileError.
std::vector<VtkArrayInfo> listVtkArrays(const std::filesystem::path& file);

}  // namespace bauvox::importers
