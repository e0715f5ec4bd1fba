#include "bauvox/importers/VolumeWriter.hpp"

#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/importers/Hdf5File.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "io/TextParsing.hpp"

namespace bauvox::importers {

bool isWritableVolumeFile(const std::filesystem::path& file) {
    const std::string ext = delimited::lowerCase(file.extension().string());
    return ext == ".vdb" || ext == ".h5" || ext == ".hdf5";
}

std::string storableVolumeName(std::string name, const std::filesystem::path& input) {
    if (name.empty()) name = input.stem().string();
    for (char& c : name) {
        if (c == '/') c = '_';
    }
    return name;
}

void writeVolumes(const std::filesystem::path& file, std::span<const Volume* const> volumes, const std::string& sourceFile,
                  const ProgressCallback& progress) {
    const std::string ext = delimited::lowerCase(file.extension().string());
    if (ext == ".vdb") return writeVdb(file, volumes, sourceFile, progress);
    if (ext == ".h5" || ext == ".hdf5") return writeHdf5(file, volumes, sourceFile, progress);
    throw FileError(file, "cannot write volumes as " + quoteForMessage(ext) + " (bauvox writes .vdb and .h5)");
}

}  // namespace bauvox::importers
