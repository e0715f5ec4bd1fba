// The seed's flow-simulation example: "a room including air intake and outlet openings. A person
// sitting in the centre of the room acts as a thermally active object." The fields are closed-form
// models with the right structure (not a CFD solution): a supply jet from the intake that attaches
// to the ceiling and decays with distance, turns down the far wall and returns along the floor;
// the thermal plume rising from the seated person; the sink flow into the exhaust grille; no-slip
// walls; a stratified, jet-cooled and plume-warmed temperature.

#include <algorithm>
#include <cmath>
#include <optional>

#include <glm/geometric.hpp>

#include "bauvox/core/MeshBuilder.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/samples/Samples.hpp"

namespace bauvox::samples::ventilated_room {

namespace fs = std::filesystem;

namespace {

constexpr double kSpacing = 0.05;
constexpr float kWall = 0.1f;  // wall, floor and ceiling thickness, outside the interior

// Openings, building coordinates.
struct Opening {
    double lo0, hi0;  // along the wall (y for the east wall, x for the north wall)
    double z0, z1;
};
constexpr Opening kIntake{1.6, 2.4, 2.45, 2.75};   // east wall, x = kLength
constexpr Opening kExhaust{0.6, 1.4, 0.10, 0.40};  // north wall, y = kWidth

// The seated person (facing -y, towards the room's south side) and the chair.
constexpr glm::dvec3 kTorsoCentre{2.5, 2.22, 0.86};
constexpr glm::dvec3 kTorsoRadii{0.19, 0.12, 0.30};
constexpr glm::dvec3 kHeadCentre{2.5, 2.20, 1.32};
constexpr double kHeadRadius = 0.11;

const glm::vec4 kWallColour{0.86f, 0.85f, 0.82f, 1.0f};
const glm::vec4 kFloorColour{0.62f, 0.50f, 0.38f, 1.0f};
const glm::vec4 kCeilingColour{0.93f, 0.93f, 0.93f, 1.0f};
const glm::vec4 kGrilleColour{0.55f, 0.57f, 0.60f, 1.0f};
const glm::vec4 kDuctColour{0.12f, 0.12f, 0.13f, 1.0f};
const glm::vec4 kSkinColour{0.87f, 0.67f, 0.54f, 1.0f};
const glm::vec4 kShirtColour{0.80f, 0.36f, 0.24f, 1.0f};
const glm::vec4 kTrousersColour{0.22f, 0.24f, 0.33f, 1.0f};
const glm::vec4 kChairColour{0.30f, 0.22f, 0.16f, 1.0f};

/// A wall in the plane `axis = at` with one rectangular opening, as four boxes around the hole.
/// `u` runs along the wall (0..length), z up (0..kHeight); the wall lies on the outside of the room.
void addWallWithOpening(MeshBuilder& b, int axis, float at, float outward, float length, const Opening& o) {
    const auto box = [&](float u0, float u1, float z0, float z1) {
        const float w0 = outward > 0 ? at : at - kWall, w1 = outward > 0 ? at + kWall : at;
        if (axis == 0) b.addBox({w0, u0, z0}, {w1, u1, z1});
        else b.addBox({u0, w0, z0}, {u1, w1, z1});
    };
    const auto H = static_cast<float>(kHeight);
    const auto u0 = static_cast<float>(o.lo0), u1 = static_cast<float>(o.hi0);
    const auto z0 = static_cast<float>(o.z0), z1 = static_cast<float>(o.z1);
    box(0.0f, u0, 0.0f, H);
    box(u1, length, 0.0f, H);
    box(u0, u1, 0.0f, z0);
    box(u0, u1, z1, H);
}

/// Louvres across an opening and a dark duct behind it.
void addGrille(MeshBuilder& b, int axis, float at, const Opening& o, int slats) {
    const auto place = [&](float w0, float w1, float u0, float u1, float z0, float z1) {
        if (axis == 0) b.addBox({w0, u0, z0}, {w1, u1, z1});
        else b.addBox({u0, w0, z0}, {u1, w1, z1});
    };
    const auto u0 = static_cast<float>(o.lo0), u1 = static_cast<float>(o.hi0);
    const auto z0 = static_cast<float>(o.z0), z1 = static_cast<float>(o.z1);
    const float pitch = (z1 - z0) / static_cast<float>(slats);
    for (int s = 0; s < slats; ++s) {
        const float zc = z0 + pitch * (static_cast<float>(s) + 0.5f);
        place(at + 0.01f, at + 0.04f, u0, u1, zc - 0.012f, zc + 0.012f);
    }
}

double smoothstep(double e0, double e1, double x) {
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

/// Signed distance-like measure to the person (torso ellipsoid and head sphere): < 0 inside.
double distanceToPerson(const glm::dvec3& p) {
    const glm::dvec3 scaled = (p - kTorsoCentre) / kTorsoRadii;
    const double torso = (glm::length(scaled) - 1.0) * std::min({kTorsoRadii.x, kTorsoRadii.y, kTorsoRadii.z});
    const double head = glm::length(p - kHeadCentre) - kHeadRadius;
    // Thighs: a box in front of the torso at seat height (signed box distance).
    const glm::dvec3 thighCentre{2.5, 1.985, 0.55}, thighHalf{0.17, 0.265, 0.08};
    const glm::dvec3 q = glm::abs(p - thighCentre) - thighHalf;
    const double thigh = glm::length(glm::max(q, glm::dvec3(0.0))) + std::min(std::max({q.x, q.y, q.z}), 0.0);
    return std::min({torso, head, thigh});
}

/// Distance to the nearest room surface (floor, ceiling, walls) from inside.
double distanceToWalls(const glm::dvec3& p) {
    return std::min({p.x, kLength - p.x, p.y, kWidth - p.y, p.z, kHeight - p.z});
}

struct Flow {
    double speed;
    double jetMix;   // 0..1: share of supply air
    double plume;    // 0..1: plume strength
};

/// How far the person's plume has developed: its strength (0..1, of the steady plume) and the
/// height of its rising front (none: the steady plume, which reaches the ceiling).
struct PlumeState {
    double strength = 1.0;
    std::optional<double> front;
};

Flow flowAt(const glm::dvec3& p, const PlumeState& state = {}) {
    // 1. Supply jet from the intake, blowing towards -x, rising to the ceiling (Coanda effect).
    const double supply = 1.6;  // m/s at the diffuser face
    const double s = std::max(kLength - p.x, 0.0);
    const double yc = 0.5 * (kIntake.lo0 + kIntake.hi0);
    const double zc = 0.5 * (kIntake.z0 + kIntake.z1) + 0.18 * (1.0 - std::exp(-s / 0.6));
    const double by = 0.40 + 0.14 * s, bz = 0.14 + 0.06 * s;
    const double centreline = supply / (1.0 + s / 1.1);
    const double jetProfile = std::exp(-std::pow((p.y - yc) / by, 2.0) - std::pow((p.z - zc) / bz, 2.0));
    const double jet = centreline * jetProfile;

    // 2. The jet turns down the west wall and returns along the floor.
    const double endSpeed = supply / (1.0 + kLength / 1.1);
    const double down = 0.9 * endSpeed * std::exp(-std::pow(p.x / 0.35, 2.0)) *
                        std::exp(-std::pow((p.y - yc) / (0.40 + 0.14 * kLength), 2.0)) * smoothstep(0.0, 0.6, p.z) *
                        (1.0 - smoothstep(2.4, 2.9, p.z));
    const double floorReturn = 0.7 * endSpeed * std::exp(-std::pow(p.z / 0.22, 2.0)) * std::exp(-p.x / 2.2) *
                               std::exp(-std::pow((p.y - yc) / 1.8, 2.0)) * smoothstep(0.0, 0.4, p.x);

    // 3. Thermal plume above the seated person; a warm boundary layer rises along the body.
    const double r = std::hypot(p.x - kHeadCentre.x, p.y - kHeadCentre.y);
    const double height = p.z - 1.0;
    double plumeStrength = 0.0;
    if (height > 0.0) {
        const double radius = 0.10 + 0.16 * height;
        plumeStrength = smoothstep(0.0, 0.35, height) * std::exp(-std::pow(r / radius, 2.0)) / (1.0 + 0.35 * height);
    }
    // A starting plume: weaker while the body's convective output builds up, nothing above its front.
    if (state.front) plumeStrength *= state.strength * (1.0 - smoothstep(*state.front - 0.4, *state.front, p.z));
    double bodyLayer = std::exp(-std::pow(std::max(distanceToPerson(p), 0.0) / 0.05, 2.0));
    if (state.front) bodyLayer *= state.strength;
    const double plume = 0.26 * plumeStrength + 0.10 * bodyLayer * smoothstep(0.3, 0.8, p.z);

    // 4. Sink flow into the exhaust grille: Q / (2 pi d^2), capped at the grille face.
    const glm::dvec3 exhaust{0.5 * (kExhaust.lo0 + kExhaust.hi0), kWidth, 0.5 * (kExhaust.z0 + kExhaust.z1)};
    const double d = std::max(glm::length(p - exhaust), 0.12);
    const double sink = std::min(0.07 / (2.0 * 3.14159265358979 * d * d), 0.8);

    // Components are roughly orthogonal; add them as such. Background mixing of 0.04 m/s.
    double speed = std::sqrt(jet * jet + down * down + floorReturn * floorReturn + plume * plume + sink * sink + 0.04 * 0.04);
    // No slip at the walls and at the person.
    speed *= 1.0 - std::exp(-distanceToWalls(p) / 0.04);
    const double person = distanceToPerson(p);
    speed *= person <= 0.0 ? 0.0 : 1.0 - std::exp(-person / 0.03);
    return {speed, std::clamp(jetProfile / (1.0 + s / 0.9), 0.0, 1.0), plumeStrength};
}

Volume makeGrid(const char* name, const char* unit, double spacing = kSpacing, std::size_t steps = 1) {
    const auto n = [spacing](double extent) { return static_cast<std::uint64_t>(std::llround(extent / spacing)) + 1; };
    Volume v({n(kLength), n(kWidth), n(kHeight)}, ScalarType::Float32, steps);
    v.setSpacing(glm::dvec3(spacing));
    v.setOrigin(glm::dvec3(0.0));
    v.setName(name);
    v.setUnit(unit);
    return v;
}

/// Fills step @p step of @p v with f(p) at every voxel centre p.
template <class F> void fillStep(Volume& v, std::size_t step, F&& f) {
    const auto values = v.mutableValues<float>(step);
    const Dims3& d = v.dims();
    const double spacing = v.spacing().x;
    for (std::uint64_t z = 0; z < d[2]; ++z) {
        for (std::uint64_t y = 0; y < d[1]; ++y) {
            for (std::uint64_t x = 0; x < d[0]; ++x) {
                const glm::dvec3 p = glm::dvec3(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)) * spacing;
                values[v.linearIndex(x, y, z)] = static_cast<float>(f(p));
            }
        }
    }
}

template <class F> Volume sampleField(const char* name, const char* unit, F&& f) {
    Volume v = makeGrid(name, unit);
    fillStep(v, 0, f);
    return v;
}

/// The transient fields: @p f(p, plume, warmth) at every step's time on the coarse grid.
template <class F> Volume sampleSeries(const char* name, const char* unit, F&& f) {
    Volume v = makeGrid(name, unit, transient::kSpacing, transient::kSteps);
    std::vector<double> times;
    for (std::size_t step = 0; step < transient::kSteps; ++step) {
        const double t = transient::stepTime(step);
        const PlumeState plume{transient::plumeStrength(t), transient::plumeFront(t)};
        const double warmth = transient::warmth(t);
        fillStep(v, step, [&](const glm::dvec3& p) { return f(p, plume, warmth); });
        times.push_back(t);
    }
    v.setTimes(std::move(times));
    return v;
}

/// The air temperature (degrees Celsius) at @p p. @p warmth (0..1) is how far the stratification
/// has built up over the well-mixed 21 degrees the room starts from (none: the steady field).
double temperatureAt(const glm::dvec3& p, const PlumeState& state = {}, std::optional<double> warmth = std::nullopt) {
    const Flow f = flowAt(p, state);
    const double room = warmth ? 21.0 + *warmth * (1.0 + 0.7 * (p.z - 1.1))  // stratifying
                               : 22.0 + 0.7 * (p.z - 1.1);                    // stratification
    const double supplyAir = 17.0;
    double t = room + (supplyAir - room) * f.jetMix;         // the jet is cooler
    t += 2.8 * f.plume;                                       // the plume is warmer
    const double person = distanceToPerson(p);
    if (person <= 0.0) return 34.0;                            // body
    t += (31.0 - t) * std::exp(-person / 0.035);              // warm skin boundary layer
    return t;
}

}  // namespace

Mesh buildMesh() {
    MeshBuilder b;
    const auto L = static_cast<float>(kLength), W = static_cast<float>(kWidth), H = static_cast<float>(kHeight);
    b.beginPart("Floor", kFloorColour, "IfcSlab");
    b.addBox({-kWall, -kWall, -kWall}, {L + kWall, W + kWall, 0.0f});
    b.beginPart("Ceiling", kCeilingColour, "IfcSlab");
    b.addBox({-kWall, -kWall, H}, {L + kWall, W + kWall, H + kWall});
    b.beginPart("Wall-West", kWallColour, "IfcWall");
    b.addBox({-kWall, 0.0f, 0.0f}, {0.0f, W, H});
    b.beginPart("Wall-South", kWallColour, "IfcWall");
    b.addBox({-kWall, -kWall, 0.0f}, {L + kWall, 0.0f, H});
    b.beginPart("Wall-East", kWallColour, "IfcWall");
    addWallWithOpening(b, 0, L, +1.0f, W, kIntake);
    b.beginPart("Wall-North", kWallColour, "IfcWall");
    addWallWithOpening(b, 1, W, +1.0f, L + kWall, kExhaust);

    b.beginPart("Air-Intake", kGrilleColour, "IfcAirTerminal");
    addGrille(b, 0, L, kIntake, 5);
    b.beginPart("Air-Intake-Duct", kDuctColour, "IfcDuctSegment");
    b.addBox({L + kWall, static_cast<float>(kIntake.lo0) - 0.05f, static_cast<float>(kIntake.z0) - 0.05f},
             {L + kWall + 0.05f, static_cast<float>(kIntake.hi0) + 0.05f, static_cast<float>(kIntake.z1) + 0.05f});
    b.beginPart("Exhaust", kGrilleColour, "IfcAirTerminal");
    addGrille(b, 1, W, kExhaust, 4);
    b.beginPart("Exhaust-Duct", kDuctColour, "IfcDuctSegment");
    b.addBox({static_cast<float>(kExhaust.lo0) - 0.05f, W + kWall, static_cast<float>(kExhaust.z0) - 0.05f},
             {static_cast<float>(kExhaust.hi0) + 0.05f, W + kWall + 0.05f, static_cast<float>(kExhaust.z1) + 0.05f});

    b.beginPart("Chair", kChairColour, "IfcFurniture");
    b.addBox({2.25f, 1.90f, 0.42f}, {2.75f, 2.38f, 0.47f});  // seat
    b.addBox({2.25f, 2.34f, 0.47f}, {2.75f, 2.39f, 1.00f});  // backrest
    for (float x : {2.29f, 2.71f}) {
        for (float y : {1.94f, 2.34f}) b.addCylinder({x, y, 0.0f}, {x, y, 0.42f}, 0.018f, 12);
    }

    b.beginPart("Person-Shirt", kShirtColour, "IfcBuildingElementProxy");
    b.addEllipsoid(glm::vec3(kTorsoCentre), glm::vec3(kTorsoRadii), 28, 16);
    for (float side : {-1.0f, 1.0f}) {
        const glm::vec3 shoulder{2.5f + side * 0.2f, 2.22f, 1.06f}, elbow{2.5f + side * 0.23f, 2.08f, 0.80f};
        b.addCylinder(shoulder, elbow, 0.045f, 14);
        b.addSphere(shoulder, 0.05f, 14, 8);
    }
    b.beginPart("Person-Skin", kSkinColour, "IfcBuildingElementProxy");
    b.addSphere(glm::vec3(kHeadCentre), static_cast<float>(kHeadRadius), 28, 16);
    b.addCylinder({2.5f, 2.21f, 1.12f}, {2.5f, 2.21f, 1.24f}, 0.045f, 14);  // neck
    for (float side : {-1.0f, 1.0f}) {
        const glm::vec3 elbow{2.5f + side * 0.23f, 2.08f, 0.80f}, wrist{2.5f + side * 0.13f, 1.86f, 0.70f};
        b.addCylinder(elbow, wrist, 0.037f, 14);
        b.addSphere(elbow, 0.045f, 12, 8);
        b.addSphere(wrist, 0.045f, 12, 8);
    }
    b.beginPart("Person-Trousers", kTrousersColour, "IfcBuildingElementProxy");
    for (float side : {-1.0f, 1.0f}) {
        const float x = 2.5f + side * 0.09f;
        b.addCylinder({x, 2.22f, 0.55f}, {x, 1.78f, 0.55f}, 0.075f, 16);   // thigh
        b.addSphere({x, 1.78f, 0.55f}, 0.075f, 16, 8);                     // knee
        b.addCylinder({x, 1.78f, 0.55f}, {x, 1.76f, 0.08f}, 0.058f, 16);   // shin
        b.addBox({x - 0.05f, 1.66f, 0.0f}, {x + 0.05f, 1.84f, 0.08f});     // shoe
    }
    return b.build();
}

Volume airVelocity() {
    return sampleField("air_velocity", "m/s", [](const glm::dvec3& p) { return flowAt(p).speed; });
}

Volume temperature() {
    return sampleField("temperature", "degC", [](const glm::dvec3& p) { return temperatureAt(p); });
}

namespace transient {

double plumeStrength(double t) { return 1.0 - std::exp(-t / kPlumeTime); }
double plumeFront(double t) { return kPlumeBase + (kHeight + 0.4 - kPlumeBase) * (1.0 - std::exp(-t / kFrontTime)); }
double warmth(double t) { return 1.0 - std::exp(-t / kAirChangeTime); }

Volume airVelocity() {
    return sampleSeries("air_velocity", "m/s",
                        [](const glm::dvec3& p, const PlumeState& plume, double) { return flowAt(p, plume).speed; });
}

Volume temperature() {
    return sampleSeries("temperature", "degC", [](const glm::dvec3& p, const PlumeState& plume, double stratified) {
        return temperatureAt(p, plume, stratified);
    });
}

}  // namespace transient

Scene scene(const fs::path& folder) {
    Scene s;
    s.name = "Ventilated room";
    s.model = ModelSettings{folder / "room.obj", {}};

    VolumeLayer velocity;
    velocity.name = "air velocity";
    velocity.file = folder / "room_cfd.vdb";
    velocity.grid = "air_velocity";
    velocity.mode = RenderMode::Maximum;
    velocity.valueRange = std::array<double, 2>{0.0, 0.8};
    velocity.transferFunction = TransferFunction::preset("jet");
    // Still air (below 0.1 m/s) is transparent; the plume (about 0.25 m/s) shows faintly, the jet strongly.
    velocity.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.12, 0.0}, {0.3, 0.35}, {0.6, 0.7}, {1.0, 0.9}});
    // Parameters of the other modes, so switching modes shows something sensible at once: the
    // 0.2 m/s iso-surface (jet, plume, exhaust) and, for transparent-opaque, a 0.5 m/s core.
    velocity.surface.threshold = 0.2;
    velocity.surface.material = Material{{0.35, 0.62, 1.0}, 0.45, 1.0, 1.0, 0.35, 30.0};
    velocity.opaqueSurface.threshold = 0.5;
    velocity.opaqueSurface.material = Material{{0.95, 0.55, 0.25}, 1.0, 1.0, 1.0, 0.4, 30.0};
    velocity.cloud.referenceStep = 0.5;  // the TF's opacity is per half metre of air
    s.volumes.push_back(velocity);

    VolumeLayer temp;
    temp.name = "temperature";
    temp.file = folder / "room_cfd.vdb";
    temp.grid = "temperature";
    temp.mode = RenderMode::CrossSection;
    temp.valueRange = std::array<double, 2>{18.0, 26.0};
    temp.transferFunction = TransferFunction::preset("cool-warm");
    // Comfortable air (about 21 to 23 degrees) is transparent in the integrating modes; the cold
    // supply air and the warm plume show.
    temp.transferFunction.setOpacityKnots({{0.0, 0.85}, {0.4, 0.0}, {0.6, 0.0}, {1.0, 0.85}});
    // The false-colour section through the seated person (seed figure 12), limited by the Min/Max
    // subset to the middle of the room.
    temp.cuts[1] = CutPlane{true, 2.22};
    temp.subset = SubsetBox{{0.8, 0.0, 0.0}, {4.2, kWidth, 2.5}};
    temp.surface.threshold = 24.0;
    temp.surface.material = Material{{0.95, 0.45, 0.3}, 0.5, 1.0, 1.0, 0.3, 30.0};
    temp.cloud.referenceStep = 0.5;
    s.volumes.push_back(temp);

    Camera camera;
    camera.position = {0.30, 0.30, 2.00};
    camera.target = {3.30, 2.50, 1.20};
    camera.up = {0.0, 0.0, 1.0};
    camera.fovYDegrees = 66.0;
    camera.nearPlane = 0.05;
    camera.farPlane = 20.0;
    s.camera = camera;
    s.light.direction = {-0.55, -0.65, 0.5};  // from behind the viewer's shoulder, above
    s.light.ambient = 0.45;
    s.light.diffuse = 0.6;
    s.render.width = 800;
    s.render.height = 600;
    s.render.background = {1.0, 1.0, 1.0};
    return s;
}

