// `bauvox info FILE [--json]`: what a file holds (FileDescription.cpp makes the JSON object);
// the text output is the same object, laid out.

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "Arguments.hpp"
#include "Commands.hpp"
#include "FileDescription.hpp"
#include "ProgressBar.hpp"
#include "VolumeSelection.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/importers/ReaderProcess.hpp"

namespace bauvox::app {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr const char* kInfoHelp = R"(usage: bauvox info FILE [--json] [--dataset PATH | --grid NAME | --array NAME]

Says what a file holds: a volume (dims, spacing, origin, scalar type, value range, time steps, and
the grids / datasets / arrays to choose from), a point cloud (count, bounds, fields), a building
model (parts, triangles, bounds, storeys; for IFC also schema, units, classes and rooms), an HDF5 tree without a volume, a georadar profile (GSSI
DZT header and marks; gprMax receivers and components) or a georadar survey.json (its lines and
the grid `bauvox import` would make of them; docs/georadar.md).

  --json              print one JSON object (stable keys; see docs/formats.md)
  --dataset PATH      HDF5: the dataset (or numbered series group) to describe; gprMax output is
                      then described as the HDF5 volume it also is
  --grid NAME         OpenVDB: the grid
  --array NAME        VTK: the point-data array, Fluent: the cell field (NAME[k] for one component)
  --trusted           read FILE in this process, not in the limited reader process (for files you
                      trust; docs/design.md, "The reader process")
)";

/// JSON text of @p j; bytes of a file's names that are not UTF-8 become U+FFFD instead of an
/// exception.
std::string dumped(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

/// A string from a file, as the text output shows it: escaped (a name may hold control bytes).
std::string shown(const json& v) { return v.is_string() ? escapeForMessage(v.get<std::string>(), 200) : dumped(v); }

/// The text form: the JSON object's keys, one a line; lists of objects one entry a line.
void printText(const fs::path& file, const json& j) {
    std::printf("%s\n", file.string().c_str());
    for (const auto& [key, value] : j.items()) {
        if (value.is_array() && !value.empty() && value.front().is_object()) {
            std::printf("  %s (%zu):\n", key.c_str(), value.size());
            for (const json& e : value) {
                std::string line;
                for (const auto& [k, v] : e.items()) {
                    line += (line.empty() ? "" : ", ") + k + " " + shown(v);
                }
                std::printf("    - %s\n", line.c_str());
            }
        } else {
            std::printf("  %-12s %s\n", (key + ":").c_str(), shown(value).c_str());
        }
    }
}

}  // namespace

int runInfo(std::vector<std::string> raw) {
    Arguments args(std::move(raw));
    if (args.flag("help")) {
        std::fputs(kInfoHelp, stdout);
        return 0;
    }
    const bool asJson = args.flag("json");
    importers::setTrustedReads(args.flag("trusted"));
    InfoRequest request;
    request.selection = parseVolumeSelection(args);
    const fs::path file = args.positionals(1, "FILE argument")[0];
    ProgressBar bar(stderr, ProgressBar::interactive(stderr));
    request.progress = bar.callback();
    const json j = describeFile(file, request);
    bar.finish();
    if (asJson) std::printf("%s\n", dumped(j).c_str());
    else printText(file, j);
    return 0;
}

}  // namespace bauvox::app
