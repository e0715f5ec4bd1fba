// The seed's non-destructive-testing example: "a concrete test specimen was created with a known
// interior structure ... then measured using two different non-destructive measuring instruments
// (an ultrasound tomography device and a georadar scanner)". The measurements are synthesised
// from the known interior with simple physical models (not a wave simulation): a georadar
// profile is the sum of Ricker wavelets reflected at every bar and pipe surface at the two-way
// travel time, weakened with distance and off the antenna's axis; the ultrasound reflectivity is
// a smooth shell around each inclusion plus speckle, sampled at irregular points. Both are then
// written in the instruments' own formats and frames and brought back through bauvox's
// importers, exactly as a user's files would be.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "bauvox/core/AtomicFile.hpp"
#include "bauvox/core/MeshBuilder.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/DztFile.hpp"
#include "bauvox/importers/MeasurementImport.hpp"
#include "bauvox/importers/PointCloudReader.hpp"
#include "bauvox/registration/ControlPointReader.hpp"
#include "bauvox/samples/Samples.hpp"

namespace bauvox::samples::concrete_specimen {

namespace fs = std::filesystem;

namespace {

// Georadar: a 2 GHz antenna, 512 samples over 8 ns, traces every 5 mm on lines 5 cm apart.
constexpr double kFrequencyGHz = 2.0;
constexpr std::size_t kSamples = 512;
constexpr double kWindowNs = 8.0;
constexpr double kDirectWaveNs = 0.35;
constexpr double kTraceSpacing = 0.005;
constexpr double kLineSpacing = 0.05;
constexpr double kLineStart = 0.02, kLineEnd = 0.98;  // along local x, 2 cm inside the edges
constexpr int kLines = 29;                              // local y = 0.05 ... 1.45
constexpr double kCountsPerUnit = 10000.0;

// Ultrasound: irregular points of the reconstruction, millimetres.
constexpr int kUltrasoundPoints = 60000;
constexpr double kUltrasoundDeadZoneMm = 15.0;  // the transducers see nothing this close

constexpr double kBarRadius = 0.008;  // 16 mm bars
constexpr double kGprThreshold = 0.55;  // of the display range: the georadar boundary surface
constexpr double kTopCover = 0.045;

/// Deterministic pseudo-random numbers (xorshift64*), the same on every platform.
class Random {
public:
    explicit Random(std::uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ULL + 1) {}
    double uniform() {
        state_ ^= state_ >> 12;
        state_ ^= state_ << 25;
        state_ ^= state_ >> 27;
        return static_cast<double>((state_ * 0x2545F4914F6CDD1DULL) >> 11) * 0x1.0p-53;
    }
    /// Standard normal by Box-Muller.
    double normal() {
        const double u = std::max(uniform(), 1e-300), v = uniform();
        return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
    }

private:
    std::uint64_t state_;
};

double ricker(double t, double centre) {
    const double a = std::numbers::pi * kFrequencyGHz * (t - centre);
    return (1.0 - 2.0 * a * a) * std::exp(-a * a);
}

/// Closest point to @p p on the segment a-b.
glm::dvec3 closestOnSegment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 ab = b - a;
    const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
    return a + t * ab;
}

glm::dvec3 transformPoint(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }

/// A trace recorded with the antenna at @p antenna (building coordinates, on the top face).
void synthesiseTrace(const glm::dvec3& antenna, const std::vector<Inclusion>& inside, double velocity, Random& random,
                     std::span<float> trace) {
    const double dt = kWindowNs / static_cast<double>(kSamples);
    std::vector<double> a(kSamples, 0.0);
    const auto addWavelet = [&](double centre, double amplitude) {
        const double halfWidth = 1.2 / kFrequencyGHz;  // the wavelet is negligible beyond this
        const auto first = static_cast<std::size_t>(std::max(0.0, (centre - halfWidth) / dt));
        const auto last = std::min(kSamples, static_cast<std::size_t>(std::max(0.0, (centre + halfWidth) / dt)) + 1);
        for (std::size_t s = first; s < last; ++s) a[s] += amplitude * ricker(static_cast<double>(s) * dt, centre);
    };
    addWavelet(kDirectWaveNs, 1.5);  // antenna coupling: the direct wave
    for (const Inclusion& inc : inside) {
        const glm::dvec3 c = closestOnSegment(antenna, inc.a, inc.b);
        const glm::dvec3 toward = c - antenna;
        const double range = glm::length(toward);
        const double surface = range - inc.radius;  // the wave reflects at the top of the bar
        const double cosine = -toward.z / range;   // off the antenna's axis the footprint fades
        if (cosine <= 0.0) continue;
        const double amplitude = inc.radarReflection * std::pow(cosine, 6.0) * 0.1 / (0.05 + surface) * std::exp(-3.0 * surface);
        addWavelet(kDirectWaveNs + 2.0 * surface / velocity, amplitude);
    }
    addWavelet(kDirectWaveNs + 2.0 * kThickness / velocity, -0.25);  // the bottom face (concrete -> air)
    for (std::size_t s = 0; s < kSamples; ++s) {
        trace[s] = static_cast<float>(kCountsPerUnit * (a[s] + 0.01 * random.normal()));
    }
}

/// Writes the survey's lines (zig-zag: odd lines scanned backwards) and survey.json.
fs::path writeGprSurvey(const fs::path& folder) {
    fs::create_directories(folder);
    const double velocity = importers::velocityFromPermittivity(kPermittivity);
    const glm::dmat4 toBuilding = gprToBuilding();
    const std::vector<Inclusion> inside = inclusions();
    Random random(1);
    importers::DztHeader header;
    header.samplesPerTrace = static_cast<std::uint32_t>(kSamples);
    header.rangeNs = kWindowNs;
    header.scansPerMetre = 1.0 / kTraceSpacing;
    header.scansPerSecond = 100.0;
    header.relativePermittivity = kPermittivity;
    header.antennas = {"2GHz"};
    header.created = "2024-05-02 10:00:00";
    const auto traces = static_cast<std::size_t>(std::llround((kLineEnd - kLineStart) / kTraceSpacing)) + 1;
    std::string lines;
    for (int line = 0; line < kLines; ++line) {
        const double y = kLineSpacing * (line + 1);
        const bool backwards = line % 2 == 1;
        importers::GprProfile profile;
        profile.samplesPerTrace = kSamples;
        profile.traceCount = traces;
        profile.amplitudes.resize(kSamples * traces);
        for (std::size_t t = 0; t < traces; ++t) {
            const double along = backwards ? kLineEnd - kTraceSpacing * static_cast<double>(t) : kLineStart + kTraceSpacing * static_cast<double>(t);
            synthesiseTrace(transformPoint(toBuilding, {along, y, 0.0}), inside, velocity, random, profile.trace(t));
        }
        char name[32];
        std::snprintf(name, sizeof name, "line_%02d.dzt", line);
        importers::writeDzt(folder / name, header, std::span<const importers::GprProfile>(&profile, 1));
        char entry[256];
        const double from = backwards ? kLineEnd : kLineStart, to = backwards ? kLineStart : kLineEnd;
        std::snprintf(entry, sizeof entry, "    {\"file\": \"%s\", \"start\": [%.3f, %.3f], \"end\": [%.3f, %.3f]}", name, from, y, to, y);
        lines += std::string(line ? ",\n" : "") + entry;
    }
    const fs::path survey = folder / "survey.json";
    writeFileAtomically(survey, [&](std::ostream& out) {
        out << "{\n  \"bauvox_gpr_survey\": 1,\n  \"name\": \"georadar\",\n"
               "  \"grid\": {\"along\": 0.005, \"across\": 0.025, \"depth\": 0.005, \"max_depth\": 0.32},\n"
               "  \"processing\": {\"time_zero\": \"auto\", \"dewow\": true, \"background_removal\": true,\n"
               "                 \"gain\": {\"type\": \"power\", \"exponent\": 0.5}, \"migration\": {\"aperture\": 0.12}, \"envelope\": true},\n"
               "  \"lines\": [\n" << lines << "\n  ]\n}\n";
    });
    return survey;
}

/// Reflectivity points of the ultrasound reconstruction in its millimetre frame.
PointCloud ultrasoundPoints() {
    const glm::dmat4 toBuilding = ultrasoundToBuilding();
    const std::vector<Inclusion> inside = inclusions();
    Random random(2);
    std::vector<glm::dvec3> positions;
    std::vector<double> reflectivity;
    for (int i = 0; i < kUltrasoundPoints; ++i) {
        const glm::dvec3 local{1000.0 * kLength * random.uniform(), 1000.0 * kWidth * random.uniform(),
                               kUltrasoundDeadZoneMm + (1000.0 * kThickness - kUltrasoundDeadZoneMm) * random.uniform()};
        const glm::dvec3 p = transformPoint(toBuilding, local);
        double value = 0.0;
        for (const Inclusion& inc : inside) {
            const double shell = std::abs(glm::distance(p, closestOnSegment(p, inc.a, inc.b)) - inc.radius);
            value = std::max(value, inc.ultrasoundReflection * std::exp(-std::pow(shell / 0.015, 2.0)));
        }
        positions.push_back(local);
        reflectivity.push_back(value * std::exp(-0.002 * local.z) + 0.08 * random.uniform());
    }
    PointCloud cloud(std::move(positions));
    cloud.addField("reflectivity", std::move(reflectivity));
    return cloud;
}

/// The block's eight corners as control points, named by where they are ("NW-top"): exact in the
/// instrument frame that @p toBuilding maps from (its corners are @p size scaled by the frame's
/// unit), surveyed in the building with 1.5 mm of noise.
std::vector<ControlPoint> cornerControlPoints(const glm::dmat4& toBuilding, double unitsPerMetre, std::uint64_t seed) {
    const glm::dmat4 toLocal = glm::inverse(toBuilding);
    Random random(seed);
    std::vector<ControlPoint> points;
    for (int i = 0; i < 8; ++i) {
        const glm::dvec3 corner{kMinX + (i & 1 ? kLength : 0.0), kMinY + (i & 2 ? kWidth : 0.0), i & 4 ? 0.0 : kThickness};
        const std::string name = std::string(i & 2 ? "N" : "S") + (i & 1 ? "E" : "W") + (i & 4 ? "-bottom" : "-top");
        glm::dvec3 local = transformPoint(toLocal, corner);
        // The instrument's own grid is exact: round away the inverse's last bits.
        local = glm::round(local * (1e6 / unitsPerMetre)) * (unitsPerMetre / 1e6);
        const glm::dvec3 noise{random.normal(), random.normal(), random.normal()};
        points.push_back({name, local, corner + 0.0015 * noise});
    }
    return points;
}

std::array<double, 2> displayRange(const Volume& v, double lowQuantile, double highQuantile) {
    std::vector<float> finite;
    for (float x : v.values<float>()) {
        if (x == x) finite.push_back(x);
    }
    const auto at = [&](double q) {
        const auto k = static_cast<std::size_t>(q * static_cast<double>(finite.size() - 1));
        std::nth_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(k), finite.end());
        return static_cast<double>(finite[k]);
    };
    return {at(lowQuantile), at(highQuantile)};
}

}  // namespace

