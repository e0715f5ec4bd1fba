// Benchmark (not a test): 3-D Fluent CFF cases read by bauvox's own reader (HDF5, cells built from
// their faces) beside the resampling time, for a box of hexahedra and one of tetrahedra written in
// Fluent's layout by the tests' writer. Prints medians in Markdown.
//
// usage: fluent_bench [CUBES_PER_AXIS] [RUNS] [KEEP_FOLDER]
// (KEEP_FOLDER: the cases are written there and kept, to import or look at.)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "BenchSupport.hpp"
#include "FluentCffTestFiles.hpp"
#include "bauvox/importers/FluentCffFile.hpp"
#include "bauvox/importers/UnstructuredResampler.hpp"

namespace fs = std::filesystem;
using namespace bauvox;
using namespace bauvox::importers;

using bauvox::bench::median;
using bauvox::bench::seconds;

namespace {

}  // namespace

int main(int argc, char** argv) {
    const int n = argc > 1 ? std::max(2, std::atoi(argv[1])) : 60;
    const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
    const bool keep = argc > 3;
    const fs::path folder = keep ? fs::path(argv[3]) : fs::temp_directory_path() / ("bauvox-fluent-bench-" + std::to_string(getpid()));
    fs::create_directories(folder);
    std::printf("%u hardware threads, %d runs, medians\n\n", std::thread::hardware_concurrency(), runs);
    std::printf("| case | cells | faces | file MB | read (s) | resample onto 128^3, cell (s) | samples/s |\n|---|---|---|---|---|---|---|\n");
    for (const bool tets : {false, true}) {
        const int cubes = tets ? std::max(2, static_cast<int>(n / 1.82)) : n;  // about as many cells either way
        const test::fluent::Case c = test::fluent::boxCase(cubes, cubes, cubes, 1.0, tets ? test::fluent::BoxCells::Tetrahedra : test::fluent::BoxCells::Hexahedra);
        const std::string stem = tets ? "tets" : "hexes";
        test::fluent::write(c, test::fluent::linearFields(c), folder, stem);
        const double megabytes = static_cast<double>(fs::file_size(folder / (stem + ".cas.h5")) + fs::file_size(folder / (stem + ".dat.h5"))) / 1e6;
        std::vector<double> reads, resamples;
        std::size_t cells = 0;
        for (int r = 0; r < runs; ++r) {
            UnstructuredMesh mesh;
            reads.push_back(seconds([&] { mesh = readFluentMesh(folder / (stem + ".cas.h5")); }));
            cells = mesh.cellCount();
            UnstructuredResampleOptions options;
            options.field = "SV_T";
            options.samplesAlongLongestAxis = 128;
            resamples.push_back(seconds([&] { (void)resampleUnstructured(mesh, options); }));
        }
        const double samples = 128.0 * 128.0 * 128.0;
        std::printf("| %s | %zu | %zu | %.1f | %.2f | %.2f | %.3g |\n", tets ? "tetrahedra" : "hexahedra", cells, c.faces.size(), megabytes,
                    median(reads), median(resamples), samples / median(resamples));
    }
    if (!keep) fs::remove_all(folder);
    return 0;
}
