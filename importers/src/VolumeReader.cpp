#include "bauvox/importers/VolumeReader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <fstream>

#include "bauvox/core/Error.hpp"
#include "bauvox/importers/VdbFile.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

/// OpenVDB files start with the 64-bit little-endian magic number 0x56444220 ("VDB ").
bool hasVdbMagic(const std::array<unsigned char, 8>& head) {
    static constexpr std::array<unsigned char, 8> magic{0x20, 0x42, 0x44, 0x56, 0, 0, 0, 0};
    return head == magic;
}

}  // namespace

std::shared_ptr<Volume> readVolume(const fs::path& file, const VolumeReadOptions& options) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw FileError(file, fs::exists(file) ? "cannot open" : "no such file");
    std::array<unsigned char, 8> head{};
    in.read(reinterpret_cast<char*>(head.data()), head.size());
    const auto got = in.gcount();
    in.close();
    if (got == 0) throw FileError(file, "file is empty");

    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });

    if (hasVdbMagic(head)) return readVdb(file, options.grid, options.progress);
    if (ext == ".vdb") throw FileError(file, "not an OpenVDB file (bad magic number)");
    throw FileError(file, "unsupported volume format \"" + ext + "\" (supported: .vdb)");
}

}  // namespace bauvox::importers
