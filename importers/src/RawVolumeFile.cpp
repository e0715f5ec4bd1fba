#include "bauvox/importers/RawVolumeFile.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <set>
#include <string>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "Importers.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "io/Allocate.hpp"
#include "io/Compression.hpp"
#include "io/InputFile.hpp"
#include "io/TextParsing.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace io;

namespace {

constexpr std::uint64_t kMaxSidecarBytes = std::uint64_t{1} << 20;
constexpr const char* kMagicKey = "bauvox_raw";
/// nlohmann's messages are long (the position and what it expected): room for them.
constexpr std::size_t kJsonMessageCharacters = 300;

[[noreturn]] void fail(const fs::path& sidecar, const std::string& key, const std::string& reason) {
    throw FileError(sidecar, key.empty() ? reason : key + ": " + reason);
}

std::vector<double> finiteNumbers(const fs::path& sidecar, const json& doc, const char* key, std::size_t count) {
    const json& v = doc.at(key);
    if (!v.is_array() || v.size() != count) fail(sidecar, key, "must be an array of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (const json& e : v) {
        if (!e.is_number() || !std::isfinite(e.get<double>())) fail(sidecar, key, "must hold finite numbers");
        out.push_back(e.get<double>());
    }
    return out;
}

std::string text(const fs::path& sidecar, const json& doc, const char* key) {
    const json& v = doc.at(key);
    if (!v.is_string()) fail(sidecar, key, "must be a string");
    return v.get<std::string>();
}

std::uint64_t count(const fs::path& sidecar, const json& doc, const char* key) {
    const json& v = doc.at(key);
    if (!v.is_number_unsigned()) fail(sidecar, key, "must be a non-negative integer");
    return v.get<std::uint64_t>();
}

}  // namespace

RawSidecar readRawSidecar(const fs::path& sidecar) {
    InputFile in(sidecar);
    if (in.size() == 0) throw FileError(sidecar, "file is empty");
    if (in.size() > kMaxSidecarBytes) throw FileError(sidecar, "is larger than 1 MiB: not a raw-volume sidecar");
    const std::string content = in.readAll();
    json doc;
    try {
        doc = json::parse(content);
    } catch (const json::exception& e) {
        // A syntax error quotes the bytes it last read, raw; out_of_range (a number beyond a
        // double, "1e400") is no parse_error but the file's fault too.
        throw FileError(sidecar, "invalid JSON: " + escapeForMessage(e.what(), kJsonMessageCharacters));
    }
    if (!doc.is_object()) fail(sidecar, "", "must be a JSON object");
    static const std::set<std::string> known{kMagicKey, "data_file", "dims", "scalar_type", "endianness", "encoding",
                                             "spacing", "origin", "direction", "header_offset", "time_steps", "times",
                                             "name", "unit"};
    for (const auto& [key, value] : doc.items()) {
        if (known.count(key) == 0) fail(sidecar, key, "unknown key (see docs/formats.md)");
    }
    if (!doc.contains(kMagicKey) || !doc[kMagicKey].is_number_integer() || doc[kMagicKey].get<std::int64_t>() != 1) {
        fail(sidecar, kMagicKey, "must be present and 1 (this build reads version 1)");
    }
    RawSidecar s;
    if (doc.contains("data_file")) {
        const fs::path p(text(sidecar, doc, "data_file"));
        if (p.empty()) fail(sidecar, "data_file", "must not be empty");
        s.dataFile = p.is_absolute() ? p : folderOf(sidecar) / p;
    } else if (sidecar.extension() == ".json" && sidecar.stem().has_extension()) {
        s.dataFile = sidecar.parent_path() / sidecar.stem();  // scan.raw.json describes scan.raw
    } else {
        fail(sidecar, "data_file", "is required unless the sidecar is named <data file>.json");
    }
    if (!doc.contains("dims")) fail(sidecar, "dims", "is required");
    const json& dims = doc["dims"];
    if (!dims.is_array() || dims.size() < 1 || dims.size() > 3) fail(sidecar, "dims", "must be an array of 1 to 3 sizes");
    s.dims = {1, 1, 1};
    for (std::size_t a = 0; a < dims.size(); ++a) {
        if (!dims[a].is_number_unsigned() || dims[a].get<std::uint64_t>() == 0) fail(sidecar, "dims", "sizes must be integers >= 1");
        s.dims[a] = dims[a].get<std::uint64_t>();
    }
    if (!doc.contains("scalar_type")) fail(sidecar, "scalar_type", "is required");
    const std::string typeName = text(sidecar, doc, "scalar_type");
    const auto type = scalarTypeFromName(typeName);
    if (!type) fail(sidecar, "scalar_type", quoteForMessage(typeName) + " is not one of uint8, int8, uint16, int16, uint32, int32, float32, float64");
    s.scalarType = *type;
    if (doc.contains("endianness")) {
        const std::string e = text(sidecar, doc, "endianness");
        if (e != "little" && e != "big") fail(sidecar, "endianness", "must be \"little\" or \"big\"");
        s.bigEndian = e == "big";
    }
    if (doc.contains("encoding")) {
        s.encoding = text(sidecar, doc, "encoding");
        if (s.encoding != "raw" && s.encoding != "gzip") fail(sidecar, "encoding", "must be \"raw\" or \"gzip\"");
    }
    if (doc.contains("spacing")) {
        const auto v = finiteNumbers(sidecar, doc, "spacing", 3);
        if (v[0] <= 0 || v[1] <= 0 || v[2] <= 0) fail(sidecar, "spacing", "must be positive");
        s.spacing = {v[0], v[1], v[2]};
    }
    if (doc.contains("origin")) {
        const auto v = finiteNumbers(sidecar, doc, "origin", 3);
        s.origin = {v[0], v[1], v[2]};
    }
    if (doc.contains("direction")) {
        const auto v = finiteNumbers(sidecar, doc, "direction", 9);
        for (int a = 0; a < 3; ++a) {
            const glm::dvec3 axis(v[static_cast<std::size_t>(3 * a)], v[static_cast<std::size_t>(3 * a + 1)], v[static_cast<std::size_t>(3 * a + 2)]);
            if (!(glm::length(axis) > 0)) fail(sidecar, "direction", "axis " + std::to_string(a) + " has length 0");
            s.direction[a] = glm::normalize(axis);
        }
    }
    if (doc.contains("header_offset")) s.headerOffset = count(sidecar, doc, "header_offset");
    if (doc.contains("time_steps")) {
        const std::uint64_t steps = count(sidecar, doc, "time_steps");
        if (steps < 1 || steps > 1000000) fail(sidecar, "time_steps", "must be 1 to 1000000");
        s.timeSteps = static_cast<std::size_t>(steps);
    }
    if (doc.contains("times")) {
        s.times = finiteNumbers(sidecar, doc, "times", s.timeSteps);
    }
    if (doc.contains("name")) s.name = text(sidecar, doc, "name");
    if (doc.contains("unit")) s.unit = text(sidecar, doc, "unit");
    return s;
}

