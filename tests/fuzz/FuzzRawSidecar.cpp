// libFuzzer harness: raw-volume JSON sidecars (naming data.raw and friends).
#include "FuzzSupport.hpp"
#include "bauvox/importers/RawVolumeFile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return bauvox::fuzz::fuzzFile(data, size, ".json", [](const auto& file) { bauvox::importers::readRawVolume(file); });
}
