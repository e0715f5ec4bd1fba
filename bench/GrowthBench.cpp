// Benchmark (not a test): how the cost of a layer grows with its data (issue 14, "How cost grows with
// the data"; docs/performance.md). Per case it makes one volume, draws it headless in a fixed set of
// modes at a fixed size and camera, and prints one Markdown row per case and mode: how the layer was
// stored (dense texture or bricks), the first frame (upload and mode preparation; the programs were
// compiled before on a 160^3 volume of the same field, type and way), the median frame, GPU bytes
// resident, CPU bytes stored, the nominal samples per second, the share of the box's samples along
// the rays where the layer is not empty (and, for sparse grids, in stored bricks), and how many
// pixels differ from the background (a case with a mode that draws only background fails).
//
// The field (dense and corridor cases): in units of the volume's shortest side s (p = voxel / (s - 1),
// so [0, 1]^3 for a cube, [0, 10] x [0, 1] x [0, 1] for the 3000 x 300 x 300 corridor), eight
// Gaussian blobs (sigma 0.06-0.12, peak 0.55-1) per unit cube, repeated along the long axis,
// modulated by 0.8 + 0.2 sin sin sin (a ripple of 5-7 periods per unit), clamped to [0, 1], values
// below 0.02 set to 0 (so the space between blobs is exactly empty and its bricks uniform). From the
// bench's camera 17 % of the samples along the rays are above the cloud transfer function's
// transparent range (0.15), the blobs filling the middle of the box: skipping is neither trivial
// nor impossible, and the field is the same at every resolution, so only the voxel count grows.
// uint8 cases store round(255 f).
// Sparse cases: an OpenVDB float grid of balls (radius extent / 64, 1 at the centre falling to 0.2
// at the rim) covering P % of an E^3 box, read with readVdbBricked and drawn from its bricks only.
//
// usage: growth_bench [--size N] [--frames K] [--modes maximum,cloud,boundary] [--work DIR]
//                     [--png DIR] [--export DIR] CASES...
//   a case: dense-N-uint8, dense-N-float32, corridor-uint8, corridor-float32 (3000 x 300 x 300),
//   sparse-E:P (e.g. sparse-1024:1). --export writes each dense/corridor case as a raw volume and a
//   JSON description (camera, transfer functions, step) for bench/growth_vtk.py.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>
#include <openvdb/openvdb.h>

#include "BenchSupport.hpp"
#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/Image.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/render/EglContext.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/GlRenderer.hpp"
#include "bauvox/render/RayStatistics.hpp"

namespace fs = std::filesystem;
using namespace bauvox;
using namespace bauvox::render;

using bauvox::bench::median;
using bauvox::bench::msSince;