std::vector<Inclusion> inclusions() {
    std::vector<Inclusion> out;
    const double top = kThickness - kTopCover - kBarRadius;  // centre of the upper top bars
    for (int k = 0; k < 5; ++k) {
        const double y = kMinY + 0.1 + 0.2 * k;
        out.push_back({"Rebar-Top-X", {kMinX + 0.03, y, top}, {kMinX + kLength - 0.03, y, top}, kBarRadius, 1.0, 0.35});
    }
    for (int k = 0; k < 9; ++k) {
        const double x = kMinX + 0.15 + 0.15 * k;
        const double z = top - 2.0 * kBarRadius;
        out.push_back({"Rebar-Top-Y", {x, kMinY + 0.03, z}, {x, kMinY + kWidth - 0.03, z}, kBarRadius, 0.35, 0.35});
    }
    for (int k = 0; k < 5; ++k) {
        const double y = kMinY + 0.1 + 0.2 * k;
        out.push_back({"Rebar-Bottom-X", {kMinX + 0.03, y, 0.05}, {kMinX + kLength - 0.03, y, 0.05}, kBarRadius, 0.6, 0.3});
    }
    out.push_back({"Pipe-PVC", {kMinX + 0.62, kMinY, 0.15}, {kMinX + 0.62, kMinY + kWidth, 0.15}, 0.0375, -0.6, 1.0});
    out.push_back({"Pipe-Steel", {kMinX, kMinY + 0.20, 0.085}, {kMinX + kLength, kMinY + 0.80, 0.085}, 0.02, 1.0, 0.9});
    return out;
}

