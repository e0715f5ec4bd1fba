#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace bauvox::importers::io {

/// Decodes base64 text incrementally, as VTK XML files store it: whitespace is skipped, and a
/// padded group ('=') ends one encoded block but not the text, so separately encoded blocks
/// written back to back (VTK's header, then its data) decode as one byte stream.
class Base64Reader {
public:
    /// @p file and @p what name errors.
    Base64Reader(const std::filesystem::path& file, std::string_view what, std::string_view text);

    /// Decodes exactly @p out.size() bytes. @throws FileError for a character outside the base64
    /// alphabet or if the text ends first.
    void read(std::span<std::byte> out);
    /// Characters consumed so far.
    std::size_t position() const noexcept { return pos_; }

private:
    bool decodeGroup();

    std::filesystem::path file_;
    std::string what_;
    std::string_view text_;
    std::size_t pos_ = 0;
    std::byte group_[3]{};
    std::size_t groupSize_ = 0;
    std::size_t groupUsed_ = 0;
};

}  // namespace bauvox::importers::io