namespace {

using Clock = std::chrono::steady_clock;


/// The cloud mode's transfer function: transparent up to 0.15 of the value range (what "empty" means
/// in the non-empty share).
constexpr double kTransparentBelow = 0.15;
/// The boundary mode's threshold, a share of the value range.
constexpr double kThreshold = 0.5;
/// Field values below this are 0 (the Gaussians' tails), in both types.
constexpr double kZeroBelow = 0.02;
constexpr glm::dvec3 kBackground{0.08, 0.08, 0.12};
constexpr double kFovY = 30.0;

/// The blobs of one unit cube: centre, sigma, peak.
struct Blob {
    glm::dvec3 centre;
    double sigma, peak;
};

std::vector<Blob> blobs() {
    std::mt19937 random(14);
    std::uniform_real_distribution<double> at(0.18, 0.82), sigma(0.06, 0.12), peak(0.55, 1.0);
    std::vector<Blob> b(8);
    for (Blob& blob : b) {
        blob.centre = glm::dvec3(at(random), at(random), at(random));
        blob.sigma = sigma(random);
        blob.peak = peak(random);
    }
    return b;
}

/// The field described at the top, on @p dims voxels of @p type, spacing 1, origin 0. Separable: per
/// blob and axis a table of the Gaussian factor, so a 1024^3 volume takes seconds, not minutes.
std::shared_ptr<Volume> field(const Dims3& dims, ScalarType type) {
    auto v = std::make_shared<Volume>(dims, type);
    v->setName("growth");
    const double s = static_cast<double>(std::min({dims[0], dims[1], dims[2]}) - 1);
    const std::vector<Blob> unit = blobs();
    std::vector<Blob> all;
    const auto repeats = static_cast<int>(std::ceil(static_cast<double>(dims[0] - 1) / s - 1e-9));
    for (int k = 0; k < std::max(1, repeats); ++k)
        for (Blob b : unit) {
            b.centre.x += k;
            all.push_back(b);
        }
    const std::array<double, 3> frequency{5.0, 6.0, 7.0};
    // tables[axis][blob][i]: the blob's factor along the axis (peak folded into x); ripple[axis][i].
    std::array<std::vector<std::vector<double>>, 3> tables;
    std::array<std::vector<double>, 3> ripple;
    for (int a = 0; a < 3; ++a) {
        const std::uint64_t n = dims[static_cast<std::size_t>(a)];
        ripple[static_cast<std::size_t>(a)].resize(n);
        for (std::uint64_t i = 0; i < n; ++i) ripple[static_cast<std::size_t>(a)][i] = std::sin(2.0 * std::numbers::pi * frequency[static_cast<std::size_t>(a)] * static_cast<double>(i) / s);
        for (const Blob& b : all) {
            std::vector<double> t(n);
            for (std::uint64_t i = 0; i < n; ++i) {
                const double d = static_cast<double>(i) / s - b.centre[a];
                t[i] = std::exp(-d * d / (2.0 * b.sigma * b.sigma)) * (a == 0 ? b.peak : 1.0);
            }
            tables[static_cast<std::size_t>(a)].push_back(std::move(t));
        }
    }
    std::vector<double> line(dims[0]);
    for (std::uint64_t z = 0; z < dims[2]; ++z)
        for (std::uint64_t y = 0; y < dims[1]; ++y) {
            std::fill(line.begin(), line.end(), 0.0);
            for (std::size_t b = 0; b < all.size(); ++b) {
                const double yz = tables[1][b][y] * tables[2][b][z];
                if (yz < 1e-6) continue;
                const std::vector<double>& tx = tables[0][b];
                for (std::uint64_t x = 0; x < dims[0]; ++x) line[x] += tx[x] * yz;
            }
            const std::uint64_t row = v->linearIndex(0, y, z);
            for (std::uint64_t x = 0; x < dims[0]; ++x) {
                double f = std::clamp(line[x] * (0.8 + 0.2 * ripple[0][x] * ripple[1][y] * ripple[2][z]), 0.0, 1.0);
                if (f < kZeroBelow) f = 0.0;  // the tails: exactly empty, so far bricks are uniform
                if (type == ScalarType::UInt8) v->mutableValues<std::uint8_t>()[row + x] = static_cast<std::uint8_t>(std::lround(255.0 * f));
                else v->mutableValues<float>()[row + x] = static_cast<float>(f);
            }
        }
    return v;
}

/// Balls of radius extent / 64 until @p share of extent^3 is active (the first two in opposite
/// corners, so the box is the whole extent), values 1 at a centre falling to 0.2 at the rim; leaves
/// filled directly (one probe per 8^3 leaf).
openvdb::FloatGrid::Ptr sparseGrid(int extent, double share) {
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("density");
    const int radius = std::max(4, extent / 64);
    const int r2max = radius * radius;
    std::mt19937 random(14);
    std::uniform_int_distribution<int> centre(radius, extent - 1 - radius);
    auto accessor = grid->getAccessor();
    const double target = share * std::pow(static_cast<double>(extent), 3.0);
    double active = 0.0;  // counted here: the tree's activeVoxelCount() walks every leaf, per ball
    for (int ball = 0; ball < 2 || active < target; ++ball) {
        const int corner = ball == 0 ? radius : extent - 1 - radius;
        const openvdb::Coord c = ball < 2 ? openvdb::Coord(corner, corner, corner) : openvdb::Coord(centre(random), centre(random), centre(random));
        for (int lz = (c.z() - radius) & ~7; lz <= c.z() + radius; lz += 8)
            for (int ly = (c.y() - radius) & ~7; ly <= c.y() + radius; ly += 8)
                for (int lx = (c.x() - radius) & ~7; lx <= c.x() + radius; lx += 8) {
                    openvdb::FloatTree::LeafNodeType* leaf = nullptr;
                    for (int z = lz; z < lz + 8; ++z)
                        for (int y = ly; y < ly + 8; ++y)
                            for (int x = lx; x < lx + 8; ++x) {
                                const int dx = x - c.x(), dy = y - c.y(), dz = z - c.z();
                                const int r2 = dx * dx + dy * dy + dz * dz;
                                if (r2 > r2max) continue;
                                if (!leaf) leaf = accessor.touchLeaf(openvdb::Coord(lx, ly, lz));
                                const openvdb::Coord xyz(x, y, z);
                                if (!leaf->isValueOn(xyz)) active += 1.0;
                                leaf->setValueOn(xyz, 1.0f - 0.8f * static_cast<float>(r2) / static_cast<float>(r2max));
                            }
                }
    }
    return grid;
}

/// One layer of the case in @p mode over value range @p range, with the bench's camera: from the
/// south-west, above, at a distance that frames the box's bounding sphere.
SceneData scene(std::shared_ptr<const Volume> volume, RenderMode mode, std::array<double, 2> range, const glm::dvec3& lo,
                const glm::dvec3& hi, int size) {
    SceneData s;
    VolumeLayer layer;
    layer.name = "growth";
    layer.mode = mode;
    layer.valueRange = range;
    if (mode == RenderMode::Cloud) {
        layer.transferFunction.setOpacityKnots({{0.0, 0.0}, {kTransparentBelow, 0.0}, {1.0, 0.6}});
        layer.cloud = CloudSettings{false, 1.0};  // opacity per voxel of path (spacing 1)
    }
    if (mode == RenderMode::Boundary) layer.surface.threshold = range[0] + kThreshold * (range[1] - range[0]);
    s.scene.volumes.push_back(layer);
    s.volumes.push_back(std::move(volume));
    s.scene.render.width = s.scene.render.height = size;
    s.scene.render.stepSize = 0.5;  // half a voxel
    s.scene.render.background = kBackground;
    const glm::dvec3 centre = 0.5 * (lo + hi);
    const double radius = 0.5 * glm::length(hi - lo);
    const double distance = 1.05 * radius / std::sin(0.5 * kFovY * std::numbers::pi / 180.0);
    Camera camera;
    camera.target = centre;
    camera.position = centre + distance * glm::normalize(glm::dvec3(-0.6, -0.9, 0.7));
    camera.up = glm::dvec3(0.0, 0.0, 1.0);
    camera.fovYDegrees = kFovY;
    camera.nearPlane = std::max(1e-3 * distance, distance - 1.1 * radius);
    camera.farPlane = distance + 1.1 * radius;
    s.scene.camera = camera;
    return s;
}

/// A value lookup in continuous index space (nearest voxel for dense volumes, the bricks' trilinear
/// sample for bricked ones), normalised to the value range.
using Lookup = std::function<double(const glm::dvec3&)>;

/// The share of the samples inside the box (every 4th pixel's ray, step 0.5 voxels) whose value is
/// above the cloud's transparent range: the samples that are not empty space.
/// @p inStored (may be null): whether a sample lies in a stored brick; @p storedShare gets the share
/// of the samples that do.
double nonEmptyShare(const FrameSetup& frame, const Dims3& dims, const glm::dvec3& origin, const Lookup& normalised,
                     const std::function<bool(const glm::dvec3&)>& inStored, double& storedShare) {
    const glm::dmat4 inverse = glm::inverse(glm::dmat4(frame.viewProjection));
    const glm::dvec3 hi = glm::dvec3(static_cast<double>(dims[0] - 1), static_cast<double>(dims[1] - 1), static_cast<double>(dims[2] - 1));
    std::uint64_t inside = 0, nonEmpty = 0, stored = 0;
    for (int py = 2; py < frame.height; py += 4)
        for (int px = 2; px < frame.width; px += 4) {
            const double nx = 2.0 * (px + 0.5) / frame.width - 1.0, ny = 1.0 - 2.0 * (py + 0.5) / frame.height;
            const glm::dvec4 a = inverse * glm::dvec4(nx, ny, -1.0, 1.0), b = inverse * glm::dvec4(nx, ny, 1.0, 1.0);
            const glm::dvec3 p0 = glm::dvec3(a) / a.w - origin, p1 = glm::dvec3(b) / b.w - origin;
            const glm::dvec3 dir = glm::normalize(p1 - p0);
            double t0 = 0.0, t1 = glm::length(p1 - p0);
            for (int k = 0; k < 3; ++k) {
                if (std::abs(dir[k]) < 1e-12) {
                    if (p0[k] < 0.0 || p0[k] > hi[k]) t1 = -1.0;
                    continue;
                }
                double ta = (0.0 - p0[k]) / dir[k], tb = (hi[k] - p0[k]) / dir[k];
                if (ta > tb) std::swap(ta, tb);
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
            }
            for (double t = t0; t < t1; t += 0.5) {
                ++inside;
                if (normalised(p0 + t * dir) > kTransparentBelow) ++nonEmpty;
                if (inStored && inStored(p0 + t * dir)) ++stored;
            }
        }
    storedShare = inside ? static_cast<double>(stored) / static_cast<double>(inside) : 0.0;
    return inside ? static_cast<double>(nonEmpty) / static_cast<double>(inside) : 0.0;
}

/// Pixels whose colour differs from the background by more than 3 of 255 in a channel.
std::uint64_t coveredPixels(const Image& image) {
    std::uint64_t n = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const std::uint8_t* p = image.pixel(x, y);
            for (int c = 0; c < 3; ++c)
                if (std::abs(static_cast<int>(p[c]) - static_cast<int>(std::lround(255.0 * kBackground[c]))) > 3) {
                    ++n;
                    break;
                }
        }
    return n;
}

