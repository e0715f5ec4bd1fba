// The seed's daylight example ("house light simulation with cutaway"): a two-storey house after the
// FZK-Haus with the daylight factor in every room. The field is computed, not modelled: the sky
// component under a CIE overcast sky, integrated over each window's glazing with the window reveal
// shading oblique views (docs/samples.md).

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

#include "bauvox/core/MeshBuilder.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/samples/Samples.hpp"

namespace bauvox::samples::daylit_house {

namespace fs = std::filesystem;

namespace {

constexpr double kSpacing = 0.25;
/// The grid's first sample height: 0.3 m, so the work plane (0.8 m) is a grid level.
constexpr double kGridOriginZ = 0.3;
/// The layers cover 0.1 to 2.5 m above each floor.
constexpr double kLowest = 0.1, kHighest = 2.5;
constexpr double kInnerWall = 0.15;
constexpr double kRidgeHeight = 2.6;  // above the eaves
constexpr double kSlab = 0.3;
constexpr double kRoofSlab = 0.2;

const glm::vec4 kWallColour{0.90f, 0.88f, 0.84f, 1.0f};
const glm::vec4 kInnerWallColour{0.95f, 0.94f, 0.92f, 1.0f};
const glm::vec4 kSlabColour{0.70f, 0.70f, 0.68f, 1.0f};
const glm::vec4 kRoofColour{0.62f, 0.26f, 0.18f, 1.0f};
const glm::vec4 kGlassColour{0.65f, 0.82f, 0.90f, 0.25f};

/// The wall planes: where the inner and outer faces are and which way is out.
struct WallPlane {
    int axis;       // 0: the wall's faces are x = const (east, west); 1: y = const (south, north)
    double inner;   // the face towards the room
    double outer;   // the face towards the sky
};

WallPlane wallPlane(int wall) {
    switch (wall) {
    case 0: return {1, 0.0, -kExteriorWall};
    case 1: return {0, kLength, kLength + kExteriorWall};
    case 2: return {1, kWidth, kWidth + kExteriorWall};
    default: return {0, 0.0, -kExteriorWall};
    }
}

/// Building point of wall coordinates: u along the wall, w across it, z up.
glm::vec3 onWall(int wall, double u, double w, double z) {
    const WallPlane plane = wallPlane(wall);
    return plane.axis == 1 ? glm::vec3(static_cast<float>(u), static_cast<float>(w), static_cast<float>(z))
                           : glm::vec3(static_cast<float>(w), static_cast<float>(u), static_cast<float>(z));
}

/// One storey's stretch of an exterior wall from @p uLo to @p uHi and @p zLo to @p zHi, with its
/// windows cut out: full-height pieces between the windows, and the parapet and lintel of each.
void addExteriorWall(MeshBuilder& b, int wall, double uLo, double uHi, double zLo, double zHi, const std::vector<Window>& windows) {
    const WallPlane plane = wallPlane(wall);
    const double w0 = std::min(plane.inner, plane.outer), w1 = std::max(plane.inner, plane.outer);
    std::vector<const Window*> here;
    for (const Window& w : windows) {
        if (w.wall == wall && w.z0 >= zLo && w.z1 <= zHi) here.push_back(&w);
    }
    std::sort(here.begin(), here.end(), [](const Window* a, const Window* c) { return a->u0 < c->u0; });
    const auto box = [&](double u0, double u1, double z0, double z1) {
        if (u1 - u0 <= 1e-9 || z1 - z0 <= 1e-9) return;
        const glm::vec3 a = onWall(wall, u0, w0, z0), c = onWall(wall, u1, w1, z1);
        b.addBox(glm::min(a, c), glm::max(a, c));
    };
    double u = uLo;
    for (const Window* w : here) {
        box(u, w->u0, zLo, zHi);
        box(w->u0, w->u1, zLo, w->z0);  // parapet
        box(w->u0, w->u1, w->z1, zHi);  // lintel
        u = w->u1;
    }
    box(u, uHi, zLo, zHi);
}

/// Sky luminance relative to the zenith's, at elevation sin @p sinElevation.
double skyLuminance(Sky sky, double sinElevation) {
    switch (sky) {
    case Sky::CieOvercast: return (1.0 + 2.0 * sinElevation) / 3.0;
    case Sky::Uniform: return 1.0;
    }
    return 1.0;
}

/// Horizontal illuminance of the whole unobstructed sky relative to the zenith luminance: the
/// integral of L sin(elevation) over the hemisphere, 7 pi / 9 for the overcast sky, pi for a uniform one.
double outdoorIlluminance(Sky sky) {
    switch (sky) {
    case Sky::CieOvercast: return 7.0 * std::numbers::pi / 9.0;
    case Sky::Uniform: return std::numbers::pi;
    }
    return std::numbers::pi;
}

Volume makeGrid() {
    const auto n = [](double extent) { return static_cast<std::uint64_t>(std::floor(extent / kSpacing)); };
    Volume v({n(kLength), n(kWidth), static_cast<std::uint64_t>(std::llround((kUpperCeiling - kGridOriginZ) / kSpacing)) + 1},
             ScalarType::Float32);
    v.setSpacing(glm::dvec3(kSpacing));
    // Samples at the middle of each 0.25 m cell of the floor plan, so none falls on a wall face.
    v.setOrigin({0.5 * kSpacing, 0.5 * kSpacing, kGridOriginZ});
    v.setName("daylight_factor");
    v.setUnit("%");
    return v;
}

}  // namespace

std::vector<Room> rooms() {
    const double mid0 = 0.5 * (kLength - kInnerWall), mid1 = 0.5 * (kLength + kInnerWall);
    return {
        {"Living room", {0.0, 0.0, kGroundFloor}, {mid0, kWidth, kGroundCeiling},
         {{"Window-Living-South", 0, 1.0, 4.6, 0.3, 2.3}, {"Window-Living-North", 2, 2.0, 3.2, 0.9, 2.3}, {"Window-Living-West", 3, 3.5, 5.5, 0.9, 2.3}}},
        {"Kitchen", {mid1, 0.0, kGroundFloor}, {kLength, kWidth, kGroundCeiling},
         {{"Window-Kitchen-South", 0, 8.0, 9.6, 0.9, 2.3}, {"Window-Kitchen-North", 2, 9.0, 10.2, 1.0, 2.3}, {"Window-Kitchen-East", 1, 4.0, 5.2, 0.9, 2.3}}},
        {"Bedroom", {0.0, 0.0, kUpperFloor}, {mid0, kWidth, kUpperCeiling},
         {{"Window-Bedroom-South", 0, 1.5, 3.0, 3.8, 5.1}, {"Window-Bedroom-West", 3, 4.0, 5.5, 3.8, 5.1}}},
        {"Study", {mid1, 0.0, kUpperFloor}, {kLength, kWidth, kUpperCeiling},
         {{"Window-Study-South", 0, 8.5, 10.0, 3.8, 5.1}, {"Window-Study-North", 2, 9.0, 10.2, 3.8, 5.1}}},
    };
}

Mesh buildMesh() {
    std::vector<Window> windows;
    for (const Room& r : rooms()) windows.insert(windows.end(), r.windows.begin(), r.windows.end());
    const auto f = [](double v) { return static_cast<float>(v); };
    const double t = kExteriorWall, L = kLength, W = kWidth;
    const double eaves = kUpperCeiling + kRoofSlab;  // the walls end under the roof

    MeshBuilder b;
    b.beginPart("Slab-Ground", kSlabColour, "IfcSlab", "FLOOR");
    b.addBox({f(-t), f(-t), f(kGroundFloor - kSlab)}, {f(L + t), f(W + t), f(kGroundFloor)});
    b.beginPart("Slab-Upper", kSlabColour, "IfcSlab", "FLOOR");
    b.addBox({0.0f, 0.0f, f(kGroundCeiling)}, {f(L), f(W), f(kUpperFloor)});
    b.beginPart("Slab-Attic", kSlabColour, "IfcSlab", "ROOF");  // IFC's slab that closes a roof
    b.addBox({0.0f, 0.0f, f(kUpperCeiling)}, {f(L), f(W), f(eaves)});
    const char* names[4] = {"South", "East", "North", "West"};
    for (int wall = 0; wall < 4; ++wall) {
        // South and north walls run over the corners; east and west fit between them.
        const double uLo = wall % 2 == 0 ? -t : 0.0, uHi = wall % 2 == 0 ? L + t : W;
        b.beginPart(std::string("Wall-Ground-") + names[wall], kWallColour, "IfcWall");
        addExteriorWall(b, wall, uLo, uHi, kGroundFloor, kUpperFloor, windows);
        b.beginPart(std::string("Wall-Upper-") + names[wall], kWallColour, "IfcWall");
        addExteriorWall(b, wall, uLo, uHi, kUpperFloor, eaves, windows);
    }
    const double mid0 = 0.5 * (kLength - kInnerWall), mid1 = 0.5 * (kLength + kInnerWall);
    b.beginPart("Wall-Inner-Ground", kInnerWallColour, "IfcWall");
    b.addBox({f(mid0), 0.0f, f(kGroundFloor)}, {f(mid1), f(W), f(kGroundCeiling)});
    b.beginPart("Wall-Inner-Upper", kInnerWallColour, "IfcWall");
    b.addBox({f(mid0), 0.0f, f(kUpperFloor)}, {f(mid1), f(W), f(kUpperCeiling)});

    // The gable roof, its ridge along x over the middle of the house, flush with the walls (no
    // overhang: nothing outside the windows shades them, as the daylight model assumes).
    const double ridge = eaves + kRidgeHeight, ym = 0.5 * W;
    b.beginPart("Roof", kRoofColour, "IfcRoof");
    for (double dz : {0.0, kRoofSlab}) {
        const float z0 = f(eaves + dz), z1 = f(ridge + dz);
        b.addQuad({f(-t), f(-t), z0}, {f(L + t), f(-t), z0}, {f(L + t), f(ym), z1}, {f(-t), f(ym), z1});          // south slope
        b.addQuad({f(L + t), f(W + t), z0}, {f(-t), f(W + t), z0}, {f(-t), f(ym), z1}, {f(L + t), f(ym), z1});    // north slope
    }
    b.beginPart("Gable-West", kWallColour, "IfcWall");
    b.addTriangle({f(-t), f(-t), f(eaves)}, {f(-t), f(ym), f(ridge)}, {f(-t), f(W + t), f(eaves)});
    b.beginPart("Gable-East", kWallColour, "IfcWall");
    b.addTriangle({f(L + t), f(-t), f(eaves)}, {f(L + t), f(W + t), f(eaves)}, {f(L + t), f(ym), f(ridge)});

    // Glazing in the middle of each reveal; translucent (opacity below 1: Mesh::isTranslucent).
    for (const Window& w : windows) {
        b.beginPart(w.name, kGlassColour, "IfcWindow");
        const WallPlane plane = wallPlane(w.wall);
        const double mid = 0.5 * (plane.inner + plane.outer);
        const glm::vec3 a = onWall(w.wall, w.u0, mid - 0.01, w.z0), c = onWall(w.wall, w.u1, mid + 0.01, w.z1);
        b.addBox(glm::min(a, c), glm::max(a, c));
    }
    return b.build();
}

double daylightFactor(const Room& room, const glm::dvec3& p, double cellSize, Sky sky) {
    double illuminance = 0.0;  // relative to the zenith luminance
    for (const Window& w : room.windows) {
        const WallPlane plane = wallPlane(w.wall);
        const int across = plane.axis == 1 ? 1 : 0, along = 1 - across;
        const double pw = p[across], pu = p[along];
        const double depthOut = plane.outer - pw;  // signed distance to the outer face
        const double inner = (plane.inner - pw) / depthOut;  // ray parameter at the inner face, in (0, 1)
        // The part of the outer face's opening seen through the inner face's opening: the inner
        // opening projected from p onto the outer plane is again an axis-aligned rectangle, so the
        // visible region is the intersection of two rectangles, cut at p's height (below it, the
        // rays see ground, not sky). Integrating over that exact region keeps the reveal's edge
        // out of the midpoint rule's error.
        const auto projected = [&](double at, double from) { return from + (at - from) / inner; };
        const double uLo = std::max(w.u0, projected(w.u0, pu)), uHi = std::min(w.u1, projected(w.u1, pu));
        const double zLo = std::max({w.z0, projected(w.z0, p.z), p.z}), zHi = std::min(w.z1, projected(w.z1, p.z));
        if (uHi <= uLo || zHi <= zLo) continue;
        const auto nu = static_cast<int>(std::ceil((uHi - uLo) / cellSize)), nz = static_cast<int>(std::ceil((zHi - zLo) / cellSize));
        const double du = (uHi - uLo) / nu, dz = (zHi - zLo) / nz;
        // Midpoint rule: each cell is seen under the solid angle area * cos / r^2.
        for (int i = 0; i < nu; ++i) {
            const double ru = uLo + (i + 0.5) * du - pu, rw = depthOut;
            for (int k = 0; k < nz; ++k) {
                const double rz = zLo + (k + 0.5) * dz - p.z;
                const double r2 = ru * ru + rw * rw + rz * rz, r = std::sqrt(r2);
                const double sinElevation = rz / r, cosToNormal = std::abs(rw) / r;
                illuminance += skyLuminance(sky, sinElevation) * sinElevation * du * dz * cosToNormal / r2;
            }
        }
    }
    return 100.0 * kGlazingTransmittance * illuminance / outdoorIlluminance(sky);
}

Volume daylightFactorVolume() {
    Volume v = makeGrid();
    const auto values = v.mutableValues<float>();
    const Dims3& d = v.dims();
    const std::vector<Room> all = rooms();
    for (std::uint64_t z = 0; z < d[2]; ++z) {
        for (std::uint64_t y = 0; y < d[1]; ++y) {
            for (std::uint64_t x = 0; x < d[0]; ++x) {
                const glm::dvec3 p = v.origin() + glm::dvec3(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)) * kSpacing;
                float value = std::numeric_limits<float>::quiet_NaN();
                for (const Room& room : all) {
                    const bool inside = p.x > room.min.x && p.x < room.max.x && p.y > room.min.y && p.y < room.max.y &&
                                        p.z >= room.min.z + kLowest - 1e-9 && p.z <= room.min.z + kHighest + 1e-9;
                    if (inside) value = static_cast<float>(daylightFactor(room, p));
                }
                values[v.linearIndex(x, y, z)] = value;
            }
        }
    }
    return v;
}