Mesh buildMesh() {
    MeshBuilder b;
    b.beginPart("Floor", {0.30f, 0.30f, 0.32f, 1.0f}, "IfcSlab");
    b.addBox({0.5f, 0.0f, -0.1f}, {5.0f, 4.0f, 0.0f});
    b.beginPart("Concrete-Block", {0.72f, 0.72f, 0.70f, 1.0f}, "IfcBuildingElementProxy");
    b.addBox({static_cast<float>(kMinX), static_cast<float>(kMinY), 0.0f},
             {static_cast<float>(kMinX + kLength), static_cast<float>(kMinY + kWidth), static_cast<float>(kThickness)});
    const glm::vec4 rust{0.62f, 0.33f, 0.20f, 1.0f};
    std::string current;
    for (const Inclusion& inc : inclusions()) {
        if (inc.name != current) {
            current = inc.name;
            const glm::vec4 colour = inc.name == "Pipe-PVC" ? glm::vec4(0.95f, 0.55f, 0.12f, 1.0f)
                                     : inc.name == "Pipe-Steel" ? glm::vec4(0.45f, 0.55f, 0.70f, 1.0f)
                                                                : rust;
            b.beginPart(inc.name, colour, inc.name.rfind("Pipe", 0) == 0 ? "IfcPipeSegment" : "IfcReinforcingBar");
        }
        b.addCylinder(glm::vec3(inc.a), glm::vec3(inc.b), static_cast<float>(inc.radius), inc.radius > 0.01 ? 32 : 12);
    }
    return b.build();
}