struct Options {
    int size = 256, frames = 3;
    std::vector<RenderMode> modes{RenderMode::Maximum, RenderMode::Cloud, RenderMode::Boundary};
    fs::path work = fs::temp_directory_path() / "bauvox-growth-bench";
    fs::path png, exportDir;
};

/// What a case is made of: the dense volume, or the bricks of a sparse grid.
struct Case {
    std::string name;
    std::shared_ptr<const Volume> volume;
    std::shared_ptr<const BrickedVolume> bricks;
    std::array<double, 3> extent{};
    glm::dvec3 origin{0.0};
    std::array<double, 2> range{0.0, 1.0};
    double makeMs = 0.0;
    std::uint64_t cpuBytes = 0;
};

Case makeCase(const std::string& name, const Options& options) {
    Case c;
    c.name = name;
    const auto start = Clock::now();
    if (name.rfind("sparse-", 0) == 0) {
        const auto colon = name.find(':');
        if (colon == std::string::npos) throw Error("growth_bench: case \"" + name + "\": want sparse-EXTENT:PERCENT");
        const int extent = std::atoi(name.substr(7, colon - 7).c_str());
        const double percent = std::atof(name.substr(colon + 1).c_str());
        if (extent < 64 || percent <= 0.0 || percent > 50.0) throw Error("growth_bench: case \"" + name + "\": extent >= 64 and percent in (0, 50] wanted");
        fs::create_directories(options.work);
        const fs::path file = options.work / ("growth_" + std::to_string(extent) + ".vdb");
        {
            openvdb::io::File out(file.string());
            out.setCompression(openvdb::io::COMPRESS_ACTIVE_MASK);
            out.write({sparseGrid(extent, percent / 100.0)});
        }
        importers::VdbReadOptions read;
        read.grid = "density";
        c.bricks = importers::readVdbBricked(file, read);
        fs::remove(file);
        const Dims3& d = c.bricks->dims();
        c.extent = {static_cast<double>(d[0]), static_cast<double>(d[1]), static_cast<double>(d[2])};
        c.origin = c.bricks->origin();
        c.cpuBytes = c.bricks->storedBytes();
    } else {
        Dims3 dims;
        std::string typeName;
        if (name.rfind("corridor-", 0) == 0) {
            dims = {3000, 300, 300};
            typeName = name.substr(9);
        } else if (name.rfind("dense-", 0) == 0) {
            const auto dash = name.find('-', 6);
            if (dash == std::string::npos) throw Error("growth_bench: case \"" + name + "\": want dense-N-TYPE");
            const auto n = static_cast<std::uint64_t>(std::atoll(name.substr(6, dash - 6).c_str()));
            if (n < 16) throw Error("growth_bench: case \"" + name + "\": N >= 16 wanted");
            dims = {n, n, n};
            typeName = name.substr(dash + 1);
        } else {
            throw Error("growth_bench: unknown case \"" + name + "\" (dense-N-TYPE, corridor-TYPE, sparse-E:P)");
        }
        ScalarType type;
        if (typeName == "uint8") type = ScalarType::UInt8;
        else if (typeName == "float32") type = ScalarType::Float32;
        else throw Error("growth_bench: case \"" + name + "\": type uint8 or float32 wanted, not \"" + typeName + "\"");
        c.volume = field(dims, type);
        c.extent = {static_cast<double>(dims[0]), static_cast<double>(dims[1]), static_cast<double>(dims[2])};
        c.range = type == ScalarType::UInt8 ? std::array<double, 2>{0.0, 255.0} : std::array<double, 2>{0.0, 1.0};
        c.cpuBytes = c.volume->voxelCount() * scalarSize(type);
    }
    c.makeMs = msSince(start);
    return c;
}

