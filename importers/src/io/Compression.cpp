#include "io/Compression.hpp"

#include <zlib.h>

#include <array>
#include <limits>
#include <string>

#include "bauvox/core/Error.hpp"

namespace bauvox::importers::io {

namespace {
// 15 window bits, +32: accept both zlib and gzip headers (detected automatically).
constexpr int kWindowBitsAuto = 15 + 32;
constexpr std::size_t kChunk = 1u << 16;

/// Hands zlib the next piece of @p input from @p offset once it has used the last one (zlib
/// counts in uInt, so huge inputs go in pieces). @returns false when the input is used up.
bool refill(z_stream& z, std::span<const std::byte> input, std::size_t& offset) {
    if (z.avail_in != 0) return true;
    if (offset >= input.size()) return false;
    const std::size_t piece = std::min<std::size_t>(input.size() - offset, std::numeric_limits<uInt>::max() / 2);
    z.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(input.data() + offset));
    z.avail_in = static_cast<uInt>(piece);
    offset += piece;
    return true;
}

std::string zlibMessage(const z_stream& z, int code) {
    if (z.msg != nullptr) return z.msg;
    return "zlib error " + std::to_string(code);
}
}  // namespace

struct Inflater::State {
    z_stream z{};
    bool ended = false;
};

Inflater::Inflater(const std::filesystem::path& file, std::string_view what)
    : file_(file), what_(what), state_(std::make_unique<State>()) {
    if (inflateInit2(&state_->z, kWindowBitsAuto) != Z_OK) throw FileError(file_, what_ + ": cannot start zlib");
}

Inflater::~Inflater() { inflateEnd(&state_->z); }

Inflater::Fed Inflater::feed(std::span<const std::byte> compressed, SampleSink& sink) {
    z_stream& z = state_->z;
    Fed fed;
    if (state_->ended) {
        fed.ended = true;
        return fed;
    }
    std::array<std::byte, kChunk> scratch;
    std::size_t offset = 0;
    while (!sink.full()) {
        if (!refill(z, compressed, offset)) break;
        std::span<std::byte> target = sink.directTarget();
        const bool direct = !target.empty();
        if (!direct) target = std::span<std::byte>(scratch.data(), static_cast<std::size_t>(std::min<std::uint64_t>(scratch.size(), sink.remainingBytes())));
        if (target.size() > std::numeric_limits<uInt>::max() / 2) target = target.first(std::numeric_limits<uInt>::max() / 2);
        z.next_out = reinterpret_cast<Bytef*>(target.data());
        z.avail_out = static_cast<uInt>(target.size());
        const int rc = inflate(&z, Z_NO_FLUSH);
        const std::size_t produced = target.size() - z.avail_out;
        if (rc == Z_NEED_DICT || rc == Z_DATA_ERROR || rc == Z_MEM_ERROR || rc == Z_STREAM_ERROR) {
            throw FileError(file_, what_ + ": corrupt compressed data (" + zlibMessage(z, rc) + ")");
        }
        if (direct) sink.commitDirect(produced);
        else sink.append(std::span<const std::byte>(target.data(), produced));
        if (rc == Z_STREAM_END) {
            state_->ended = true;
            break;
        }
        if (rc == Z_BUF_ERROR && z.avail_in == 0 && offset >= compressed.size()) break;  // needs more input
    }
    // Input handed to zlib but not used stays with the caller.
    fed.consumed = offset - z.avail_in;
    z.avail_in = 0;
    fed.ended = state_->ended;
    return fed;
}

bool Inflater::feedExpectingEnd(std::span<const std::byte> compressed) {
    z_stream& z = state_->z;
    if (state_->ended) return true;
    std::array<std::byte, 64> scratch;
    std::size_t offset = 0;
    while (true) {
        if (!refill(z, compressed, offset)) break;
        z.next_out = reinterpret_cast<Bytef*>(scratch.data());
        z.avail_out = static_cast<uInt>(scratch.size());
        const int rc = inflate(&z, Z_NO_FLUSH);
        if (rc == Z_NEED_DICT || rc == Z_DATA_ERROR || rc == Z_MEM_ERROR || rc == Z_STREAM_ERROR) {
            throw FileError(file_, what_ + ": corrupt compressed data (" + zlibMessage(z, rc) + ")");
        }
        if (z.avail_out != scratch.size()) throw FileError(file_, what_ + ": decompresses to more data than the header describes");
        if (rc == Z_STREAM_END) {
            state_->ended = true;
            break;
        }
        if (z.avail_in == 0 && offset >= compressed.size()) break;
    }
    z.avail_in = 0;
    return state_->ended;
}

void inflateExactly(const std::filesystem::path& file, std::string_view what, std::span<const std::byte> compressed,
                    std::span<std::byte> out) {
    SampleSink sink(file, SampleType::UInt8, kNativeEndian, out, out.size());
    Inflater inflater(file, what);
    const Inflater::Fed fed = inflater.feed(compressed, sink);
    const bool ended = fed.ended || (sink.full() && inflater.feedExpectingEnd(compressed.subspan(fed.consumed)));
    if (!sink.full()) {
        throw FileError(file, std::string(what) + ": compressed data ends early (" + std::to_string(out.size() - sink.remainingBytes()) +
                                  " of " + std::to_string(out.size()) + " bytes)");
    }
    if (!ended) throw FileError(file, std::string(what) + ": compressed stream is truncated (its end is missing)");
}

}  // namespace bauvox::importers::io
