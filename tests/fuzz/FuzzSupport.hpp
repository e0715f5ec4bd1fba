#pragma once

// Shared by the libFuzzer harnesses (docs/fuzzing.md): each input is written to a file in a
// private folder and read through the public importer entry points, with a low memory cap. Only
// bauvox::Error may come out; anything else (a crash, a sanitizer report, another exception, a
// hang, a huge allocation) is a finding.

#include <unistd.h>
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/SizeLimits.hpp"

namespace bauvox::fuzz {

/// A folder for the current input and the small data files headers may name.
class FuzzFolder {
public:
    FuzzFolder() {
        folder_ = std::filesystem::temp_directory_path() / ("bauvox-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(folder_);
        // Detached headers in the seeds name these; 4 KiB of a byte pattern each.
        std::string pattern(4096, '\0');
        for (std::size_t i = 0; i < pattern.size(); ++i) pattern[i] = static_cast<char>(i * 7 + 3);
        for (const char* name : {"data.raw", "data1.raw", "data2.raw"}) write(name, pattern);
        // A zlib stream of the first 512 bytes (gzip and zlib headers are both read).
        std::string packed(1024, '\0');
        uLongf packedSize = static_cast<uLongf>(packed.size());
        compress2(reinterpret_cast<Bytef*>(packed.data()), &packedSize, reinterpret_cast<const Bytef*>(pattern.data()), 512, 6);
        packed.resize(packedSize);
        write("data.raw.gz", packed);
        // 64 MiB: enough for every seed, small enough that a hostile header cannot exhaust memory.
        setVolumeMemoryLimit(std::uint64_t{64} << 20);
    }
    ~FuzzFolder() {
        std::error_code ec;
        std::filesystem::remove_all(folder_, ec);
    }

    std::filesystem::path write(const std::string& name, const std::uint8_t* data, std::size_t size) {
        return write(name, std::string(reinterpret_cast<const char*>(data), size));
    }
    std::filesystem::path write(const std::string& name, const std::string& bytes) {
        const std::filesystem::path p = folder_ / name;
        std::ofstream out(p, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        return p;
    }

private:
    std::filesystem::path folder_;
};

/// The harness body: writes the input as `input<extension>` and calls @p read on it; expected
/// errors are swallowed.
template <class F> int fuzzFile(const std::uint8_t* data, std::size_t size, const char* extension, F&& read) {
    static FuzzFolder folder;
    const std::filesystem::path file = folder.write(std::string("input") + extension, data, size);
    try {
        read(file);
    } catch (const bauvox::Error&) {
        // Expected: bad input gives a typed error with a message.
    }
    return 0;
}

}  // namespace bauvox::fuzz
