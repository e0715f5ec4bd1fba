#include "bauvox/core/AtomicFile.hpp"

#include <fstream>
#include <system_error>

#include "bauvox/core/Error.hpp"

namespace bauvox {

namespace fs = std::filesystem;

void writeFileAtomically(const fs::path& file, const std::function<void(std::ostream&)>& write) {
    fs::path temporary = file;
    temporary += ".part";
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw FileError(file, "cannot open for writing");
        try {
            write(out);
            out.flush();
        } catch (...) {
            out.close();
            fs::remove(temporary);
            throw;
        }
        if (!out) {
            out.close();
            fs::remove(temporary);
            throw FileError(file, "write failed");
        }
    }
    std::error_code ec;
    fs::rename(temporary, file, ec);
    if (ec) {
        fs::remove(temporary);
        throw FileError(file, "cannot move the written file into place: " + ec.message());
    }
}

}  // namespace bauvox
