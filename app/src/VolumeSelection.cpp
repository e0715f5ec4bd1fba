#include "VolumeSelection.hpp"

namespace bauvox::app {

VolumeSelection parseVolumeSelection(Arguments& args) {
    VolumeSelection s;
    for (const char* option : {"dataset", "grid", "array"}) {
        if (auto value = args.option(option)) {
            if (!s.empty()) throw UsageError("give only one of --dataset, --grid and --array");
            if (value->empty()) throw UsageError(std::string("--") + option + " needs a non-empty value");
            s = {option, *value};
        }
    }
    return s;
}

std::string selectionFor(const importers::VolumeImporter& importer, const VolumeSelection& selection) {
    if (selection.empty()) return {};
    const std::string_view wanted = importer.selector();
    if (wanted.empty()) {
        throw UsageError(std::string(importer.displayName()) + " files hold one volume; --" + selection.option + " does not apply");
    }
    if (wanted != selection.option) {
        throw UsageError("--" + selection.option + " does not apply to " + std::string(importer.displayName()) +
                         " files; they take --" + std::string(wanted));
    }
    return selection.value;
}

}  // namespace bauvox::app
