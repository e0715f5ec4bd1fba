#pragma once

// The boundary between bauvox and VTK: what the rest of importers may call. No VTK header here.

#include <filesystem>

#include "bauvox/importers/UnstructuredFile.hpp"
#include "bauvox/importers/UnstructuredMesh.hpp"

namespace bauvox::importers::detail {

/// Which VTK reader a file goes to.
enum class VtkMeshFormat {
    LegacyUnstructured,
    LegacyStructured,
    XmlUnstructured,
    XmlStructured,
    XmlParallelUnstructured,
    XmlParallelStructured,
    OpenFoam,
    /// Time series of the formats above (their index parsed by bauvox, each entry read by VTK).
    ParaViewCollection,
    FileSeries,
};

/// The last enumerator (the reader protocol's range check).
inline constexpr VtkMeshFormat kLastVtkMeshFormat = VtkMeshFormat::FileSeries;

/// Reads @p file with VTK's reader for @p format into bauvox's mesh; VTK's messages are captured
/// (never printed) and become the FileError's text. Where a reader executable is set the read runs
/// in the reader process (the job "unstructured-mesh"), trusted reads included: VTK crashes on
/// damaged files. In-process reads are serialised (VTK's output window is global).
/// @throws FileError naming the file; Cancelled.
UnstructuredMesh readVtkMesh(const std::filesystem::path& file, VtkMeshFormat format, const UnstructuredReadOptions& options);

/// The `system/controlDict` of the OpenFOAM case @p path names (a directory, the file itself, or
/// a `.foam` file in the case directory).
std::filesystem::path openFoamControlDict(const std::filesystem::path& path);

/// True if the OpenFOAM case in @p caseDir is decomposed: `processor0/` exists and there is no
/// reconstructed mesh (`constant/polyMesh/faces`). Such a case is read from its processor*/
/// folders (each with its own constant/polyMesh and time directories).
bool isDecomposedOpenFoamCase(const std::filesystem::path& caseDir);

}  // namespace bauvox::importers::detail
