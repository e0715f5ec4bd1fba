// libFuzzer harness: NRRD headers (attached data; detached ones name data.raw etc.).
#include "FuzzSupport.hpp"
#include "bauvox/importers/NrrdFile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return bauvox::fuzz::fuzzFile(data, size, ".nrrd", [](const auto& file) { bauvox::importers::readNrrd(file); });
}