Mesh buildIfcModel(std::vector<std::size_t>& partStorey) {
    MeshBuilder b;
    // The rooms' boxes first in a builder of their own, then appended to the house's parts.
    const std::vector<Room> all = rooms();
    for (const Room& r : all) {
        b.beginPart(r.name, {0.6f, 0.7f, 0.9f, 0.3f}, "IfcSpace");
        b.addBox(glm::vec3(r.min), glm::vec3(r.max));
    }
    const Mesh roomMesh = b.build();
    Mesh mesh = buildMesh();
    const auto offset = static_cast<std::uint32_t>(mesh.positions.size()), indexOffset = static_cast<std::uint32_t>(mesh.indices.size());
    mesh.positions.insert(mesh.positions.end(), roomMesh.positions.begin(), roomMesh.positions.end());
    mesh.normals.insert(mesh.normals.end(), roomMesh.normals.begin(), roomMesh.normals.end());
    mesh.colours.insert(mesh.colours.end(), roomMesh.colours.begin(), roomMesh.colours.end());
    for (std::uint32_t i : roomMesh.indices) mesh.indices.push_back(i + offset);
    for (std::size_t i = 0; i < roomMesh.parts.size(); ++i) {
        MeshPart room = roomMesh.parts[i];
        room.firstIndex += indexOffset;
        // Rooms are named by number, their use is the long name (as IFC models do).
        room.longName = room.name;
        room.name = (all[i].min.z < kUpperFloor ? "0." : "1.") + std::to_string(i % 2 + 1);
        mesh.parts.push_back(room);
    }
    partStorey.clear();
    for (std::size_t i = 0; i < mesh.parts.size(); ++i) {
        const Box3 box = mesh.partBounds(i);
        // The ground slab and everything whose middle is below the upper floor is the ground storey.
        partStorey.push_back(box.center().z < kUpperFloor ? 0 : 1);
    }
    return mesh;
}