std::optional<fs::path> findRawSidecar(const fs::path& dataFile) {
    std::error_code ec;
    fs::path beside = dataFile;
    beside += ".json";
    if (fs::is_regular_file(beside, ec)) return beside;
    fs::path stem = dataFile;
    stem.replace_extension(".json");
    if (stem != dataFile && fs::is_regular_file(stem, ec)) return stem;
    return std::nullopt;
}

namespace {

bool looksLikeSidecar(std::string_view head) {
    const std::string_view t = trim(head);
    return !t.empty() && t[0] == '{' && head.find(std::string("\"") + kMagicKey + "\"") != std::string_view::npos;
}

std::shared_ptr<Volume> readRaw(const fs::path& file, const RawReadOptions& options) {
    InputFile probe(file);
    fs::path sidecarPath = file;
    if (!looksLikeSidecar(probe.head(4096))) {
        const auto found = findRawSidecar(file);
        if (!found) {
            std::string hint;
            fs::path mhd = file;
            mhd.replace_extension(".mhd");
            std::error_code ec;
            if (fs::is_regular_file(mhd, ec)) hint = "; it looks like the data of " + mhd.filename().string() + ", import that instead";
            throw FileError(file, "raw data needs a JSON sidecar describing it: write " + file.filename().string() +
                                      ".json (see docs/formats.md)" + hint);
        }
        sidecarPath = *found;
    }
    const RawSidecar s = readRawSidecar(sidecarPath);
    if (options.timeStep && *options.timeStep >= s.timeSteps) {
        throw FileError(sidecarPath, "has " + std::to_string(s.timeSteps) + " time step(s); step " +
                                         std::to_string(*options.timeStep) + " does not exist");
    }
    const std::size_t steps = options.timeStep ? 1 : s.timeSteps;
    auto volume = allocateVolume(sidecarPath, s.dims, s.scalarType, steps);
    setGeometry(sidecarPath, *volume, s.spacing, s.origin, s.direction);
    volume->setName(!s.name.empty() ? s.name : s.dataFile.stem().string());
    volume->setUnit(s.unit);

    InputFile data(s.dataFile);
    const Endian order = s.bigEndian ? Endian::Big : Endian::Little;
    const SampleType type = sampleTypeOf(s.scalarType);
    const std::uint64_t stepBytes = checkedByteCount(s.dims, s.scalarType);
    const std::uint64_t allBytes = checkedMultiply(stepBytes, s.timeSteps, "raw data size");
    if (s.encoding == "raw") {
        const std::uint64_t expected = s.headerOffset + allBytes;
        if (expected < allBytes || data.size() != expected) {
            throw FileError(s.dataFile, "holds " + std::to_string(data.size()) + " bytes but " + sidecarPath.filename().string() +
                                            " describes " + std::to_string(expected) + " (header_offset " +
                                            std::to_string(s.headerOffset) + " + " + std::to_string(s.timeSteps) +
                                            " step(s) of " + std::to_string(stepBytes) + ")");
        }
        for (std::size_t k = 0; k < steps; ++k) {
            const std::size_t fileStep = options.timeStep ? *options.timeStep : k;
            SampleSink sink(s.dataFile, type, order, volume->mutableBytes(k), volume->voxelCount());
            data.readSamples(s.headerOffset + fileStep * stepBytes, sink, "time step " + std::to_string(fileStep),
                             options.progress, static_cast<double>(k) / static_cast<double>(steps),
                             static_cast<double>(k + 1) / static_cast<double>(steps));
        }
    } else {
        // One stream for all steps: decode step by step, keeping only the wanted one.
        Inflater inflater(s.dataFile, "the compressed data");
        std::vector<std::byte> skipped;
        std::vector<std::byte> buffer(std::size_t{1} << 20);
        std::uint64_t offset = s.headerOffset;
        bool ended = false;
        for (std::size_t k = 0; k < s.timeSteps && (!options.timeStep || k <= *options.timeStep); ++k) {
            const bool keep = !options.timeStep || k == *options.timeStep;
            if (!keep) skipped.resize(static_cast<std::size_t>(stepBytes));
            std::span<std::byte> target = keep ? volume->mutableBytes(options.timeStep ? 0 : k) : std::span<std::byte>(skipped);
            SampleSink sink(s.dataFile, type, order, target, volume->voxelCount());
            while (!sink.full()) {
                if (ended || offset >= data.size()) {
                    throw FileError(s.dataFile, "truncated: the compressed data ends in time step " + std::to_string(k));
                }
                const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), data.size() - offset));
                data.readAt(offset, std::span(buffer).first(n), "compressed data");
                const Inflater::Fed fed = inflater.feed(std::span(buffer).first(n), sink);
                ended = fed.ended;
                offset += fed.consumed;  // what this step did not need starts the next one
            }
            reportProgress(options.progress, static_cast<double>(k + 1) / static_cast<double>(s.timeSteps), "decompressing");
        }
        while (!options.timeStep && !ended) {
            // Every step read: only the stream's end may follow (more data means wrong dims).
            if (offset >= data.size()) throw FileError(s.dataFile, "truncated: the compressed stream's end is missing");
            const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), data.size() - offset));
            data.readAt(offset, std::span(buffer).first(n), "compressed data");
            ended = inflater.feedExpectingEnd(std::span(buffer).first(n));
            offset += n;
        }
    }
    if (!s.times.empty()) {
        if (options.timeStep) volume->setTimes({s.times[*options.timeStep]});
        else volume->setTimes(s.times);
    }
    return volume;
}

