#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bauvox/core/Mesh.hpp"
#include "bauvox/core/Progress.hpp"

namespace bauvox::importers {

/// Which axis of a model file points up.
enum class UpAxis { Z, Y };

/// Options for loadMesh.
struct MeshImportOptions {
    /// The file's up axis; nullopt: by format (glTF/GLB are Y-up by specification, IFC is Z-up
    /// and its Y-up conversion inside Assimp is undone, OBJ/PLY/STL are taken as Z-up).
    std::optional<UpAxis> upAxis;
    ProgressCallback progress;
};

/// Loads a building model into building coordinates: Z up, metres. IFC files (IFC2X3, IFC4) are
/// read through IFC++ (loadIfcModel: one part per IfcProduct, see IfcModel.hpp); everything else
/// (OBJ, glTF/GLB, PLY, STL, ...) through Assimp, as loadMeshThroughAssimp.
///
/// @throws FileError if the file is missing, cannot be read, or holds no triangles.
Mesh loadMesh(const std::filesystem::path& file, const MeshImportOptions& options = {});

/// Loads a model through Assimp (OBJ, glTF/GLB, PLY, STL, IFC2x3 and whatever else the installed
/// Assimp reads) into building coordinates: Z up, the file's units (metres). loadMesh uses it for
/// every format but IFC; for IFC2x3 it is kept to compare the two readers.
///
/// Parts: for IFC every element node (`IfcWallStandardCase_<name>_<GlobalId>`) becomes one part with
/// its class, name, GlobalId and containing storey; geometry of child nodes (mapped items) joins
/// its element. For other formats every node with geometry becomes a part named after the node.
/// Points and lines are dropped; faces are triangulated; missing normals are generated
/// (smooth up to a 30 degree crease).
///
/// @throws FileError if the file is missing, Assimp cannot read it, or it holds no triangles.
Mesh loadMeshThroughAssimp(const std::filesystem::path& file, const MeshImportOptions& options = {});

/// True if loadMesh reads files with @p file's extension: .ifc, or one the installed Assimp reads
/// (a cheap check: the file is not opened).
bool isMeshFile(const std::filesystem::path& file);

/// The extensions the installed Assimp reads, lower case with their dot (".ifc", ".obj", ...).
std::vector<std::string> meshFileExtensions();

/// The parts of an IFC node name `<IfcClass>_<Name>_<GlobalId>`; nullopt if @p nodeName is not one.
struct IfcNodeName {
    std::string type;
    std::string name;
    std::string globalId;
};
std::optional<IfcNodeName> parseIfcNodeName(std::string_view nodeName);

}  // namespace bauvox::importers
