#include "ByteCursor.hpp"

#include <fstream>

#include "bauvox/core/SizeLimits.hpp"

namespace bauvox::importers::detail {

namespace fs = std::filesystem;

std::vector<char> readWholeFile(const fs::path& file) {
    std::error_code ec;
    if (!fs::exists(file, ec)) throw FileError(file, "no such file");
    const std::uintmax_t size = fs::file_size(file, ec);
    if (ec) throw FileError(file, "cannot read: " + ec.message());
    checkAllocation(size, "reading " + file.filename().string() + " (" + std::to_string(size) + " bytes)");
    std::ifstream in(file, std::ios::binary);
    if (!in) throw FileError(file, "cannot open");
    std::vector<char> bytes(static_cast<std::size_t>(size));
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (static_cast<std::uintmax_t>(in.gcount()) != size) throw FileError(file, "read error");
    return bytes;
}

}  // namespace bauvox::importers::detail
