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
/// The same room with the temperature gradient (scene-gradient.json): grad(temperature) in K/m on
/// the cross-section of scene(), the temperature itself hidden.
Scene gradientScene(const std::filesystem::path& folder);

/// The same room in its first minutes: the person sits down at t = 0 in the ventilated room, whose
/// air is well mixed at 21 degrees Celsius. The plume over the person grows (its strength and its
/// rising front), and the room stratifies towards the steady fields with the air-change time V / Q
/// (the supply 0.8 x 0.3 m at 1.6 m/s into 60 m^3). Closed-form, as the steady fields are.
namespace transient {

/// Steps, every kInterval seconds from 0 s, on a kSpacing grid over the interior.
inline constexpr std::size_t kSteps = 10;
inline constexpr double kInterval = 30.0;
inline constexpr double kSpacing = 0.1;
/// Time constants (s): the plume's strength, its front's rise, the air change (60 / 0.384).
inline constexpr double kPlumeTime = 45.0, kFrontTime = 70.0, kAirChangeTime = 156.25;
/// Height (m) the plume front starts from: above the seated person's head.
inline constexpr double kPlumeBase = 1.3;
/// The temperature layer's time offset in scene-transient.json (s): a minute behind the air speed.
inline constexpr double kTemperatureOffset = -60.0;

/// The time of step @p step in seconds.
constexpr double stepTime(std::size_t step) { return kInterval * static_cast<double>(step); }
/// The plume's strength at time @p t (s), 0..1 of the steady plume's.
double plumeStrength(double t);
/// The height (m) of the plume's rising front at time @p t; above the ceiling it no longer limits.
double plumeFront(double t);
/// How far the stratification has built up at time @p t, 0..1.
double warmth(double t);
/// Air speed in m/s (grid "air_velocity"), kSteps steps with their times in seconds.
Volume airVelocity();
/// Air temperature in degrees Celsius (grid "temperature"), the same steps.
Volume temperature();

}  // namespace transient

/// The transient room (scene-transient.json, room_transient.vdb): both layers of scene() on the
/// scene's one time line, the temperature with an offset of kTemperatureOffset, linear
/// interpolation between steps, and an animation of the time running from 60 s to the last step.
Scene transientScene(const std::filesystem::path& folder);
/// Writes the sample into @p folder (scene.json, scene-derived.json, scene-gradient.json and
/// scene-transient.json). @returns scene.json.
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

/// A two-storey house after the FZK-Haus (12 x 10 m, gable roof, two rooms per storey, windows of
/// different sizes on every side) with the daylight factor in every room: the seed's "house light
/// simulation with cutaway". docs/samples.md says what the daylight factor is and how it is computed.
namespace daylit_house {

/// The interior, building coordinates (metres): x 0..12, y 0..10; the ground floor's rooms are
/// z 0..2.6, the upper floor's z 2.9..5.4; exterior walls 0.3 m thick outside that box.
inline constexpr double kLength = 12.0, kWidth = 10.0;
inline constexpr double kGroundFloor = 0.0, kUpperFloor = 2.9, kGroundCeiling = 2.6, kUpperCeiling = 5.4;
inline constexpr double kExteriorWall = 0.3;
/// Light transmittance of the glazing.
inline constexpr double kGlazingTransmittance = 0.7;

/// One rectangular window: its wall (0: south y = 0, 1: east x = kLength, 2: north y = kWidth,
/// 3: west x = 0), its extent along the wall (x for south/north, y for east/west) and in height.
struct Window {
    std::string name;
    int wall;
    double u0, u1, z0, z1;
};
/// One room: its interior box and the windows that light it.
struct Room {
    std::string name;
    glm::dvec3 min, max;
    std::vector<Window> windows;
};

std::vector<Room> rooms();
/// Slabs, walls with the window openings cut, glazing (IfcWindow, see-through: opacity 0.25),
/// the inner walls and the roof.
Mesh buildMesh();
/// The sky's luminance distribution: the CIE standard overcast sky (L = Lz (1 + 2 sin elevation) / 3,
/// what the daylight factor is defined with) or a uniform sky (for closed-form checks).
enum class Sky { CieOvercast, Uniform };
/// The daylight factor in percent at @p p (building coordinates) in @p room: the sky component
/// (the horizontal illuminance through the room's windows over that of the unobstructed sky,
/// glazing transmittance included), the reveals shading oblique views, each window integrated over
/// cells of about @p cellSize metres (midpoint rule). Ground-reflected and inter-reflected light are
/// not included; nothing outside shades the windows.
double daylightFactor(const Room& room, const glm::dvec3& p, double cellSize = 0.1, Sky sky = Sky::CieOvercast);
/// The daylight factor on a 0.25 m grid over every room, 0.1 to 2.5 m above each floor; NaN
/// elsewhere (walls, slabs). Grid name "daylight_factor", unit "%".
Volume daylightFactorVolume();
/// The scene: the roof and upper floor clipped away (model only), the ground floor's daylight
/// factor as a cloud and the work plane (0.8 m) as a cross-section.
Scene scene(const std::filesystem::path& folder);
/// The model as written to house.ifc: buildMesh() and one IfcSpace part per room (its box,
/// hidden), with the storey index of every part in @p partStorey (0 ground, 1 upper).
Mesh buildIfcModel(std::vector<std::size_t>& partStorey);
/// Writes house.ifc (IFC4), daylight.vdb and scene.json into @p folder. @returns the scene file.
std::filesystem::path write(const std::filesystem::path& folder);

}  // namespace daylit_house

/// Writes @p mesh as Wavefront OBJ with a companion MTL file (one material per part, named after
/// the part), Z up. Written atomically. @throws FileError.
void writeObj(const Mesh& mesh, const std::filesystem::path& objFile);

/// One storey of a model written by writeIfc4.
struct IfcStoreyOut {
    std::string name;
    /// Elevation of its floor, metres.
    double elevation = 0.0;
};

/// Writes @p mesh as an IFC4 STEP file (metres): one product per part by its class (IfcWall,
/// IfcSlab, IfcRoof, IfcWindow, IfcSpace with the part's longName), its triangles as a faceted
/// B-rep, its colour and transparency (1 - alpha) as a surface style, in storey
/// storeys[@p partStorey[i]] (contained, or aggregated for rooms). Deterministic GlobalIds from the
/// part names. Written atomically. @throws FileError, Error if partStorey does not fit.
void writeIfc4(const Mesh& mesh, const std::vector<IfcStoreyOut>& storeys, const std::vector<std::size_t>& partStorey,
               const std::filesystem::path& file, const std::string& projectName);

}  // namespace bauvox::samples
