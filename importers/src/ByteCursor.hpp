#pragma once

// Bounds-checked reading of binary files for the point-cloud and georadar readers: every read
// names the file and the byte offset when the data runs out, so a truncated or lying file gives
// a clear FileError instead of a crash.

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "bauvox/core/Error.hpp"

namespace bauvox::importers::detail {

/// The whole file, after checking its size against the memory cap. @throws FileError, LimitError.
std::vector<char> readWholeFile(const std::filesystem::path& file);

/// A read position in a byte buffer that belongs to @p file.
class ByteCursor {
public:
    ByteCursor(std::span<const char> data, const std::filesystem::path& file) : data_(data), file_(&file) {}

    std::size_t position() const noexcept { return pos_; }
    std::size_t size() const noexcept { return data_.size(); }
    std::size_t remaining() const noexcept { return data_.size() - pos_; }
    const std::filesystem::path& file() const noexcept { return *file_; }

    /// Moves to absolute offset @p offset. @throws FileError if it lies past the end.
    void seek(std::uint64_t offset, std::string_view what) {
        if (offset > data_.size()) {
            fail("truncated: " + std::string(what) + " at byte " + std::to_string(offset) + " lies past the end (" +
                 std::to_string(data_.size()) + " bytes)");
        }
        pos_ = static_cast<std::size_t>(offset);
    }
    /// @throws FileError unless @p count more bytes follow.
    void require(std::uint64_t count, std::string_view what) const {
        if (count > remaining()) {
            fail("truncated: " + std::string(what) + " needs " + std::to_string(count) + " bytes at byte " +
                 std::to_string(pos_) + " but only " + std::to_string(remaining()) + " remain");
        }
    }
    std::span<const char> take(std::uint64_t count, std::string_view what) {
        require(count, what);
        const auto out = data_.subspan(pos_, static_cast<std::size_t>(count));
        pos_ += static_cast<std::size_t>(count);
        return out;
    }
    void skip(std::uint64_t count, std::string_view what) { take(count, what); }

    /// A value of type T in @p order at the current position.
    template <class T> T read(std::string_view what, std::endian order = std::endian::little) {
        static_assert(std::is_arithmetic_v<T>);
        const auto bytes = take(sizeof(T), what);
        return decode<T>(bytes.data(), order);
    }

    template <class T> static T decode(const char* p, std::endian order = std::endian::little) noexcept {
        unsigned char raw[sizeof(T)];
        std::memcpy(raw, p, sizeof(T));
        if (order != std::endian::native) {
            for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
        }
        T value;
        std::memcpy(&value, raw, sizeof(T));
        return value;
    }

    [[noreturn]] void fail(const std::string& reason) const { throw FileError(*file_, reason); }

private:
    std::span<const char> data_;
    const std::filesystem::path* file_;
    std::size_t pos_ = 0;
};

/// Splits a byte buffer that belongs to @p file into lines at '\n', counting them; each line comes
/// back without surrounding blanks or a Windows '\r'.
class LineCursor {
public:
    /// Lines longer than @p maxLength bytes are refused (a binary file read as text).
    LineCursor(std::span<const char> data, const std::filesystem::path& file, std::size_t maxLength = std::size_t{1} << 20)
        : data_(data), file_(&file), maxLength_(maxLength) {}

    /// The next line into @p line; false at the end of the data.
    /// @throws FileError "line N is longer than ... bytes".
    bool next(std::string_view& line) {
        if (pos_ >= data_.size()) return false;
        const char* begin = data_.data() + pos_;
        const auto* newline = static_cast<const char*>(std::memchr(begin, '\n', data_.size() - pos_));
        const std::size_t length = newline ? static_cast<std::size_t>(newline - begin) : data_.size() - pos_;
        ++number_;
        if (length > maxLength_) {
            throw FileError(*file_, "line " + std::to_string(number_) + " is longer than " + std::to_string(maxLength_) + " bytes");
        }
        pos_ += length + (newline ? 1 : 0);
        std::string_view text(begin, length);
        while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
        while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
        line = text;
        return true;
    }
    /// The number of the line last returned (1-based).
    std::size_t lineNumber() const noexcept { return number_; }
    /// Offset of the first byte after the line last returned.
    std::size_t position() const noexcept { return pos_; }

private:
    std::span<const char> data_;
    const std::filesystem::path* file_;
    std::size_t maxLength_;
    std::size_t pos_ = 0;
    std::size_t number_ = 0;
};

}  // namespace bauvox::importers::detail