Scene derivedScene(const fs::path& folder) {
    Scene s = scene(folder);
    s.name = "Ventilated room: air speed where the air is warm";
    s.volumes[0].visible = false;  // air velocity: an operand only
    VolumeLayer warm;
    warm.name = "warm air speed";
    // b + 0 * mask(a, lo, hi): b where a is in [lo, hi], else nothing (NaN is transparent).
    warm.expression = "\"air velocity\" + 0 * mask(temperature, 23.5, 40)";
    warm.mode = RenderMode::Maximum;
    warm.valueRange = std::array<double, 2>{0.0, 0.4};
    warm.transferFunction = TransferFunction::preset("jet");
    warm.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.1, 0.0}, {0.4, 0.5}, {1.0, 0.9}});
    s.volumes.push_back(warm);
    return s;
}

Scene gradientScene(const fs::path& folder) {
    Scene s = scene(folder);
    s.name = "Ventilated room: how fast the temperature changes in space";
    s.volumes[0].visible = false;
    s.volumes[1].visible = false;  // the temperature: grad's operand only
    VolumeLayer gradient;
    gradient.name = "temperature gradient";
    // K per metre of the building: the supply jet's edge, the plume and the person's skin layer.
    gradient.expression = "grad(temperature)";
    gradient.mode = RenderMode::CrossSection;
    gradient.valueRange = std::array<double, 2>{0.0, 20.0};
    gradient.transferFunction = TransferFunction::preset("viridis");
    gradient.cuts = s.volumes[1].cuts;
    gradient.subset = s.volumes[1].subset;
    s.volumes.push_back(gradient);
    return s;
}

