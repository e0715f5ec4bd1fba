#include "bauvox/importers/VolumeImporter.hpp"

#include <algorithm>
#include <array>
#include <string>

#include "Importers.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/importers/VolumeReader.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "io/Allocate.hpp"
#include "reader/ReaderJobs.hpp"
#include "io/InputFile.hpp"
#include "io/TextParsing.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {
constexpr std::size_t kSniffBytes = 4096;
}

std::span<const VolumeImporter* const> volumeImporters() {
    // Sniffing order: strong binary signatures first, then the text formats, then the raw sidecar
    // (a JSON file) last.
    // Fluent CFF files are HDF5 files with a known structure: checked before plain HDF5.
    // VTK XML meshes and collections (checked by their exact type) before ImageData, which takes
    // any <VTKFile>; the file-series JSON before the raw sidecar (both JSON, different keys).
    static const std::array<const VolumeImporter*, 15> importers{
        &detail::vdbImporter(),       &detail::fluentImporter(),    &detail::hdf5Importer(), &detail::nrrdImporter(),
        &detail::vtkLegacyImporter(), &detail::vtuImporter(),       &detail::vtsImporter(),  &detail::pvtuImporter(),
        &detail::pvtsImporter(),      &detail::pvdImporter(),       &detail::meshSeriesImporter(), &detail::vtiImporter(),
        &detail::metaImageImporter(), &detail::rawImporter(),
        &detail::openFoamImporter()};
    return importers;
}

const VolumeImporter* findVolumeImporter(const fs::path& file) {
    for (const VolumeImporter* importer : volumeImporters()) {
        if (importer->claimsPath(file)) return importer;
    }
    io::InputFile in(file);
    if (in.size() == 0) throw FileError(file, "file is empty");
    const std::string head = in.head(kSniffBytes);
    for (const VolumeImporter* importer : volumeImporters()) {
        if (importer->recognises(file, head)) return importer;
    }
    const std::string ext = delimited::lowerCase(file.extension().string());
    for (const VolumeImporter* importer : volumeImporters()) {
        const auto exts = importer->extensions();
        if (std::find(exts.begin(), exts.end(), ext) == exts.end()) continue;
        if (!importer->hasSignature()) return importer;
        throw FileError(file, "not a valid " + std::string(importer->displayName()) + " file: it " +
                                  std::string(importer->signatureDescription()));
    }
    return nullptr;
}

std::string supportedVolumeExtensions() {
    std::string out;
    for (const VolumeImporter* importer : volumeImporters()) {
        for (const std::string_view ext : importer->extensions()) out += (out.empty() ? "" : ", ") + std::string(ext);
    }
    return out;
}

const VolumeImporter& volumeImporterFor(const fs::path& file) {
    const VolumeImporter* importer = findVolumeImporter(file);
    if (importer == nullptr) {
        const std::string ext = file.extension().string();
        throw FileError(file, "unsupported volume format " + (ext.empty() ? std::string("(no extension)") : quoteForMessage(ext)) +
                                  " (supported: " + supportedVolumeExtensions() + ")");
    }
    return *importer;
}

std::shared_ptr<Volume> readVolume(const fs::path& file, const VolumeReadOptions& options) {
    if (readsInReaderProcess()) return detail::readVolumeInReader(file, options);
    return io::namingLimits(file, [&] { return volumeImporterFor(file).read(file, options); });
}

namespace detail {

void requireSingleVolume(const fs::path& file, std::string_view format, const VolumeReadOptions& options) {
    if (!options.grid.empty()) {
        throw FileError(file, "a " + std::string(format) + " file holds one volume; there is nothing named " + quoteForMessage(options.grid) +
                                  " to choose");
    }
    if (options.timeStep && *options.timeStep != 0) {
        throw FileError(file, "a " + std::string(format) + " file has one time step; step " + std::to_string(*options.timeStep) +
                                  " does not exist");
    }
}

bool startsWithText(std::string_view head, std::string_view prefix) noexcept {
    if (head.starts_with("\xEF\xBB\xBF")) head.remove_prefix(3);
    return io::trim(head).starts_with(prefix);
}

}  // namespace detail

}  // namespace bauvox::importers
