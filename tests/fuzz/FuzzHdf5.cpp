// libFuzzer harness: HDF5 files through readVolume (Fluent CFF detection, then HDF5), Fluent's
// zone topology and a zone-filtered read, the tree walk and the dataset reader (libhdf5 parses the
// bytes).
#include "FuzzSupport.hpp"
#include "bauvox/importers/FluentCffFile.hpp"
#include "bauvox/importers/Hdf5File.hpp"
#include "bauvox/importers/VolumeReader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return bauvox::fuzz::fuzzFile(data, size, ".h5", [](const auto& file) {
        try {
            bauvox::importers::readVolume(file);  // through the registry: Fluent CFF detection first
        } catch (const bauvox::Error&) {
        }
        if (bauvox::importers::isFluentCff(file)) {
            try {
                const auto zones = bauvox::importers::listFluentZones(file);
                bauvox::importers::readFluentCff(file, {.field = "", .spacing = 0.0, .progress = {}, .interpolation = {}, .box = {}, .timeStep = 0,
                                                        .zones = {zones.front().name}});
            } catch (const bauvox::Error&) {
            }
        }
        const auto tree = bauvox::importers::listHdf5(file);
        for (const auto& d : tree.datasets) {
            try {
                bauvox::importers::readHdf5(file, {.dataset = d.path, .timeStep = std::nullopt, .progress = {}});
            } catch (const bauvox::Error&) {
            }
        }
    });
}
