#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <filesystem>
#include <span>
#include <string_view>

#include "io/SampleType.hpp"

namespace bauvox::importers::io {

/// Inflates one complete zlib or gzip stream (detected from its header) held in memory into
/// exactly @p out.size() bytes. @throws FileError if the stream is corrupt, ends early, or holds
/// more than @p out.size() bytes.
void inflateExactly(const std::filesystem::path& file, std::string_view what, std::span<const std::byte> compressed,
                    std::span<std::byte> out);

/// Incremental inflation of a zlib or gzip stream into a SampleSink.
class Inflater {
public:
    Inflater(const std::filesystem::path& file, std::string_view what);
    ~Inflater();
    Inflater(const Inflater&) = delete;
    Inflater& operator=(const Inflater&) = delete;

    /// What one feed() did.
    struct Fed {
        std::size_t consumed = 0;  ///< input bytes used; feed the rest again later
        bool ended = false;        ///< the stream's end was reached
    };

    /// Feeds compressed bytes and writes what they decode to into @p sink; stops when the sink is
    /// full, the stream ends or the input is used up. @throws FileError for corrupt data.
    Fed feed(std::span<const std::byte> compressed, SampleSink& sink);
    /// Feeds bytes after the last expected sample: only the stream's end may follow.
    /// @returns true once the end was reached. @throws FileError if more data decodes.
    bool feedExpectingEnd(std::span<const std::byte> compressed);

private:
    struct State;
    std::filesystem::path file_;
    std::string what_;
    std::unique_ptr<State> state_;
};

}  // namespace bauvox::importers::io
