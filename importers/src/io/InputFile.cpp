#include "io/InputFile.hpp"

#include <algorithm>
#include <vector>

#include "bauvox/core/Error.hpp"
#include "io/Allocate.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "io/Compression.hpp"

namespace bauvox::importers::io {

namespace fs = std::filesystem;

namespace {
constexpr std::size_t kPiece = std::size_t{4} << 20;
}

InputFile::InputFile(const fs::path& file) : path_(file) {
    std::error_code ec;
    const auto status = fs::status(file, ec);
    if (ec || !fs::exists(status)) throw FileError(file, "no such file");
    if (fs::is_directory(status)) throw FileError(file, "is a directory, not a file");
    in_.open(file, std::ios::binary);
    if (!in_) throw FileError(file, "cannot open for reading");
    const auto size = fs::file_size(file, ec);
    if (ec) throw FileError(file, "cannot read its size: " + ec.message());
    size_ = size;
}

void InputFile::readAt(std::uint64_t offset, std::span<std::byte> out, std::string_view what) {
    if (offset > size_ || out.size() > size_ - offset) {
        throw FileError(path_, "truncated: " + std::string(what) + " needs " + std::to_string(out.size()) +
                                   " bytes at offset " + std::to_string(offset) + ", the file has " +
                                   std::to_string(size_));
    }
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(offset));
    in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(out.size()));
    if (static_cast<std::size_t>(in_.gcount()) != out.size()) throw FileError(path_, "read error at offset " + std::to_string(offset));
}

std::string InputFile::head(std::size_t maxBytes) {
    std::string out(static_cast<std::size_t>(std::min<std::uint64_t>(size_, maxBytes)), '\0');
    readAt(0, std::as_writable_bytes(std::span(out)), "header");
    return out;
}

std::string InputFile::readAll() {
    namingLimits(path_, [&] { checkAllocation(size_, "reading " + path_.filename().string() + " into memory"); });
    return head(static_cast<std::size_t>(size_));
}

void InputFile::readSamples(std::uint64_t offset, SampleSink& sink, std::string_view what,
                            const ProgressCallback& progress, double from, double to) {
    const std::uint64_t total = sink.remainingBytes();
    if (offset > size_ || total > size_ - offset) {
        throw FileError(path_, "truncated: " + std::string(what) + " needs " + std::to_string(total) +
                                   " bytes at offset " + std::to_string(offset) + ", the file has " +
                                   std::to_string(size_) + " (" +
                                   std::to_string(size_ > offset ? size_ - offset : 0) + " from there)");
    }
    std::vector<std::byte> buffer;
    std::uint64_t done = 0;
    while (!sink.full()) {
        std::span<std::byte> target = sink.directTarget();
        const bool direct = !target.empty();
        const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kPiece, sink.remainingBytes()));
        if (direct) {
            target = target.first(n);
        } else {
            buffer.resize(n);
            target = buffer;
        }
        readAt(offset + done, target, what);
        if (direct) sink.commitDirect(n);
        else sink.append(target);
        done += n;
        reportProgress(progress, from + (to - from) * static_cast<double>(done) / static_cast<double>(std::max<std::uint64_t>(total, 1)), "reading");
    }
}

void InputFile::inflateSamples(std::uint64_t offset, std::uint64_t maxCompressed, SampleSink& sink, std::string_view what,
                               const ProgressCallback& progress, double from, double to) {
    if (offset > size_) throw FileError(path_, "truncated: " + std::string(what) + " starts after the end of the file");
    const std::uint64_t available = std::min(maxCompressed, size_ - offset);
    const std::uint64_t total = sink.remainingBytes();
    Inflater inflater(path_, what);
    std::vector<std::byte> buffer(static_cast<std::size_t>(std::min<std::uint64_t>(kPiece, std::max<std::uint64_t>(available, 1))));
    std::uint64_t consumed = 0;
    bool ended = false;
    while (!ended && consumed < available) {
        const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), available - consumed));
        const std::span<const std::byte> piece = std::span(buffer).first(n);
        readAt(offset + consumed, std::span(buffer).first(n), what);
        const Inflater::Fed fed = inflater.feed(piece, sink);
        ended = fed.ended;
        if (sink.full() && !ended) ended = inflater.feedExpectingEnd(piece.subspan(fed.consumed));
        consumed += n;
        reportProgress(progress, from + (to - from) * static_cast<double>(total - sink.remainingBytes()) / static_cast<double>(std::max<std::uint64_t>(total, 1)), "decompressing");
    }
    if (!sink.full()) {
        throw FileError(path_, "truncated: " + std::string(what) + ": the compressed data ends after " +
                                   std::to_string(total - sink.remainingBytes()) + " of " + std::to_string(total) + " bytes");
    }
    if (!ended) throw FileError(path_, std::string(what) + ": compressed stream is truncated (its end is missing)");
}

fs::path folderOf(const fs::path& file) {
    const fs::path parent = file.parent_path();
    return parent.empty() ? fs::path(".") : parent;
}

}  // namespace bauvox::importers::io
