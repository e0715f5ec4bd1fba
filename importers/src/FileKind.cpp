// The registry of file kinds: the one place that decides what a file is (info, import, the
// viewer's import dialog and its file filter all ask here).

#include "bauvox/importers/FileKind.hpp"

#include <algorithm>
#include <array>
#include <charconv>

#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/GprMaxFile.hpp"
#include "bauvox/importers/MeshImporter.hpp"
#include "bauvox/importers/PointCloudReader.hpp"
#include "bauvox/importers/SensorGrid.hpp"
#include "bauvox/importers/VolumeImporter.hpp"
#include "io/InputFile.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kHeadBytes = 4096;

constexpr unsigned uses(FileUse a) { return static_cast<unsigned>(a); }
constexpr unsigned uses(FileUse a, FileUse b) { return static_cast<unsigned>(a) | static_cast<unsigned>(b); }

std::string extensionOf(const fs::path& file) { return delimited::lowerCase(file.extension().string()); }

/// True if a PLY header in @p head declares a face element with at least one face. A header
/// longer than the head (4 KiB: far more than any real PLY header) counts as no faces.
bool plyHeadDeclaresFaces(std::string_view head) {
    if (!head.starts_with("ply\n") && !head.starts_with("ply\r\n")) return false;
    const std::size_t end = head.find("end_header");
    const std::string_view header = head.substr(0, end);
    for (std::size_t at = header.find("\nelement face "); at != std::string_view::npos; at = header.find("\nelement face ", at + 1)) {
        const std::string_view rest = header.substr(at + 14);
        unsigned long long faces = 0;
        const auto [p, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), faces);
        if (ec == std::errc{} && faces > 0) return true;
    }
    return false;
}

std::vector<std::string> strings(std::initializer_list<const char*> list) { return {list.begin(), list.end()}; }

// ------------------------------------------------------------------ one pair per kind

std::vector<std::string> surveyExtensions() { return strings({".json"}); }
bool isSurvey(const fs::path& file, std::string_view head) {
    return extensionOf(file) == ".json" && head.find("\"bauvox_gpr_survey\"") != std::string_view::npos;
}

std::vector<std::string> gprMaxExtensions() { return strings({".out", ".h5"}); }
bool isGprMax(const fs::path& file, std::string_view head) { return head.starts_with("\x89HDF\r\n\x1a\n") && isGprMaxOutput(file); }

// GSSI headers have no fixed signature (rh_tag differs between instruments): by extension.
std::vector<std::string> dztExtensions() { return strings({".dzt"}); }
bool isDzt(const fs::path& file, std::string_view head) { return !head.empty() && extensionOf(file) == ".dzt"; }

std::vector<std::string> volumeExtensions() {
    std::vector<std::string> out;
    for (const VolumeImporter* importer : volumeImporters()) {
        for (const std::string_view ext : importer->extensions()) out.emplace_back(ext);
    }
    out.emplace_back(".json");  // raw data's JSON sidecars (RawVolumeFile.hpp), recognised by content
    return out;
}
/// A volume file, or a folder a volume importer claims by its path (an OpenFOAM case).
bool isVolume(const fs::path& file, std::string_view head) {
    std::error_code ec;
    if (fs::is_directory(file, ec)) {
        for (const VolumeImporter* importer : volumeImporters()) {
            if (importer->claimsPath(file)) return true;
        }
        return false;
    }
    return !head.empty() && findVolumeImporter(file) != nullptr;
}

bool isSensorGrid(const fs::path& file, std::string_view head) { return !head.empty() && isSensorResult(file); }

std::vector<std::string> pointCloudExtensionList() {
    const auto list = pointCloudExtensions();
    return {list.begin(), list.end()};
}
bool isPointCloud(const fs::path& file, std::string_view head) {
    return !head.empty() && hasPointCloudExtension(file) && !plyHeadDeclaresFaces(head);
}

std::vector<std::string> plyExtensions() { return strings({".ply"}); }
bool isPlyMesh(const fs::path& file, std::string_view head) { return extensionOf(file) == ".ply" && plyHeadDeclaresFaces(head); }

bool isBuildingModel(const fs::path& file, std::string_view head) { return !head.empty() && isMeshFile(file); }

