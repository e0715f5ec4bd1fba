// libFuzzer harness: the georadar survey.json parser (docs/georadar.md). Only the JSON is read:
// the line files it names are not in the fuzz folder, so planning the grid stops at the first one
// with a FileError, which is the expected kind.
#include "FuzzSupport.hpp"
#include "bauvox/importers/GprSurvey.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return bauvox::fuzz::fuzzFile(data, size, ".json", [](const auto& file) {
        const bauvox::importers::GprSurvey survey = bauvox::importers::readGprSurvey(file);
        bauvox::importers::planGprGrid(survey);
    });
}