class RawImporter final : public VolumeImporter {
public:
    std::string_view format() const noexcept override { return "raw"; }
    std::string_view displayName() const noexcept override { return "raw + JSON sidecar"; }
    std::span<const std::string_view> extensions() const noexcept override { return kExtensions; }
    bool sniff(std::string_view head) const noexcept override { return looksLikeSidecar(head); }
    bool hasSignature() const noexcept override { return false; }
    std::string_view signatureDescription() const noexcept override { return "is not a JSON sidecar with \"bauvox_raw\": 1"; }
    std::shared_ptr<Volume> read(const fs::path& file, const VolumeReadOptions& options) const override {
        if (!options.grid.empty()) throw FileError(file, "a raw volume holds one volume; there is nothing named " + quoteForMessage(options.grid) + " to choose");
        return readRawVolume(file, {.timeStep = options.timeStep, .progress = options.progress});
    }

private:
    static constexpr std::array<std::string_view, 2> kExtensions{".raw", ".bin"};
};

}  // namespace

std::shared_ptr<Volume> readRawVolume(const fs::path& file, const RawReadOptions& options) {
    return io::namingLimits(file, [&] { return readRaw(file, options); });
}

const VolumeImporter& detail::rawImporter() {
    static const RawImporter importer;
    return importer;
}

}  // namespace bauvox::importers