/// The case's layers in every mode, for bench/growth_vtk.py: the raw volume (x fastest, little
/// endian) and one JSON file with the geometry, camera, step and transfer functions.
void exportCase(const Case& c, const Options& options) {
    fs::create_directories(options.exportDir);
    const std::string raw = c.name + ".raw";
    {
        std::ofstream out(options.exportDir / raw, std::ios::binary);
        const auto bytes = c.volume->bytes();
        out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
        if (!out) throw Error((options.exportDir / raw).string() + ": cannot write the exported volume");
    }
    nlohmann::ordered_json j;
    j["case"] = c.name;
    j["raw"] = raw;
    j["dims"] = {c.volume->dims()[0], c.volume->dims()[1], c.volume->dims()[2]};
    j["scalar_type"] = std::string(scalarTypeName(c.volume->scalarType()));
    j["spacing"] = {1.0, 1.0, 1.0};
    j["origin"] = {0.0, 0.0, 0.0};
    j["size"] = {options.size, options.size};
    j["step"] = 0.5;
    j["background"] = {kBackground.x, kBackground.y, kBackground.z};
    j["value_range"] = c.range;
    j["transparent_below"] = kTransparentBelow;
    j["threshold"] = c.range[0] + kThreshold * (c.range[1] - c.range[0]);
    const SceneData s = scene(c.volume, RenderMode::Cloud, c.range, glm::dvec3(0.0), glm::dvec3(c.extent[0] - 1, c.extent[1] - 1, c.extent[2] - 1), options.size);
    const Camera& cam = *s.scene.camera;
    j["camera"] = {{"position", {cam.position.x, cam.position.y, cam.position.z}},
                   {"target", {cam.target.x, cam.target.y, cam.target.z}},
                   {"up", {cam.up.x, cam.up.y, cam.up.z}},
                   {"fov_y_deg", cam.fovYDegrees},
                   {"near", cam.nearPlane},
                   {"far", cam.farPlane}};
    nlohmann::json colour = nlohmann::json::array();
    for (const ColourKnot& k : s.scene.volumes[0].transferFunction.colourKnots()) colour.push_back({k.position, k.rgb.r, k.rgb.g, k.rgb.b});
    j["colour"] = colour;
    j["cloud_opacity"] = {{0.0, 0.0}, {kTransparentBelow, 0.0}, {1.0, 0.6}};
    j["cloud_reference_step"] = 1.0;
    std::ofstream(options.exportDir / (c.name + ".json")) << j.dump(1) << "\n";
}

