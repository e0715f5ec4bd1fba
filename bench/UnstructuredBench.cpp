// Benchmark (not a test): VTK's reading time beside bauvox's resampling time on the shared CFD
// files, and a synthetic 1-million-cell mesh onto 256^3 samples. Prints medians in Markdown.
//
// usage: unstructured_bench [SHARED_DATA_DIR] [RUNS]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <stdlib.h>

#include "BenchSupport.hpp"
#include "bauvox/importers/UnstructuredFile.hpp"
#include "bauvox/importers/UnstructuredResampler.hpp"

namespace fs = std::filesystem;
using namespace bauvox;
using namespace bauvox::importers;

using bauvox::bench::median;
using bauvox::bench::seconds;

namespace {

/// n^3 unit hexahedra, or each cube as 6 tetrahedra, with a linear point field "f".
UnstructuredMesh gridMesh(int n, bool tetrahedra) {
    UnstructuredMesh mesh;
    auto id = [n](int i, int j, int k) { return static_cast<std::uint64_t>(i + (n + 1) * (j + (n + 1) * k)); };
    for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) mesh.points.push_back(glm::dvec3(i, j, k));
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const std::uint64_t c[8] = {id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
                                            id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
                if (!tetrahedra) {
                    mesh.addCell(CellShape::Hexahedron, c, 8);
                    continue;
                }
                const int paths[6][2] = {{1, 2}, {1, 5}, {3, 2}, {3, 7}, {4, 5}, {4, 7}};
                for (const auto& p : paths) mesh.addCell(CellShape::Tetra, {c[0], c[p[0]], c[p[1]], c[6]});
            }
    UnstructuredField f{"f", FieldLocation::Point, 1, {{}}};
    for (const glm::dvec3& p : mesh.points) f.steps[0].push_back(static_cast<float>(p.x + 2 * p.y - p.z));
    mesh.fields.push_back(f);
    return mesh;
}

}  // namespace

int main(int argc, char** argv) {
    const fs::path data = argc > 1 ? fs::path(argv[1]) : fs::path("../shared/data");
    const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 7;
    std::printf("%u hardware threads, %d runs, medians\n\n", std::thread::hardware_concurrency(), runs);
    std::printf("| file | cells | VTK read (s) | resample (s) | samples | samples/s |\n|---|---|---|---|---|---|\n");
    // The hotRoom's three foamToVTK files as a .vtk.series (links in a temporary folder: the shared
    // data's own series names its files wrongly, docs/formats.md).
    std::string folder = (fs::temp_directory_path() / "bauvox-series-bench-XXXXXX").string();
    if (!::mkdtemp(folder.data())) {
        std::perror("mkdtemp");
        return 1;
    }
    const fs::path seriesDir(folder);
    for (const char* t : {"0", "500", "1000"}) {
        const std::string name = std::string("hotroom_") + t + ".vtk";
        fs::create_symlink(fs::absolute(data / "cfd/openfoam_hotroom/VTK" / name), seriesDir / name);
    }
    std::ofstream(seriesDir / "hotroom.vtk.series") << R"({"file-series-version":"1.0","files":[{"name":"hotroom_0.vtk","time":0},)"
                                                    << R"({"name":"hotroom_500.vtk","time":500},{"name":"hotroom_1000.vtk","time":1000}]})";
    for (const std::string name : {"cfd/openfoam_hotroom", "cfd/openfoam_hotroom/VTK/hotroom_1000.vtk", "hotroom.vtk.series (3 times)", "cfd/kitchen.vtk",
                                   "cfd/office.binary.vtk"}) {
        const fs::path file = name.starts_with("hotroom.vtk.series") ? seriesDir / "hotroom.vtk.series" : data / name;
        std::vector<double> reads, resamples;
        UnstructuredMesh mesh;
        UnstructuredResampleResult result;
        for (int r = 0; r < runs; ++r) {
            reads.push_back(seconds([&] { mesh = readUnstructuredMesh(file); }));
            resamples.push_back(seconds([&] { result = resampleUnstructured(mesh, {}); }));
        }
        const double samples = static_cast<double>(result.volume->voxelCount() * result.volume->timeStepCount());
        std::printf("| %s | %zu | %.3f | %.3f | %.0f (%llu x %llu x %llu x %zu) | %.3g |\n", name.c_str(), mesh.cellCount(), median(reads), median(resamples),
                    samples, static_cast<unsigned long long>(result.volume->dims()[0]), static_cast<unsigned long long>(result.volume->dims()[1]),
                    static_cast<unsigned long long>(result.volume->dims()[2]), result.volume->timeStepCount(), samples / median(resamples));
    }
    std::printf("\n| synthetic mesh | cells | interpolation | resample onto 256^3 (s) | samples/s |\n|---|---|---|---|---|\n");
    for (const bool tets : {false, true}) {
        const UnstructuredMesh mesh = gridMesh(tets ? 55 : 100, tets);
        for (const CellInterpolation mode : {CellInterpolation::Cell, CellInterpolation::Point}) {
            UnstructuredResampleOptions options;
            options.interpolation = mode;
            options.samplesAlongLongestAxis = 256;
            std::vector<double> times;
            UnstructuredResampleResult result;
            for (int r = 0; r < std::min(runs, 3); ++r) times.push_back(seconds([&] { result = resampleUnstructured(mesh, options); }));
            std::printf("| %s | %zu | %s | %.2f | %.3g |\n", tets ? "tetrahedra" : "hexahedra", mesh.cellCount(),
                        std::string(cellInterpolationName(mode)).c_str(), median(times),
                        static_cast<double>(result.volume->voxelCount()) / median(times));
        }
    }
    fs::remove_all(seriesDir);
    return 0;
}
