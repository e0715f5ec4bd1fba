// Benchmark (not a test): sparse OpenVDB grids read into bricks (readVdbBricked) against the size
// of their dense box. Each case is a float grid of balls (radius extent / 16, values rising from the
// centre, so no brick inside a ball is uniform) placed at random in an extent^3 box until the active
// voxels reach the case's share. Prints one Markdown row per case.
//
// usage: bricked_vdb_bench [WORK_DIR] [CASES...]   (a case is EXTENT:PERCENT, e.g. 1024:1 4096:1;
//        WORK_DIR holds the generated .vdb files, deleted after each case; add "dense" as a case to
//        also time readVdb's dense read where its box fits the memory cap)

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

namespace fs = std::filesystem;
using namespace bauvox;
using namespace bauvox::importers;

using bauvox::bench::seconds;

namespace {

double gib(double bytes) { return bytes / (1024.0 * 1024.0 * 1024.0); }

/// Balls of radius extent / 16 until the active voxel count reaches @p share of extent^3: the first
/// two in opposite corners (so the active box is the whole extent), the others at random centres
/// (fully inside the box). Leaves are filled directly (one probe per 8^3 leaf).
openvdb::FloatGrid::Ptr sparseGrid(int extent, double share, std::uint32_t seed) {
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("density");
    const int radius = extent / 16;
    const double target = share * std::pow(static_cast<double>(extent), 3.0);
    std::mt19937 random(seed);
    std::uniform_int_distribution<int> centre(radius, extent - 1 - radius);
    auto accessor = grid->getAccessor();
    for (int ball = 0; ball < 2 || static_cast<double>(grid->tree().activeVoxelCount()) < target; ++ball) {
        const int corner = ball == 0 ? radius : extent - 1 - radius;
        const openvdb::Coord c = ball < 2 ? openvdb::Coord(corner, corner, corner) : openvdb::Coord(centre(random), centre(random), centre(random));
        const int r2max = radius * radius;
        for (int lz = (c.z() - radius) & ~7; lz <= c.z() + radius; lz += 8) {
            for (int ly = (c.y() - radius) & ~7; ly <= c.y() + radius; ly += 8) {
                for (int lx = (c.x() - radius) & ~7; lx <= c.x() + radius; lx += 8) {
                    openvdb::FloatTree::LeafNodeType* leaf = nullptr;
                    for (int z = lz; z < lz + 8; ++z) {
                        for (int y = ly; y < ly + 8; ++y) {
                            for (int x = lx; x < lx + 8; ++x) {
                                const int dx = x - c.x(), dy = y - c.y(), dz = z - c.z();
                                const int r2 = dx * dx + dy * dy + dz * dz;
                                if (r2 > r2max) continue;
                                if (!leaf) leaf = accessor.touchLeaf(openvdb::Coord(lx, ly, lz));
                                leaf->setValueOn(openvdb::Coord(x, y, z), 1.0f - static_cast<float>(r2) / static_cast<float>(r2max));
                            }
                        }
                    }
                }
            }
        }
    }
    return grid;
}

}  // namespace

int main(int argc, char** argv) {
    const fs::path work = argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path() / "bauvox-bricked-bench";
    std::vector<std::string> cases;
    bool dense = false;
    for (int i = 2; i < argc; ++i) {
        if (std::string(argv[i]) == "dense") dense = true;
        else cases.emplace_back(argv[i]);
    }
    if (cases.empty()) cases = {"1024:1", "1024:10", "4096:0.1", "4096:1"};
    fs::create_directories(work);
    openvdb::initialize();
    std::printf("| extent | active | active voxels | dense box GiB | generate s | write s | read + brick s | stored bricks | stored GiB | stored / box | stored / active float32 | dense read s |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const std::string& c : cases) {
        const auto colon = c.find(':');
        const int extent = std::atoi(c.substr(0, colon).c_str());
        const double percent = std::atof(c.substr(colon + 1).c_str());
        openvdb::FloatGrid::Ptr grid;
        const double generate = seconds([&] { grid = sparseGrid(extent, percent / 100.0, 14); });
        const auto active = static_cast<double>(grid->tree().activeVoxelCount());
        const openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
        const double boxVoxels = static_cast<double>(box.dim()[0]) * box.dim()[1] * box.dim()[2];
        const fs::path file = work / ("sparse_" + std::to_string(extent) + ".vdb");
        const double write = seconds([&] {
            openvdb::io::File out(file.string());
            out.setCompression(openvdb::io::COMPRESS_ACTIVE_MASK);  // fast to read back: the bricking is what is timed
            out.write({grid});
            out.close();
        });
        grid.reset();
        std::shared_ptr<BrickedVolume> bricked;
        const double read = seconds([&] { bricked = readVdbBricked(file, VdbReadOptions{.grid = "density", .timeStep = std::nullopt, .progress = {}}); });
        const auto stored = static_cast<double>(bricked->storedBytes());
        const std::size_t bricks = bricked->storedBrickCount();
        bricked.reset();
        std::string denseRead = "-";
        if (dense) {
            try {
                const double t = seconds([&] { readVdb(file, "density"); });
                char text[32];
                std::snprintf(text, sizeof text, "%.1f", t);
                denseRead = text;
            } catch (const Error& e) {
                denseRead = "refused";
            }
        }
        std::printf("| %d^3 | %g %% | %.0f | %.2f | %.1f | %.1f | %.1f | %zu | %.3f | %.3f | %.2f | %s |\n", extent, percent, active,
                    gib(boxVoxels * 4.0), generate, write, read, bricks, gib(stored), stored / (boxVoxels * 4.0), stored / (active * 4.0),
                    denseRead.c_str());
        std::fflush(stdout);
        fs::remove(file);
    }
    return 0;
}