/// Draws @p c in every mode with one renderer: first a small volume of the same field, type and way
/// in each mode (the programs compiled, the same skipping variants chosen), then per mode the first
/// frame and the median of the next frames. @p forceBricks draws a volume that would fit one
/// texture from bricks. Sets @p bricked to whether the layer goes to bricks (before drawing it).
void run(const Case& c, const Options& options, bool forceBricks, bool& bricked) {
    GlRenderer renderer;
    renderer.setPartIdsEnabled(false);
    const bool bricksOnly = c.bricks != nullptr;
    const bool wide = !bricksOnly && std::max({c.extent[0], c.extent[1], c.extent[2]}) > renderer.max3dTextureSize();
    bricked = bricksOnly || wide || forceBricks;
    renderer.setBricking(bricked ? Bricking::Always : Bricking::WhereNeeded);
    const ScalarType type = bricksOnly ? c.bricks->scalarType() : c.volume->scalarType();
    const glm::dvec3 lo = c.origin, hi = c.origin + glm::dvec3(c.extent[0] - 1, c.extent[1] - 1, c.extent[2] - 1);
    {
        const auto small = field(Dims3{160, 160, 160}, type);  // over the 2 Mi voxels from which maximum skips
        for (RenderMode mode : options.modes) {
            const SceneData s = scene(small, mode, c.range, glm::dvec3(0.0), glm::dvec3(159.0), options.size);
            renderer.render(prepareFrame(s));
            renderer.readImage();
        }
    }
    Lookup lookup;
    if (bricksOnly) lookup = [&](const glm::dvec3& q) { return c.bricks->sampleIndex(q); };
    else
        lookup = [&](const glm::dvec3& q) {
            const auto at = [](double v, std::uint64_t n) { return static_cast<std::uint64_t>(std::clamp(std::lround(v), 0L, static_cast<long>(n) - 1)); };
            const Dims3& d = c.volume->dims();
            return (c.volume->valueAt(at(q.x, d[0]), at(q.y, d[1]), at(q.z, d[2])) - c.range[0]) / (c.range[1] - c.range[0]);
        };
    double share = -1.0, storedShare = 0.0;  // the same in every mode: computed at the first
    int empty = 0;
    for (RenderMode mode : options.modes) {
        // Sparse cases: the layer's volume is a placeholder, replaced by the bricks.
        SceneData s = scene(bricksOnly ? std::make_shared<const Volume>(Dims3{2, 2, 2}, ScalarType::Float32) : c.volume, mode, c.range, lo, hi, options.size);
        FrameSetup frame = prepareFrame(s);
        if (bricksOnly) drawFromBricks(frame, 0, c.bricks);
        auto start = Clock::now();
        renderer.render(frame);
        Image image = renderer.readImage();
        const double firstMs = msSince(start);
        std::vector<double> ms;
        for (int k = 0; k < options.frames; ++k) {
            start = Clock::now();
            renderer.render(frame);
            image = renderer.readImage();
            ms.push_back(msSince(start));
        }
        const double frameMs = median(ms);
        const std::uint64_t samples = countRaySamples(frame, renderer.readDistances());
        if (share < 0.0) {
            std::function<bool(const glm::dvec3&)> inStored;
            if (bricksOnly)
                inStored = [&](const glm::dvec3& q) {
                    const auto brick = [](double v) { return static_cast<std::uint64_t>(std::max(0.0, v) / static_cast<double>(kBrickSize)); };
                    const Dims3& g = c.bricks->brickGrid();
                    const std::uint64_t bx = std::min(brick(q.x), g[0] - 1), by = std::min(brick(q.y), g[1] - 1), bz = std::min(brick(q.z), g[2] - 1);
                    return BrickedVolume::isStored(c.bricks->pageTable()[c.bricks->brickIndex(bx, by, bz)]);
                };
            share = nonEmptyShare(frame, bricksOnly ? c.bricks->dims() : c.volume->dims(), c.origin, lookup, inStored, storedShare);
        }
        const std::uint64_t covered = coveredPixels(image);
        if (covered == 0) ++empty;
        const std::string mname(renderModeName(mode));
        if (!options.png.empty()) {
            fs::create_directories(options.png);
            writePng(image, options.png / (c.name + "_" + mname + ".png"));
        }
        const std::vector<bool> drawn = renderer.lastBricked();
        std::string way = bricksOnly ? "bricks only" : (!drawn.empty() && drawn[0] ? "bricked" : "dense");
        if (bricksOnly) {
            char text[96];
            std::snprintf(text, sizeof text, " (%zu bricks, %.0f %% of the samples in them)", c.bricks->storedBrickCount(), 100.0 * storedShare);
            way += text;
        }
        std::printf("| %s | %s | %s | %.0f | %.0f | %.1f | %.0f | %.1f | %.1f | %.1f | %.3f | %.1f | %llu |\n", c.name.c_str(), way.c_str(), mname.c_str(),
                    c.makeMs, firstMs, frameMs, std::max(0.0, firstMs - frameMs), static_cast<double>(renderer.residentVolumeBytes()) / (1 << 20),
                    static_cast<double>(c.cpuBytes) / (1 << 20), static_cast<double>(samples) / (frameMs * 1e-3) / 1e6, share,
                    static_cast<double>(samples) * share / (frameMs * 1e-3) / 1e6, static_cast<unsigned long long>(covered));
        std::fflush(stdout);
    }
    if (empty) throw Error("growth_bench: case \"" + c.name + "\": " + std::to_string(empty) + " mode(s) drew nothing but background");
}

