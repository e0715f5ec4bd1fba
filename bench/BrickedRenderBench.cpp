// Benchmark (not a test): drawing a layer from bricks against one dense texture. Per case and mode,
// the first frame (upload included, the program compiled before) and the median of the next
// frames, headless; prints one Markdown row per case and way (dense, bricked).
//
// Cases: ball-N: an N^3 float32 volume of one ball (radius N / 4) in a constant background, so most
// bricks are uniform; noise-N: N^3 of values that vary everywhere (every brick stored); sparse-E:P:
// an OpenVDB float grid of balls (radius E / 64) covering P % of an E^3 box, read with
// readVdbBricked and drawn from its bricks only (there is no dense way).
//
// usage: bricked_render_bench [WORK_DIR] [--size N] [--frames K] [CASES...]
//        (default: ball-128 noise-128 ball-256 noise-256 sparse-1024:1 sparse-4096:0.01)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>

#include "BenchSupport.hpp"
#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/render/EglContext.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/GlRenderer.hpp"

namespace fs = std::filesystem;
using namespace bauvox;
using namespace bauvox::render;

using bauvox::bench::median;
using bauvox::bench::msSince;

namespace {

using Clock = std::chrono::steady_clock;


/// An N^3 float32 volume over the box [-1, 1]^3, value f(p).
template <class F> std::shared_ptr<Volume> field(std::uint64_t n, F&& f) {
    auto v = std::make_shared<Volume>(Dims3{n, n, n}, ScalarType::Float32);
    const double h = 2.0 / static_cast<double>(n - 1);
    v->setSpacing(glm::dvec3(h));
    v->setOrigin(glm::dvec3(-1.0));
    auto values = v->mutableValues<float>();
    for (std::uint64_t z = 0; z < n; ++z)
        for (std::uint64_t y = 0; y < n; ++y)
            for (std::uint64_t x = 0; x < n; ++x) {
                const glm::dvec3 p = glm::dvec3(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)) * h - 1.0;
                values[v->linearIndex(x, y, z)] = static_cast<float>(f(p));
            }
    v->setName("bench");
    return v;
}

/// A grid of balls of radius extent / 64 at random centres until @p share of extent^3 is active,
/// the first two in opposite corners; values 1 at a centre falling to 0.2 at the rim.
openvdb::FloatGrid::Ptr sparseGrid(int extent, double share) {
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("density");
    const int radius = std::max(4, extent / 64);
    std::mt19937 random(14);
    std::uniform_int_distribution<int> centre(radius, extent - 1 - radius);
    auto accessor = grid->getAccessor();
    const double target = share * std::pow(static_cast<double>(extent), 3.0);
    for (int ball = 0; ball < 2 || static_cast<double>(grid->tree().activeVoxelCount()) < target; ++ball) {
        const int corner = ball == 0 ? radius : extent - 1 - radius;
        const openvdb::Coord c = ball < 2 ? openvdb::Coord(corner, corner, corner) : openvdb::Coord(centre(random), centre(random), centre(random));
        for (int z = -radius; z <= radius; ++z)
            for (int y = -radius; y <= radius; ++y)
                for (int x = -radius; x <= radius; ++x) {
                    const int r2 = x * x + y * y + z * z;
                    if (r2 <= radius * radius) accessor.setValueOn(c.offsetBy(x, y, z), 1.0f - 0.8f * static_cast<float>(r2) / static_cast<float>(radius * radius));
                }
    }
    return grid;
}

/// A one-layer scene over @p volume in @p mode, seen from outside its box corner.
SceneData scene(std::shared_ptr<const Volume> volume, RenderMode mode, int size, double step) {
    SceneData s;
    VolumeLayer layer;
    layer.name = "bench";
    layer.mode = mode;
    layer.valueRange = std::array<double, 2>{0.0, 1.0};
    if (mode == RenderMode::Cloud) {
        layer.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.15, 0.0}, {1.0, 0.6}});
        layer.cloud = CloudSettings{false, 0.0};
    }
    s.scene.volumes.push_back(layer);
    s.volumes.push_back(std::move(volume));
    s.scene.render.width = s.scene.render.height = size;
    s.scene.render.stepSize = step;
    return s;
}

struct Timing {
    double firstMs = 0.0, frameMs = 0.0;
    std::uint64_t gpuBytes = 0;
};

/// The first frame's time with the program already compiled: one frame, the textures dropped (a
/// bricking change and back), then the timed first frame uploads them again.
Timing time(GlRenderer& renderer, const FrameSetup& frame, int frames) {
    Timing t;
    renderer.render(frame);
    renderer.readImage();
    const Bricking way = renderer.lastBricked().at(0) && !frame.layers[0].bricks ? Bricking::Always : Bricking::WhereNeeded;
    renderer.setBricking(way == Bricking::Always ? Bricking::WhereNeeded : Bricking::Always);
    renderer.setBricking(way);
    auto start = Clock::now();
    renderer.render(frame);
    renderer.readImage();
    t.firstMs = msSince(start);
    t.gpuBytes = renderer.residentVolumeBytes();
    std::vector<double> ms;
    for (int k = 0; k < frames; ++k) {
        start = Clock::now();
        renderer.render(frame);
        renderer.readImage();
        ms.push_back(msSince(start));
    }
    t.frameMs = median(ms);
    return t;
}

