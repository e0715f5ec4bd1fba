// libFuzzer harness: IFC STEP files through the header check, IFC++'s parser and its geometry
// converter (the seeds are the small shared IFC files, see scripts/fuzz.sh).
#include "FuzzSupport.hpp"
#include "bauvox/importers/IfcModel.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return bauvox::fuzz::fuzzFile(data, size, ".ifc", [](const auto& file) { bauvox::importers::loadIfcModel(file); });
}
