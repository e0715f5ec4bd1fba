#include "bauvox/core/AtomicFile.hpp"

#include <fstream>
#include <system_error>

#include "bauvox/core/Error.hpp"

namespace bauvox {

namespace fs = std::filesystem;

void writePathAtomically(const fs::path& file, const std::function<void(const fs::path&)>& write) {
    fs::path temporary = file;
    temporary += ".part";
    try {
        write(temporary);
    } catch (...) {
        std::error_code ec;
        fs::remove(temporary, ec);
        throw;
    }
    std::error_code ec;
    fs::rename(temporary, file, ec);
    if (ec) {
        fs::remove(temporary, ec);
        throw FileError(file, "cannot move the written file into place: " + ec.message());
    }
}

void writeFileAtomically(const fs::path& file, const std::function<void(std::ostream&)>& write) {
    writePathAtomically(file, [&](const fs::path& temporary) {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw FileError(file, "cannot open for writing");
        write(out);
        out.flush();
        if (!out) throw FileError(file, "write failed");
    });
}

}  // namespace bauvox
