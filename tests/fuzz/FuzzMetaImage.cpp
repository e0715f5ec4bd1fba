// libFuzzer harness: MetaImage headers (LOCAL data, or data.raw beside them).
#include "FuzzSupport.hpp"
#include "bauvox/importers/MetaImageFile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return bauvox::fuzz::fuzzFile(data, size, ".mha", [](const auto& file) { bauvox::importers::readMetaImage(file); });
}
