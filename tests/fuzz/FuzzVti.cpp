// libFuzzer harness: VTK XML ImageData files (inline, appended, base64, zlib).
#include "FuzzSupport.hpp"
#include "bauvox/importers/VtkFile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return bauvox::fuzz::fuzzFile(data, size, ".vti", [](const auto& file) {
        const auto arrays = bauvox::importers::listVtkArrays(file);
        bauvox::importers::readVti(file);
        if (arrays.size() > 1) bauvox::importers::readVti(file, {.array = arrays.back().name, .maxUpsampling = 4, .progress = {}});
    });
}
