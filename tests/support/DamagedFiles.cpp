#include "DamagedFiles.hpp"

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "TestSupport.hpp"

namespace bauvox::test {

namespace fs = std::filesystem;

namespace {

/// A small volume written by bauvox into @p out (.h5 or .vdb); its bytes.
std::string writtenByBauvox(const fs::path& folder, const fs::path& out) {
    const fs::path source = writeFile(folder / "small.nrrd",
                                      "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nspacings: 0.5 0.25 2\nencoding: ascii\n\n"
                                      "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24\n");
    const CommandResult r = runBauvox({"import", source.string(), "-o", out.string(), "--trusted"});
    if (r.exitCode != 0) throw std::runtime_error("bauvox import failed: " + r.err);
    return readFile(out);
}

}  // namespace

fs::path damagedHdf5(const fs::path& folder) {
    const fs::path file = folder / "damaged-attributes.h5";
    std::string bytes = writtenByBauvox(folder, file);
    // A version 1 attribute message: version, reserved, name size, datatype size, dataspace size
    // (8 bytes), then the name.
    const std::size_t name = bytes.find(std::string("local_to_building") + '\0');
    if (name == std::string::npos || name < 8 || bytes[name - 8] != 1) throw std::runtime_error("no version 1 attribute message in " + file.string());
    bytes[name - 8] = 0;
    return writeFile(file, bytes);
}

fs::path damagedVdb(const fs::path& folder) {
    const fs::path file = folder / "damaged-length.vdb";
    std::string bytes = writtenByBauvox(folder, file);
    // Metadata: name (u32 length + bytes), type name ("string"), then the value's u32 length.
    const std::string entry = std::string("source_file") + std::string("\x06\0\0\0string", 10);
    const std::size_t at = bytes.find(entry);
    if (at == std::string::npos) throw std::runtime_error("no source_file metadata in " + file.string());
    const std::uint32_t huge = 0xFFFFFFF0u;
    bytes.replace(at + entry.size(), 4, reinterpret_cast<const char*>(&huge), 4);
    return writeFile(file, bytes);
}

void withPerturbedHeap() { ::setenv("MALLOC_PERTURB_", "165", 1); }

}  // namespace bauvox::test
