#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "bauvox/core/ScalarType.hpp"

namespace bauvox::importers::io {

/// Element types found in volume files: ScalarType plus 64-bit integers (read as float64) and
/// packed bits (read as uint8 0/1).
enum class SampleType : std::uint8_t {
    UInt8, Int8, UInt16, Int16, UInt32, Int32, UInt64, Int64, Float32, Float64, Bit
};

/// Byte order of multi-byte samples in a file.
enum class Endian : std::uint8_t { Little, Big };

/// The byte order of this machine.
constexpr Endian kNativeEndian = std::endian::native == std::endian::little ? Endian::Little : Endian::Big;

/// Bytes per sample; 0 for Bit (eight samples per byte).
std::size_t sampleSize(SampleType type) noexcept;

/// The volume type a file's samples are stored in: itself for the ScalarType subset, float64 for
/// 64-bit integers (exact up to 2^53), uint8 for bits.
ScalarType volumeTypeFor(SampleType type) noexcept;

/// The SampleType equal to @p type.
SampleType sampleTypeOf(ScalarType type) noexcept;

/// Lower-case name ("uint16", "int64", "bit").
std::string_view sampleTypeName(SampleType type) noexcept;

/// Source bytes taken by @p count samples of @p type; LimitError on overflow.
std::uint64_t sourceByteCount(SampleType type, std::uint64_t count);

/// Reverses the bytes of each @p elementSize-byte element of @p bytes in place.
void swapBytes(std::span<std::byte> bytes, std::size_t elementSize) noexcept;

/// Receives a stream of file bytes holding samples of one type and byte order, in arbitrary
/// pieces, and writes them converted into a volume's buffer (of volumeTypeFor(type)).
///
/// When no conversion is needed (same type, native byte order or single bytes), directTarget()
/// lets a reader put bytes straight into the destination (no copy); commitDirect() then fixes the
/// byte order of what was written.
class SampleSink {
public:
    /// @p destination holds @p count samples of volumeTypeFor(type). @p file names errors.
    SampleSink(const std::filesystem::path& file, SampleType type, Endian order, std::span<std::byte> destination,
               std::uint64_t count);

    /// Appends source bytes. @throws FileError if they are more than the samples still missing.
    void append(std::span<const std::byte> bytes);
    /// Source bytes still missing.
    std::uint64_t remainingBytes() const noexcept { return totalBytes_ - receivedBytes_; }
    bool full() const noexcept { return receivedBytes_ == totalBytes_; }
    /// Where the next source bytes go if they need no conversion; empty otherwise.
    std::span<std::byte> directTarget() noexcept;
    /// Marks @p n bytes written through directTarget() as received (and swaps their byte order).
    void commitDirect(std::size_t n) noexcept;

private:
    void convert(std::span<const std::byte> bytes);

    std::filesystem::path file_;
    SampleType type_;
    Endian order_;
    std::span<std::byte> destination_;
    std::uint64_t count_;
    std::uint64_t totalBytes_;
    std::uint64_t receivedBytes_ = 0;
    bool direct_;
    std::size_t size_;
    /// Bytes of a sample split between two append() calls.
    std::byte partial_[8]{};
    std::size_t partialSize_ = 0;
    std::uint64_t written_ = 0;  ///< samples written to destination_
};

}  // namespace bauvox::importers::io
