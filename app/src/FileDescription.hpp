#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include "VolumeSelection.hpp"
#include "bauvox/core/Progress.hpp"

namespace bauvox::app {

/// What the user asked info to look at inside the file.
struct InfoRequest {
    VolumeSelection selection;
    ProgressCallback progress;
};

/// `bauvox info`'s description of @p file (docs/formats.md, "bauvox info"), made in the reader
/// process (the job `info`), or here when reads are trusted.
/// @throws UsageError for a volume option on a file that is not a volume; FileError, LimitError.
nlohmann::ordered_json describeFile(const std::filesystem::path& file, const InfoRequest& request);

}  // namespace bauvox::app