RenderMode modeFromName(const std::string& name) {
    if (name == "maximum") return RenderMode::Maximum;
    if (name == "cloud") return RenderMode::Cloud;
    if (name == "boundary") return RenderMode::Boundary;
    throw Error("growth_bench: --modes: \"" + name + "\" is not one of maximum, cloud, boundary");
}

}  // namespace

int main(int argc, char** argv) {
    Options options;
    std::vector<std::string> cases;
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            const bool more = i + 1 < argc;
            if (a == "--size" && more) options.size = std::atoi(argv[++i]);
            else if (a == "--frames" && more) options.frames = std::atoi(argv[++i]);
            else if (a == "--work" && more) options.work = argv[++i];
            else if (a == "--png" && more) options.png = argv[++i];
            else if (a == "--export" && more) options.exportDir = argv[++i];
            else if (a == "--modes" && more) {
                options.modes.clear();
                std::stringstream list(argv[++i]);
                for (std::string m; std::getline(list, m, ',');) options.modes.push_back(modeFromName(m));
            } else if (a.rfind("--", 0) == 0) throw Error("growth_bench: unknown option " + a);
            else cases.push_back(a);
        }
        if (options.size < 16 || options.frames < 1 || options.modes.empty()) throw Error("growth_bench: --size >= 16, --frames >= 1 and a mode wanted");
    } catch (const Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    }
    if (cases.empty()) cases = {"dense-128-uint8", "dense-128-float32", "dense-256-uint8", "dense-256-float32"};
    openvdb::initialize();
    EglContext context;
    std::printf("%s, %d x %d, step 0.5 voxel, first frame then the median of %d frames\n\n", context.description().c_str(), options.size, options.size,
                options.frames);
    std::printf("| case | stored as | mode | make ms | first frame ms | frame ms | upload ms (first - frame) | GPU MiB | CPU MiB | Msamples/s | non-empty share | non-empty Msamples/s | covered pixels |\n");
    std::printf("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    int failures = 0;
    for (const std::string& name : cases) {
        std::string made;  // what a failed case had made, for its error row
        try {
            const Case c = makeCase(name, options);
            if (c.bricks) made = " (" + std::to_string(c.bricks->storedBrickCount()) + " bricks, " + std::to_string(c.cpuBytes >> 20) + " MiB stored)";
            if (!options.exportDir.empty() && c.volume) exportCase(c, options);
            bool bricked = false;
            try {
                run(c, options, false, bricked);
            } catch (const Error& e) {
                // A dense texture the driver refuses (llvmpipe: none over 2 GiB) is drawn from bricks.
                if (bricked) throw;
                std::printf("| %s | dense: %s | | | | | | | | | | | |\n", name.c_str(), e.what());
                std::fflush(stdout);
                run(c, options, true, bricked);
            }
        } catch (const Error& e) {
            std::printf("| %s%s | error: %s | | | | | | | | | | | |\n", name.c_str(), made.c_str(), e.what());
            std::fflush(stdout);
            ++failures;
        }
    }
    return failures ? 1 : 0;
}