// The order is the classification order: surveys are JSON (the raw sidecar importer reads
// .json), gprMax output is HDF5; both go before the volumes. Point clouds go before models,
// which claim .ply too; sensor grids before point clouds, which claim .csv too.
const std::array<FileKind, 8> kKinds{{
    {FileKindId::GprSurvey, "gpr-survey", "georadar survey (survey.json)", FileUse::Measurement, uses(FileUse::Measurement),
     surveyExtensions, isSurvey},
    {FileKindId::GprMax, "gpr-profile", "gprMax georadar output (HDF5)", FileUse::Measurement,
     uses(FileUse::Measurement, FileUse::Volume), gprMaxExtensions, isGprMax},
    {FileKindId::Dzt, "gpr-profile", "GSSI DZT georadar profile", FileUse::Measurement, uses(FileUse::Measurement), dztExtensions, isDzt},
    {FileKindId::Volume, "volume", "volume", FileUse::Volume, uses(FileUse::Volume), volumeExtensions, isVolume},
    {FileKindId::SensorGrid, "sensor-grid", "sensor-grid result", FileUse::Measurement, uses(FileUse::Measurement),
     sensorResultExtensions, isSensorGrid},
    {FileKindId::PointCloud, "points", "point cloud", FileUse::Measurement, uses(FileUse::Measurement), pointCloudExtensionList,
     isPointCloud},
    {FileKindId::PlyMesh, "mesh", "PLY mesh", FileUse::BuildingModel, uses(FileUse::BuildingModel, FileUse::Measurement),
     plyExtensions, isPlyMesh},
    {FileKindId::BuildingModel, "mesh", "building model", FileUse::BuildingModel, uses(FileUse::BuildingModel),
     meshFileExtensions, isBuildingModel},
}};

}  // namespace

std::span<const FileKind> fileKinds() { return kKinds; }

const FileKind& fileKind(FileKindId id) {
    for (const FileKind& kind : kKinds) {
        if (kind.id == id) return kind;
    }
    throw std::logic_error("file kind missing from the registry");  // every enumerator has an entry
}

const FileKind* classifyFile(const fs::path& file) {
    std::string head;
    std::error_code ec;
    // A folder gets an empty head, so that kinds which are folders (case directories) can join.
    if (!fs::is_directory(file, ec)) {
        io::InputFile in(file);  // names the file when it is missing or unreadable
        if (in.size() == 0) throw FileError(file, "file is empty");
        head = in.head(kHeadBytes);
    }
    for (const FileKind& kind : kKinds) {
        if (kind.recognises(file, head)) return &kind;
    }
    return nullptr;
}

FileError noKindError(const fs::path& file) {
    std::error_code ec;
    if (fs::is_directory(file, ec)) return FileError(file, "is a folder, not a file bauvox reads");
    return FileError(file, "not a file bauvox reads (" + describeReadableFiles() + ")");
}

const FileKind& fileKindOf(const fs::path& file) {
    if (const FileKind* kind = classifyFile(file)) return *kind;
    throw noKindError(file);
}

std::vector<std::string> extensionsFor(FileUse use) {
    std::vector<std::string> out;
    for (const FileKind& kind : kKinds) {
        if (!kind.allows(use)) continue;
        for (std::string& ext : kind.extensions()) {
            if (std::find(out.begin(), out.end(), ext) == out.end()) out.push_back(std::move(ext));
        }
    }
    return out;
}

bool takesGridBox(const FileKind& kind, FileUse use, const std::filesystem::path& file) {
    if (!kind.allows(use)) return false;
    switch (use) {
        case FileUse::Measurement:
            return kind.id == FileKindId::PointCloud || kind.id == FileKindId::PlyMesh || kind.id == FileKindId::SensorGrid;
        case FileUse::Volume: {
            const VolumeImporter* importer = findVolumeImporter(file);
            return importer && importer->readsMeshes();
        }
        case FileUse::BuildingModel: return false;
    }
    return false;
}

std::string describeReadableFiles() {
    const auto join = [](const std::vector<std::string>& list) {
        std::string out;
        for (const std::string& e : list) out += (out.empty() ? "" : " ") + e;
        return out;
    };
    return "volumes: " + join(volumeExtensions()) + "; point clouds: " + join(pointCloudExtensionList()) +
           "; sensor grids: .res .ill .da .csv with <stem>.pts; georadar: survey .json, .dzt, gprMax .out/.h5; building models: whatever Assimp reads, e.g. .ifc .obj .gltf";
}

}  // namespace bauvox::importers
