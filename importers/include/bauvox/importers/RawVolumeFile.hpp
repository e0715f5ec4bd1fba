#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::importers {

/// The JSON sidecar that describes a headerless raw data file (instrument exports): the escape
/// hatch for data no other reader knows. Keys and defaults are in docs/formats.md.
struct RawSidecar {
    /// The data file, resolved against the sidecar's folder.
    std::filesystem::path dataFile;
    Dims3 dims{0, 0, 0};
    ScalarType scalarType = ScalarType::Float32;
    /// Byte order of multi-byte samples.
    bool bigEndian = false;
    /// "raw" (as in memory) or "gzip" (one zlib or gzip stream of the raw bytes).
    std::string encoding = "raw";
    glm::dvec3 spacing{1.0};
    glm::dvec3 origin{0.0};
    /// Columns are the i, j, k axis directions.
    glm::dmat3 direction{1.0};
    /// Bytes skipped at the start of the data file.
    std::uint64_t headerOffset = 0;
    /// Steps stored one after another.
    std::size_t timeSteps = 1;
    /// Time of each step in seconds (empty, or one per step).
    std::vector<double> times;
    std::string name;
    std::string unit;
};

/// Parses a sidecar strictly (unknown keys, wrong types and missing required keys are errors
/// naming the key). @throws FileError naming @p sidecar.
RawSidecar readRawSidecar(const std::filesystem::path& sidecar);

/// The sidecar of @p dataFile: `<dataFile>.json` (scan.raw.json), else `<stem>.json` (scan.json)
/// beside it; nullopt if neither exists.
std::optional<std::filesystem::path> findRawSidecar(const std::filesystem::path& dataFile);

/// Options for readRawVolume.
struct RawReadOptions {
    /// Read only this time step; nullopt: all.
    std::optional<std::size_t> timeStep;
    /// Reports progress; returning false cancels with Cancelled.
    ProgressCallback progress;
};

/// Reads a raw volume. @p file is either the sidecar (a JSON file with `"bauvox_raw": 1`) or the
/// data file, whose sidecar is then found with findRawSidecar. The data file must hold exactly
/// header_offset + the samples (more bytes are an error too, as they suggest wrong dims).
/// @throws FileError (no sidecar, bad sidecar, data file too short or too long); Cancelled.
std::shared_ptr<Volume> readRawVolume(const std::filesystem::path& file, const RawReadOptions& options = {});

}  // namespace bauvox::importers
