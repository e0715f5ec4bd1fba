#include "bauvox/core/TextFile.hpp"

#include <fstream>
#include <sstream>

#include "bauvox/core/Error.hpp"

namespace bauvox {

namespace fs = std::filesystem;

std::string readSmallTextFile(const fs::path& file, std::string_view what, std::uintmax_t maxBytes) {
    const std::string kind(what);
    std::error_code ec;
    const auto status = fs::status(file, ec);
    if (ec || !fs::exists(status)) {
        throw FileError(file, ec && ec != std::errc::no_such_file_or_directory ? "cannot read: " + ec.message() : "no such file");
    }
    // Checked before opening: opening a FIFO would block, and a folder "opens" on Linux.
    if (!fs::is_regular_file(status)) throw FileError(file, "is not a regular file, so not a " + kind);
    const std::uintmax_t size = fs::file_size(file, ec);
    if (ec) throw FileError(file, "cannot read: " + ec.message());
    if (size > maxBytes) {
        const auto inUnits = [](std::uintmax_t bytes) {
            return bytes >= (std::uintmax_t{1} << 20) ? std::to_string(bytes >> 20) + " MiB" : std::to_string(bytes) + " bytes";
        };
        throw FileError(file, "is " + inUnits(size) + "; a " + kind + " is text of a few KiB (at most " + inUnits(maxBytes) +
                                  " are read)");
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) throw FileError(file, "cannot open " + kind);
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw FileError(file, "read error");
    return text.str();
}

}  // namespace bauvox
