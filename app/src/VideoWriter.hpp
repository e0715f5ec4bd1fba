#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bauvox/core/Image.hpp"

namespace bauvox::app {

/// Writes frames as an H.264 video in an MP4 file through FFmpeg's libraries (libavformat,
/// libavcodec with libx264, libswscale). Frame i gets the presentation time i / fps exactly, so the
/// file has as many frames as were written and lasts frames / fps seconds. The file is written
/// beside its destination and renamed into place by finish(); a writer destroyed before that
/// removes its partial file.
class VideoWriter {
public:
    /// @p width and @p height must be even (4:2:0 chroma). @throws FileError.
    VideoWriter(const std::filesystem::path& file, int width, int height, int fps);
    ~VideoWriter();
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    /// Appends @p frame (the size given to the constructor). @throws FileError.
    void write(const Image& frame);
    /// Flushes the encoder, finishes the file and renames it into place. @throws FileError.
    void finish();

    /// The encoder in use ("libx264").
    std::string encoderName() const;
    std::int64_t framesWritten() const noexcept { return next_; }

private:
    struct Codec;
    /// Writes the packets the encoder has ready.
    void drain();
    [[noreturn]] void fail(const std::string& what, int code) const;

    std::filesystem::path file_;
    std::filesystem::path partial_;
    int width_;
    int height_;
    std::unique_ptr<Codec> codec_;
    std::vector<std::uint8_t> padded_;
    std::int64_t next_ = 0;
    bool finished_ = false;
};

}  // namespace bauvox::app