Scene scene(const fs::path& folder) {
    Scene s;
    s.name = "Daylit house";
    s.model = ModelSettings{folder / "house.ifc", {}};

    // Both layers show the one grid, 0 to 10 % in viridis.
    const auto daylightLayer = [&](const char* name, RenderMode mode) {
        VolumeLayer layer;
        layer.name = name;
        layer.file = folder / "daylight.vdb";
        layer.grid = "daylight_factor";
        layer.mode = mode;
        layer.valueRange = std::array<double, 2>{0.0, 10.0};
        layer.transferFunction = TransferFunction::preset("viridis");
        return layer;
    };
    VolumeLayer cloud = daylightLayer("daylight factor", RenderMode::Cloud);
    // Dim rooms (under 1 %) stay clear; the well-lit zones behind the windows glow.
    cloud.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.1, 0.0}, {0.3, 0.4}, {1.0, 0.8}});
    cloud.cloud.referenceStep = 1.0;
    // The ground floor only: the upper floor's rooms are cut away with the model above them.
    cloud.subset = SubsetBox{{0.0, 0.0, 0.0}, {kLength, kWidth, kGroundCeiling}};
    s.volumes.push_back(cloud);

    VolumeLayer plane = daylightLayer("work plane", RenderMode::CrossSection);
    plane.cuts[2] = CutPlane{true, 0.8};
    s.volumes.push_back(plane);

    // The cutaway: a plane above the ground floor's ceiling removes the upper floor and the roof
    // from the model only (the layers keep their own subset).
    ClipPlane cut;
    cut.point = {0.0, 0.0, kGroundCeiling - 0.05};
    cut.normal = {0.0, 0.0, 1.0};
    cut.clipsModel = true;
    s.clipping.planes.push_back(cut);

    Camera camera;
    camera.position = {15.5, -9.0, 13.0};
    camera.target = {5.8, 4.6, 0.6};
    camera.up = {0.0, 0.0, 1.0};
    camera.fovYDegrees = 45.0;
    camera.nearPlane = 0.1;
    camera.farPlane = 60.0;
    s.camera = camera;
    s.light.direction = {-0.4, -0.6, 0.7};
    s.light.ambient = 0.5;
    s.light.diffuse = 0.55;
    s.render.width = 800;
    s.render.height = 600;
    s.render.background = {1.0, 1.0, 1.0};
    return s;
}

fs::path write(const fs::path& folder) {
    fs::create_directories(folder);
    std::vector<std::size_t> partStorey;
    const Mesh model = buildIfcModel(partStorey);
    writeIfc4(model, {{"Ground floor", kGroundFloor}, {"Upper floor", kUpperFloor}}, partStorey, folder / "house.ifc", "Daylit house");
    const Volume daylight = daylightFactorVolume();
    const Volume* volumes[] = {&daylight};
    importers::writeVdb(folder / "daylight.vdb", volumes, "bauvox samples: daylit house (CIE overcast sky component)");
    const fs::path sceneFile = folder / "scene.json";
    writeSceneFile(scene(fs::absolute(folder)), sceneFile);
    return sceneFile;
}

}  // namespace bauvox::samples::daylit_house