Scene contoursScene(const fs::path& folder) {
    Scene s = scene(folder);
    s.name = "Ventilated room: isotherms";
    // Isotherms every 0.5 K on the temperature's cross-section, and every 1 K on the jet's
    // surface (the air speed's boundary), which they cross as the jet warms up.
    s.volumes[1].contours = ContourSettings{"", 0.5, 0.0, 1.5, {1.0, 1.0, 1.0, 0.9}};
    s.volumes[0].mode = RenderMode::Boundary;
    s.volumes[0].contours = ContourSettings{"temperature", 1.0, 0.0, 2.0, {0.1, 0.1, 0.1, 1.0}};
    return s;
}

Scene transientScene(const fs::path& folder) {
    Scene s = scene(folder);
    s.name = "Ventilated room: the first minutes after the person sits down";
    for (VolumeLayer& layer : s.volumes) layer.file = folder / "room_transient.vdb";
    // The temperature a minute behind the air speed: the cross-section shows how the room stood
    // when the plume above it was a minute younger.
    s.volumes[1].time.offset = transient::kTemperatureOffset;
    s.time.current = -transient::kTemperatureOffset;
    s.time.interpolation = TimeInterpolation::Linear;
    // 12 s of video at 10 frames/s: the scene time runs from 60 s (the temperature at 0 s) to the
    // last step, 270 s.
    Animation animation;
    animation.fps = 10;
    animation.duration = 12.0;
    animation.frameCount = 120;
    animation.time = {{0.0, -transient::kTemperatureOffset}, {12.0, transient::stepTime(transient::kSteps - 1)}};
    s.animation = animation;
    return s;
}

