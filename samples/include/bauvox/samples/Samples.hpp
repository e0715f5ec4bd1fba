#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "bauvox/core/Mesh.hpp"
#include "bauvox/core/Scene.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::samples {

/// A bundled sample scene that `bauvox samples` can write.
struct SampleInfo {
    /// Folder name and identifier ("ventilated-room").
    std::string name;
    std::string description;
};

/// The sample scenes of this build.
std::vector<SampleInfo> availableSamples();

/// Writes every sample into its own folder under @p directory (created if needed): scene.json,
/// the model (OBJ + MTL) and the volumes (.vdb). Deterministic: the same bytes every run.
/// @returns the scene files written. @throws FileError.
std::vector<std::filesystem::path> writeSamples(const std::filesystem::path& directory);

/// The seed's ventilated room: a 5 x 4 x 3 m room with an air intake high on the east wall, an
/// exhaust grille low on the north wall and a person seated at its centre.
namespace ventilated_room {

/// The room's interior, building coordinates (metres): x 0..5, y 0..4, z 0..3.
inline constexpr double kLength = 5.0, kWidth = 4.0, kHeight = 3.0;

/// Walls, floor, ceiling, intake and exhaust grilles, chair and person (parts named accordingly).
Mesh buildMesh();
/// Air speed in m/s on a 0.05 m grid over the interior (grid name "air_velocity").
Volume airVelocity();
/// Air temperature in degrees Celsius on the same grid (grid name "temperature").
Volume temperature();
/// The scene (paths relative to the sample folder: room.obj, room_cfd.vdb).
Scene scene(const std::filesystem::path& folder);
/// Writes the sample into @p folder. @returns the scene file.
std::filesystem::path write(const std::filesystem::path& folder);

}  // namespace ventilated_room

/// Writes @p mesh as Wavefront OBJ with a companion MTL file (one material per part, named after
/// the part), Z up. Written atomically. @throws FileError.
void writeObj(const Mesh& mesh, const std::filesystem::path& objFile);

}  // namespace bauvox::samples