std::vector<ControlPoint> gprControlPoints() { return cornerControlPoints(gprToBuilding(), 1.0, 3); }

std::vector<ControlPoint> ultrasoundControlPoints() { return cornerControlPoints(ultrasoundToBuilding(), 1000.0, 4); }

glm::dmat4 gprToBuilding() {
    glm::dmat4 m(1.0);
    m[0] = glm::dvec4(0.0, -1.0, 0.0, 0.0);
    m[1] = glm::dvec4(1.0, 0.0, 0.0, 0.0);
    m[2] = glm::dvec4(0.0, 0.0, 1.0, 0.0);
    m[3] = glm::dvec4(kMinX, kMinY + kWidth, kThickness, 1.0);
    return m;
}

glm::dmat4 ultrasoundToBuilding() {
    glm::dmat4 m(1.0);
    m[0] = glm::dvec4(-0.001, 0.0, 0.0, 0.0);
    m[1] = glm::dvec4(0.0, 0.001, 0.0, 0.0);
    m[2] = glm::dvec4(0.0, 0.0, -0.001, 0.0);
    m[3] = glm::dvec4(kMinX + kLength, kMinY, kThickness, 1.0);
    return m;
}

Scene scene(const fs::path& folder, std::array<double, 2> gprRange, std::array<double, 2> ultrasoundRange) {
    Scene s;
    s.name = "Concrete test specimen";
    s.model = ModelSettings{folder / "specimen.obj", {"Concrete-Block"}};

    VolumeLayer gpr;
    gpr.name = "georadar";
    gpr.file = folder / "gpr.vdb";
    // The seed's "georadar boundary shader" and its "white rods": a lit surface where the
    // reflection amplitude crosses 55 % of the display range, enveloping each reflector.
    gpr.mode = RenderMode::Boundary;
    gpr.valueRange = gprRange;
    gpr.surface.threshold = gprRange[0] + kGprThreshold * (gprRange[1] - gprRange[0]);
    gpr.surface.material.colour = {0.95, 0.95, 0.97};
    // For switching to maximum: the same reflections as bright rods, nothing below the threshold.
    gpr.transferFunction = TransferFunction({{0.0, {0.55, 0.62, 0.75}}, {1.0, {1.0, 1.0, 1.0}}},
                                            {{0.0, 0.0}, {0.35, 0.0}, {0.6, 0.55}, {1.0, 0.95}});
    gpr.registration = LayerRegistration{RegistrationModel::Similarity, gprControlPoints()};
    s.volumes.push_back(gpr);

    VolumeLayer us;
    us.name = "ultrasound";
    us.file = folder / "ultrasound.vdb";
    us.mode = RenderMode::Maximum;
    us.valueRange = ultrasoundRange;
    us.transferFunction = TransferFunction::preset("jet");
    us.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.45, 0.0}, {0.75, 0.45}, {1.0, 0.8}});
    us.registration = LayerRegistration{RegistrationModel::Similarity, ultrasoundControlPoints()};
    s.volumes.push_back(us);

    Camera camera;
    camera.position = {1.45, 0.55, 1.35};
    camera.target = {2.75, 2.0, 0.12};
    camera.up = {0.0, 0.0, 1.0};
    camera.fovYDegrees = 42.0;
    camera.nearPlane = 0.05;
    camera.farPlane = 20.0;
    s.camera = camera;
    s.light.direction = {-0.3, -0.6, 0.75};
    s.light.ambient = 0.4;
    s.light.diffuse = 0.6;
    s.render.width = 800;
    s.render.height = 600;
    s.render.background = {0.10, 0.10, 0.12};
    return s;
}

