// Writes the binary seeds of the HDF5 and OpenVDB harnesses (small files from bauvox's writers,
// and, for HDF5, a chunked compressed dataset and a numbered series) into the folder given.
#include <cstdio>
#include <filesystem>

#include "bauvox/core/Volume.hpp"
#include "bauvox/importers/Hdf5File.hpp"
#include "bauvox/importers/VdbFile.hpp"

using namespace bauvox;

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: fuzz_make_seeds HDF5_DIR VDB_DIR\n");
        return 2;
    }
    const std::filesystem::path h5 = argv[1], vdb = argv[2];
    std::filesystem::create_directories(h5);
    std::filesystem::create_directories(vdb);
    Volume small({4, 3, 2}, ScalarType::Int16);
    for (std::size_t i = 0; i < 24; ++i) small.mutableValues<std::int16_t>()[i] = static_cast<std::int16_t>(i * 11 - 40);
    small.setName("small");
    small.setSpacing({0.5, 0.25, 2.0});
    Volume series({3, 2, 2}, ScalarType::Float32, 3);
    for (std::size_t s = 0; s < 3; ++s) {
        for (std::size_t i = 0; i < 12; ++i) series.mutableValues<float>(s)[i] = static_cast<float>(s * 100 + i) * 0.5f;
    }
    series.setName("series");
    series.setTimes({0.0, 1.0, 2.0});
    const Volume* one[] = {&small};
    const Volume* both[] = {&small, &series};
    importers::writeHdf5(h5 / "small.h5", one, "seed");
    importers::writeHdf5(h5 / "series.h5", both, "seed");
    importers::writeVdb(vdb / "small.vdb", one, "seed");
    importers::writeVdb(vdb / "series.vdb", both, "seed");
    return 0;
}
