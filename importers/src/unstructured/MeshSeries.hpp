#pragma once

// Time series of mesh files: ParaView's data collections (.pvd) and VTK's file series
// (`foo.vtu.series`, JSON). The index files are parsed here (no VTK: they are small text files);
// each entry is a mesh file read by readUnstructuredMesh, the steps merged into one mesh.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bauvox/importers/UnstructuredFile.hpp"
#include "bauvox/importers/UnstructuredMesh.hpp"

namespace bauvox::importers::detail {

/// Which index format a series file is written in.
enum class MeshSeriesFormat { ParaViewCollection, FileSeriesJson };

/// The most entries (time steps times parts) a series may list, and parts one time may have: far
/// beyond real series, small enough that a hostile index cannot make bauvox open millions of files.
inline constexpr std::size_t kMaxSeriesEntries = 100000;
inline constexpr std::size_t kMaxSeriesPartsPerTime = 4096;

/// One time of a series: its time and the files of its parts, in part order.
struct MeshSeriesStep {
    double time = 0.0;
    std::vector<std::filesystem::path> parts;
};

/// True if @p head (a file's first bytes) is a .pvd collection (`<VTKFile type="Collection"`).
bool isParaViewCollectionHead(std::string_view head) noexcept;
/// True if @p head is a VTK file-series JSON (`"file-series-version"` near the start).
bool isFileSeriesHead(std::string_view head) noexcept;

/// The series format of @p file by its first bytes, else nullopt. @throws FileError if unreadable.
std::optional<MeshSeriesFormat> meshSeriesFormat(const std::filesystem::path& file);

/// Parses the index @p file: steps sorted by time, each part's file resolved against @p file's
/// folder. Entry names must be relative and stay inside that folder (no absolute paths, no `..`
/// above it); times finite and distinct per part.
/// @throws FileError naming @p file and the entry.
std::vector<MeshSeriesStep> readMeshSeriesIndex(const std::filesystem::path& file, MeshSeriesFormat format);

/// Reads the series @p file: every step (or options.timeStep, an index into the sorted times), each
/// step's parts joined into one mesh, the steps' fields into one mesh with the series' times.
/// Every step must have the first's points and cells (a moving mesh is refused); a field missing
/// at some steps has empty entries there.
/// @throws FileError naming the series file and the entry at fault; Cancelled.
UnstructuredMesh readMeshSeries(const std::filesystem::path& file, MeshSeriesFormat format, const UnstructuredReadOptions& options);

}  // namespace bauvox::importers::detail
