#include "io/SampleType.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <utility>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/SizeLimits.hpp"

namespace bauvox::importers::io {

std::size_t sampleSize(SampleType type) noexcept {
    switch (type) {
        case SampleType::UInt8:
        case SampleType::Int8: return 1;
        case SampleType::UInt16:
        case SampleType::Int16: return 2;
        case SampleType::UInt32:
        case SampleType::Int32:
        case SampleType::Float32: return 4;
        case SampleType::UInt64:
        case SampleType::Int64:
        case SampleType::Float64: return 8;
        case SampleType::Bit: return 0;
    }
    return 0;
}

ScalarType volumeTypeFor(SampleType type) noexcept {
    switch (type) {
        case SampleType::UInt8: return ScalarType::UInt8;
        case SampleType::Int8: return ScalarType::Int8;
        case SampleType::UInt16: return ScalarType::UInt16;
        case SampleType::Int16: return ScalarType::Int16;
        case SampleType::UInt32: return ScalarType::UInt32;
        case SampleType::Int32: return ScalarType::Int32;
        case SampleType::Float32: return ScalarType::Float32;
        case SampleType::Bit: return ScalarType::UInt8;
        case SampleType::UInt64:
        case SampleType::Int64:
        case SampleType::Float64: break;
    }
    return ScalarType::Float64;
}

SampleType sampleTypeOf(ScalarType type) noexcept {
    switch (type) {
        case ScalarType::UInt8: return SampleType::UInt8;
        case ScalarType::Int8: return SampleType::Int8;
        case ScalarType::UInt16: return SampleType::UInt16;
        case ScalarType::Int16: return SampleType::Int16;
        case ScalarType::UInt32: return SampleType::UInt32;
        case ScalarType::Int32: return SampleType::Int32;
        case ScalarType::Float32: return SampleType::Float32;
        case ScalarType::Float64: break;
    }
    return SampleType::Float64;
}

std::string_view sampleTypeName(SampleType type) noexcept {
    switch (type) {
        case SampleType::UInt64: return "uint64";
        case SampleType::Int64: return "int64";
        case SampleType::Bit: return "bit";
        case SampleType::UInt8:
        case SampleType::Int8:
        case SampleType::UInt16:
        case SampleType::Int16:
        case SampleType::UInt32:
        case SampleType::Int32:
        case SampleType::Float32:
        case SampleType::Float64: return scalarTypeName(volumeTypeFor(type));
    }
    return "unknown";
}

std::uint64_t sourceByteCount(SampleType type, std::uint64_t count) {
    if (type == SampleType::Bit) return count / 8 + (count % 8 != 0 ? 1 : 0);
    return checkedMultiply(count, sampleSize(type), std::to_string(count) + " samples of " + std::string(sampleTypeName(type)));
}

void swapBytes(std::span<std::byte> bytes, std::size_t elementSize) noexcept {
    if (elementSize <= 1) return;
    const std::size_t n = bytes.size() / elementSize;
    std::byte* p = bytes.data();
    for (std::size_t i = 0; i < n; ++i, p += elementSize) std::reverse(p, p + elementSize);
}

SampleSink::SampleSink(const std::filesystem::path& file, SampleType type, Endian order, std::span<std::byte> destination,
                       std::uint64_t count)
    : file_(file),
      type_(type),
      order_(order),
      destination_(destination),
      count_(count),
      totalBytes_(sourceByteCount(type, count)),
      direct_(type != SampleType::Bit && type != SampleType::Int64 && type != SampleType::UInt64),
      size_(sampleSize(type)) {
    // Programmer error if the destination does not fit the samples.
    if (destination.size() != count * scalarSize(volumeTypeFor(type))) {
        throw Error("internal error: sample destination of " + std::to_string(destination.size()) + " bytes for " +
                    std::to_string(count) + " samples");
    }
}

std::span<std::byte> SampleSink::directTarget() noexcept {
    if (!direct_) return {};
    return destination_.subspan(static_cast<std::size_t>(receivedBytes_));
}

void SampleSink::commitDirect(std::size_t n) noexcept {
    const std::uint64_t before = receivedBytes_;
    receivedBytes_ += n;
    if (order_ != kNativeEndian && size_ > 1) {
        // Swap every element completed by this write (an element may straddle two writes).
        const std::uint64_t firstElement = before / size_;
        const std::uint64_t endElement = receivedBytes_ / size_;
        if (endElement > firstElement) {
            swapBytes(destination_.subspan(static_cast<std::size_t>(firstElement * size_),
                                           static_cast<std::size_t>((endElement - firstElement) * size_)),
                      size_);
        }
    }
}

void SampleSink::append(std::span<const std::byte> bytes) {
    if (bytes.size() > remainingBytes()) {
        throw FileError(file_, "holds more data than its header describes (" + std::to_string(totalBytes_) +
                                   " bytes of samples expected)");
    }
    if (bytes.empty()) return;
    if (direct_) {
        std::memcpy(destination_.data() + receivedBytes_, bytes.data(), bytes.size());
        commitDirect(bytes.size());
        return;
    }
    convert(bytes);
    receivedBytes_ += bytes.size();
}

void SampleSink::convert(std::span<const std::byte> bytes) {
    auto* out = reinterpret_cast<double*>(destination_.data());
    if (type_ == SampleType::Bit) {
        auto* bits = reinterpret_cast<std::uint8_t*>(destination_.data());
        for (const std::byte b : bytes) {
            const auto v = std::to_integer<unsigned>(b);
            for (int bit = 7; bit >= 0 && written_ < count_; --bit) bits[written_++] = static_cast<std::uint8_t>((v >> bit) & 1u);
        }
        return;
    }
    std::size_t i = 0;
    while (i < bytes.size()) {
        const std::size_t take = std::min(size_ - partialSize_, bytes.size() - i);
        std::memcpy(partial_ + partialSize_, bytes.data() + i, take);
        partialSize_ += take;
        i += take;
        if (partialSize_ < size_) break;
        partialSize_ = 0;
        if (order_ != kNativeEndian) std::reverse(partial_, partial_ + size_);
        if (type_ == SampleType::Int64) {
            std::int64_t v;
            std::memcpy(&v, partial_, 8);
            out[written_++] = static_cast<double>(v);
        } else {
            std::uint64_t v;
            std::memcpy(&v, partial_, 8);
            out[written_++] = static_cast<double>(v);
        }
    }
}

}  // namespace bauvox::importers::io