fs::path write(const fs::path& folder) {
    fs::create_directories(folder);
    writeObj(buildMesh(), folder / "specimen.obj");

    // Georadar: the DZT lines and survey.json, then through the importer into gpr.vdb.
    const fs::path survey = writeGprSurvey(folder / "gpr");
    const importers::MeasurementImport gpr = importers::importMeasurementToVolumeFile(
        survey, {.file = folder / "gpr.vdb", .volumeName = {}, .source = "bauvox samples: concrete specimen, synthetic georadar survey gpr/survey.json"},
        {});

    // Ultrasound: irregular points in millimetres (PLY), resampled with the Gaussian kernel.
    importers::writePly(folder / "ultrasound.ply", ultrasoundPoints());
    importers::MeasurementImportOptions us;
    us.resample.field = "reflectivity";
    us.resample.kernel = importers::ResampleKernel::Gaussian;
    us.resample.voxelSize = 20.0;  // mm
    us.resample.radius = 40.0;
    const importers::MeasurementImport ultrasound = importers::importMeasurementToVolumeFile(
        folder / "ultrasound.ply",
        {.file = folder / "ultrasound.vdb", .volumeName = "ultrasound", .source = "bauvox samples: concrete specimen, synthetic ultrasound points ultrasound.ply"},
        us);

    // Control points at the block's corners, in each instrument's frame.
    registration::writeControlPointsCsv(folder / "gpr_control_points.csv", gprControlPoints());
    registration::writeControlPointsCsv(folder / "ultrasound_control_points.csv", ultrasoundControlPoints());

    const fs::path sceneFile = folder / "scene.json";
    writeSceneFile(scene(fs::absolute(folder), displayRange(*gpr.volume, 0.0, 0.998), displayRange(*ultrasound.volume, 0.0, 0.999)),
                   sceneFile);
    return sceneFile;
}

}  // namespace bauvox::samples::concrete_specimen