void row(const std::string& what, const std::string& way, RenderMode mode, const Timing& t, std::uint64_t boxVoxels) {
    std::printf("| %s | %s | %s | %.0f | %.1f | %.0f | %.1f | %.2f |\n", what.c_str(), way.c_str(), std::string(renderModeName(mode)).c_str(), t.firstMs,
                t.frameMs, std::max(0.0, t.firstMs - t.frameMs), static_cast<double>(t.gpuBytes) / (1 << 20),
                static_cast<double>(t.gpuBytes) / (static_cast<double>(boxVoxels) * 4.0));
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    fs::path work = fs::temp_directory_path() / "bauvox-bricked-render-bench";
    int size = 256, frames = 5;
    std::vector<std::string> cases;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--size" && i + 1 < argc) size = std::atoi(argv[++i]);
        else if (a == "--frames" && i + 1 < argc) frames = std::atoi(argv[++i]);
        else if (i == 1 && a.rfind("ball-", 0) != 0 && a.rfind("noise-", 0) != 0 && a.rfind("sparse-", 0) != 0) work = a;
        else cases.push_back(a);
    }
    if (cases.empty()) cases = {"ball-128", "noise-128", "ball-256", "noise-256", "sparse-1024:1", "sparse-4096:0.01"};
    fs::create_directories(work);
    openvdb::initialize();
    EglContext context;
    std::printf("%s, %d x %d, median of %d frames\n\n", context.description().c_str(), size, size, frames);
    std::printf("| case | way | mode | first frame ms | frame ms | upload ms (first - frame) | GPU MiB | GPU / dense box |\n");
    std::printf("|---|---|---|---:|---:|---:|---:|---:|\n");
    for (const std::string& c : cases) {
        try {
            if (c.rfind("sparse-", 0) == 0) {
                const auto colon = c.find(':');
                const int extent = std::atoi(c.substr(7, colon - 7).c_str());
                const double percent = std::atof(c.substr(colon + 1).c_str());
                const fs::path file = work / ("sparse_" + std::to_string(extent) + ".vdb");
                {
                    openvdb::io::File out(file.string());
                    out.write({sparseGrid(extent, percent / 100.0)});
                }
                const auto read = Clock::now();
                importers::VdbReadOptions options;
                options.grid = "density";
                const std::shared_ptr<const BrickedVolume> bricks = importers::readVdbBricked(file, options);
                const double readMs = msSince(read);
                fs::remove(file);
                const Dims3& d = bricks->dims();
                const double extentM = static_cast<double>(d[0]);
                for (RenderMode mode : {RenderMode::Maximum, RenderMode::Cloud}) {
                    GlRenderer renderer;
                    SceneData s = scene(std::make_shared<const Volume>(Dims3{2, 2, 2}, ScalarType::Float32), mode, size, 0.5);  // half a voxel
                    s.scene.camera = Camera{};
                    s.scene.camera->position = glm::dvec3(-0.6, -0.9, 1.6) * extentM;
                    s.scene.camera->target = glm::dvec3(0.5 * extentM);
                    s.scene.camera->farPlane = 4.0 * extentM;
                    FrameSetup f = prepareFrame(s);
                    drawFromBricks(f, 0, bricks);
                    row(c + " (" + std::to_string(bricks->storedBrickCount()) + " bricks, read " + std::to_string(static_cast<int>(readMs)) + " ms)",
                        "bricks only", mode, time(renderer, f, frames), d[0] * d[1] * d[2]);
                }
                continue;
            }
            const bool noise = c.rfind("noise-", 0) == 0;
            const std::uint64_t n = static_cast<std::uint64_t>(std::atoi(c.substr(c.find('-') + 1).c_str()));
            const auto volume = noise ? field(n, [](const glm::dvec3& p) { return 0.5 + 0.25 * std::sin(9.0 * p.x) * std::cos(7.0 * p.y) + 0.2 * std::sin(11.0 * p.z); })
                                      : field(n, [](const glm::dvec3& p) { return std::max(0.0, 1.0 - 2.0 * glm::length(p - glm::dvec3(0.1, -0.1, 0.05))); });
            for (RenderMode mode : {RenderMode::Maximum, RenderMode::Cloud}) {
                for (Bricking way : {Bricking::WhereNeeded, Bricking::Always}) {
                    GlRenderer renderer;
                    renderer.setBricking(way);
                    SceneData s = scene(volume, mode, size, 0.0);
                    const FrameSetup f = prepareFrame(s);
                    row(c, way == Bricking::Always ? "bricked" : "dense", mode, time(renderer, f, frames), volume->voxelCount());
                }
            }
        } catch (const Error& e) {
            std::printf("| %s | error: %s |\n", c.c_str(), e.what());
        }
    }
    return 0;
}
