// Benchmark (not a test): one IFC file read in-process by IFC++ (loadIfcModel, what bauvox uses for
// .ifc) or by Assimp 5.2 (loadMeshThroughAssimp, which bauvox used before and keeps for OBJ, glTF,
// PLY, STL; IFC2x3 only), RUNS times. Prints one JSON line: the median and minimum wall time, the
// parts and triangles of the last read and the process's peak resident memory (one reader per
// process, so the peak is that reader's). bench/ifc_read_times.py runs it for docs/performance.md.
//
// usage: ifc_read_bench ifcpp|assimp FILE.ifc [RUNS]   (RUNS default 5)

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/resource.h>

#include "BenchSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/IfcModel.hpp"
#include "bauvox/importers/MeshImporter.hpp"

namespace fs = std::filesystem;
using namespace bauvox;

using bauvox::bench::median;
using bauvox::bench::seconds;

int main(int argc, char** argv) {
    if (argc < 3 || argc > 4 || (std::string(argv[1]) != "ifcpp" && std::string(argv[1]) != "assimp")) {
        std::fprintf(stderr, "usage: ifc_read_bench ifcpp|assimp FILE.ifc [RUNS]\n");
        return 2;
    }
    const bool assimp = std::string(argv[1]) == "assimp";
    const fs::path file = argv[2];
    const int runs = argc == 4 ? std::atoi(argv[3]) : 5;
    if (runs < 1 || runs > 1000) {
        std::fprintf(stderr, "ifc_read_bench: RUNS must be 1..1000\n");
        return 2;
    }
    std::vector<double> times;
    std::size_t parts = 0, triangles = 0;
    try {
        for (int i = 0; i < runs; ++i) {
            Mesh mesh;
            times.push_back(seconds([&] { mesh = assimp ? importers::loadMeshThroughAssimp(file) : importers::loadIfcModel(file).mesh; }));
            parts = mesh.parts.size();
            triangles = mesh.indices.size() / 3;
        }
    } catch (const Error& e) {
        std::fprintf(stderr, "ifc_read_bench: error: %s\n", e.what());
        return 1;
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::printf("{\"reader\": \"%s\", \"file\": \"%s\", \"runs\": %d, \"median_s\": %.4f, \"min_s\": %.4f, \"parts\": %zu, "
                "\"triangles\": %zu, \"peak_mib\": %.1f}\n",
                assimp ? "assimp" : "ifcpp", file.filename().string().c_str(), runs, median(times),
                *std::min_element(times.begin(), times.end()), parts, triangles, static_cast<double>(usage.ru_maxrss) / 1024.0);
    return 0;
}
