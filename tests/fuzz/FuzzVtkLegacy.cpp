// libFuzzer harness: legacy VTK files; the array listing and the default and a named array read.
#include "FuzzSupport.hpp"
#include "bauvox/importers/VtkFile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return bauvox::fuzz::fuzzFile(data, size, ".vtk", [](const auto& file) {
        const auto arrays = bauvox::importers::listVtkArrays(file);
        bauvox::importers::readVtkLegacy(file);
        if (arrays.size() > 1) {
            bauvox::importers::readVtkLegacy(file, {.array = arrays.back().name + "[1]", .maxUpsampling = 4, .progress = {}});
        }
    });
}
