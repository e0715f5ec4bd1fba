// libFuzzer harness: OpenVDB files through bauvox's grid listing and reader (libopenvdb parses the bytes).
#include "FuzzSupport.hpp"
#include "bauvox/importers/VdbFile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return bauvox::fuzz::fuzzFile(data, size, ".vdb", [](const auto& file) {
        for (const auto& g : bauvox::importers::listVdbGrids(file)) {
            try {
                bauvox::importers::readVdb(file, g.name);
            } catch (const bauvox::Error&) {
            }
        }
    });
}
