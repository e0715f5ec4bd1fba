#pragma once

#include <array>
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
/// The same room with a derived layer (scene-derived.json): the air speed where the air is warmer
/// than 23.5 degrees Celsius (the plume over the person), over the temperature cross-section.
Scene derivedScene(const std::filesystem::path& folder);
/// Writes the sample into @p folder (scene.json and scene-derived.json). @returns scene.json.
std::filesystem::path write(const std::filesystem::path& folder);

}  // namespace ventilated_room

/// The seed's concrete test specimen: a 1.5 x 1.0 x 0.3 m block on a lab floor with two layers of
/// reinforcement near the top, one near the bottom and two pipes; scanned by georadar (parallel
/// profile lines on the top face, GSSI DZT files + survey.json) and by ultrasound tomography
/// (irregular reflectivity points in millimetres), each in its own local frame and registered by
/// control points at the block's corners.
namespace concrete_specimen {

/// The block, building coordinates (metres): x 2.0..3.5, y 1.5..2.5, z 0..0.3.
inline constexpr double kMinX = 2.0, kMinY = 1.5, kLength = 1.5, kWidth = 1.0, kThickness = 0.3;
/// Relative permittivity of the concrete (wave velocity c / 3 = 0.0999 m/ns).
inline constexpr double kPermittivity = 9.0;

/// One straight reinforcing bar or pipe: axis from @p a to @p b, building coordinates.
struct Inclusion {
    std::string name;
    glm::dvec3 a, b;
    double radius;
    /// GPR reflection coefficient (sign = polarity) and ultrasound reflectivity.
    double radarReflection;
    double ultrasoundReflection;
};

/// Every bar and pipe in the block.
std::vector<Inclusion> inclusions();
/// Floor, block (part "Concrete-Block"), bars ("Rebar-...") and pipes ("Pipe-...").
Mesh buildMesh();
/// Local GPR survey frame -> building: origin at the block's top north-west corner, x along
/// building -y (the profile lines), y along building +x, z up.
glm::dmat4 gprToBuilding();
/// Local ultrasound frame (millimetres) -> building: origin at the top south-east corner, x along
/// building -x, y along +y, z down (depth).
glm::dmat4 ultrasoundToBuilding();
/// The block's eight corners in the GPR frame and in the building (surveyed with 1.5 mm noise),
/// named by position ("NW-top", "SE-bottom", ...).
std::vector<ControlPoint> gprControlPoints();
/// The same corners in the ultrasound frame (millimetres).
std::vector<ControlPoint> ultrasoundControlPoints();
/// The scene (paths relative to the sample folder). @p gprRange and @p ultrasoundRange are the
/// value ranges the transfer functions span.
Scene scene(const std::filesystem::path& folder, std::array<double, 2> gprRange, std::array<double, 2> ultrasoundRange);
/// Writes the sample into @p folder: specimen.obj, gpr/line_NN.dzt + gpr/survey.json, gpr.vdb,
/// ultrasound.ply, ultrasound.vdb, the two control-point CSV files and scene.json.
/// @returns the scene file.
std::filesystem::path write(const std::filesystem::path& folder);

}  // namespace concrete_specimen

/// Writes @p mesh as Wavefront OBJ with a companion MTL file (one material per part, named after
/// the part), Z up. Written atomically. @throws FileError.
void writeObj(const Mesh& mesh, const std::filesystem::path& objFile);

}  // namespace bauvox::samples
