#pragma once

#include <cstddef>
#include <filesystem>
#include <string_view>

namespace bauvox::importers::io {

/// A whole file mapped read-only into memory: parsers walk it as one string_view while the
/// kernel pages it in, so even a large file costs no heap copy.
class MappedFile {
public:
    /// @throws FileError "no such file", "cannot open", "is a directory", "file is empty".
    explicit MappedFile(const std::filesystem::path& file);
    ~MappedFile();
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;

    std::string_view text() const noexcept { return {data_, size_}; }
    std::size_t size() const noexcept { return size_; }
    const std::filesystem::path& path() const noexcept { return path_; }

private:
    std::filesystem::path path_;
    const char* data_ = nullptr;
    std::size_t size_ = 0;
};

}  // namespace bauvox::importers::io