fs::path write(const fs::path& folder) {
    fs::create_directories(folder);
    writeObj(buildMesh(), folder / "room.obj");
    const Volume velocity = airVelocity();
    const Volume temp = temperature();
    const Volume* volumes[] = {&velocity, &temp};
    importers::writeVdb(folder / "room_cfd.vdb", volumes, "bauvox samples: ventilated room (analytic model)");
    const fs::path sceneFile = folder / "scene.json";
    writeSceneFile(scene(fs::absolute(folder)), sceneFile);
    writeSceneFile(derivedScene(fs::absolute(folder)), folder / "scene-derived.json");
    writeSceneFile(gradientScene(fs::absolute(folder)), folder / "scene-gradient.json");
    writeSceneFile(contoursScene(fs::absolute(folder)), folder / "scene-contours.json");
    const Volume velocitySeries = transient::airVelocity();
    const Volume temperatureSeries = transient::temperature();
    const Volume* series[] = {&velocitySeries, &temperatureSeries};
    importers::writeVdb(folder / "room_transient.vdb", series, "bauvox samples: ventilated room, transient (analytic model)");
    writeSceneFile(transientScene(fs::absolute(folder)), folder / "scene-transient.json");
    return sceneFile;
}

}  // namespace bauvox::samples::ventilated_room

namespace bauvox::samples {

std::vector<SampleInfo> availableSamples() {
    return {{"ventilated-room", "a ventilated room with a seated person: air velocity and temperature, steady and in its first minutes"},
            {"concrete-specimen", "a concrete test specimen with rebar and pipes: georadar and ultrasound, registered by control points"},
            {"daylit-house", "a two-storey house cut open: the daylight factor under an overcast sky in every room"}};
}

std::vector<std::filesystem::path> writeSamples(const std::filesystem::path& directory) {
    return {ventilated_room::write(directory / "ventilated-room"),
            concrete_specimen::write(directory / "concrete-specimen"), daylit_house::write(directory / "daylit-house")};
}

}  // namespace bauvox::samples
