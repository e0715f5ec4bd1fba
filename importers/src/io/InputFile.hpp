#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>

#include "bauvox/core/Progress.hpp"
#include "io/SampleType.hpp"

namespace bauvox::importers::io {

/// A file opened for reading with bounds-checked, error-naming reads: every failure is a
/// FileError that names the file and says how much was expected where.
class InputFile {
public:
    /// @throws FileError "no such file", "cannot open", "is a directory".
    explicit InputFile(const std::filesystem::path& file);

    const std::filesystem::path& path() const noexcept { return path_; }
    std::uint64_t size() const noexcept { return size_; }

    /// Reads exactly @p out.size() bytes at @p offset. @p what names the data in the error.
    /// @throws FileError "truncated: <what> needs N bytes at offset O, the file has S".
    void readAt(std::uint64_t offset, std::span<std::byte> out, std::string_view what);
    /// The first min(size, @p maxBytes) bytes.
    std::string head(std::size_t maxBytes);
    /// The whole file as text; refuses files larger than the memory limit.
    std::string readAll();

    /// Streams @p byteCount raw bytes starting at @p offset into @p sink (in 4 MiB pieces, directly
    /// into the destination when no conversion is needed), reporting progress between @p from and
    /// @p to. @throws FileError when the file ends early.
    void readSamples(std::uint64_t offset, SampleSink& sink, std::string_view what,
                     const ProgressCallback& progress = {}, double from = 0.0, double to = 1.0);
    /// Inflates zlib or gzip data starting at @p offset (to the end of the file, or @p maxCompressed
    /// bytes) into @p sink until it is full. @throws FileError for corrupt or short streams.
    void inflateSamples(std::uint64_t offset, std::uint64_t maxCompressed, SampleSink& sink, std::string_view what,
                        const ProgressCallback& progress = {}, double from = 0.0, double to = 1.0);

private:
    std::filesystem::path path_;
    std::ifstream in_;
    std::uint64_t size_ = 0;
};

/// The folder @p file lies in, for resolving relative data-file names of detached headers.
std::filesystem::path folderOf(const std::filesystem::path& file);

}  // namespace bauvox::importers::io
