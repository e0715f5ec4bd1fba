#include "VideoWriter.hpp"

#include <cstring>
#include <system_error>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "bauvox/core/Error.hpp"

namespace bauvox::app {

namespace fs = std::filesystem;

struct VideoWriter::Codec {
    AVFormatContext* format = nullptr;
    AVCodecContext* encoder = nullptr;
    AVStream* stream = nullptr;
    SwsContext* scaler = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    bool fileOpen = false;

    ~Codec() {
        av_packet_free(&packet);
        av_frame_free(&frame);
        sws_freeContext(scaler);
        avcodec_free_context(&encoder);
        if (format) {
            if (fileOpen) avio_closep(&format->pb);
            avformat_free_context(format);
        }
    }
};

namespace {

std::string avError(int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, text, sizeof text);
    return text;
}

}  // namespace

void VideoWriter::fail(const std::string& what, int code) const {
    throw FileError(file_, what + (code < 0 ? ": " + avError(code) : std::string()));
}

VideoWriter::VideoWriter(const fs::path& file, int width, int height, int fps)
    : file_(file), partial_(fs::path(file).concat(".partial")), width_(width), height_(height), codec_(std::make_unique<Codec>()) {
    if (width % 2 != 0 || height % 2 != 0) {
        throw FileError(file, "an MP4 (H.264, 4:2:0) needs an even width and height, got " + std::to_string(width) + " x " +
                                  std::to_string(height));
    }
    Codec& c = *codec_;
    // libx264 and the muxer report on stderr at the info level; bauvox prints its own summary.
    av_log_set_level(AV_LOG_ERROR);
    int rc = avformat_alloc_output_context2(&c.format, nullptr, "mp4", partial_.c_str());
    if (rc < 0 || !c.format) fail("cannot set up the MP4 muxer", rc);
    // libx264 by name: Debian's libavcodec also carries H.264 hardware encoders that need devices.
    const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
    if (!h264) throw FileError(file, "this FFmpeg (libavcodec) has no libx264 H.264 encoder; write PNGs (-o OUT_%04d.png) instead");
    c.stream = avformat_new_stream(c.format, nullptr);
    c.encoder = avcodec_alloc_context3(h264);
    if (!c.stream || !c.encoder) fail("out of memory setting up the encoder", 0);
    c.encoder->width = width;
    c.encoder->height = height;
    c.encoder->pix_fmt = AV_PIX_FMT_YUV420P;
    c.encoder->time_base = AVRational{1, fps};
    c.encoder->framerate = AVRational{fps, 1};
    c.encoder->gop_size = fps;
    // libswscale's RGB -> YUV uses the BT.601 matrix and limited range: say so in the stream.
    c.encoder->colorspace = AVCOL_SPC_SMPTE170M;
    c.encoder->color_range = AVCOL_RANGE_MPEG;
    // One encoder thread, whatever the machine: x264's output depends on its thread count (which
    // it would take from the cores, and mpirun binds ranks to cores), and the same frames must give
    // the same file in one process or gathered under MPI. Encoding is fast next to rendering.
    c.encoder->thread_count = 1;
    if (c.format->oformat->flags & AVFMT_GLOBALHEADER) c.encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* options = nullptr;
    av_dict_set(&options, "preset", "medium", 0);
    av_dict_set(&options, "crf", "18", 0);
    rc = avcodec_open2(c.encoder, h264, &options);
    av_dict_free(&options);
    if (rc < 0) fail("cannot open the H.264 encoder", rc);
    rc = avcodec_parameters_from_context(c.stream->codecpar, c.encoder);
    if (rc < 0) fail("cannot set up the video stream", rc);
    c.stream->time_base = c.encoder->time_base;
    c.stream->avg_frame_rate = c.encoder->framerate;

    c.scaler = sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, AV_PIX_FMT_YUV420P,
                              SWS_BICUBIC | SWS_BITEXACT | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
    c.frame = av_frame_alloc();
    c.packet = av_packet_alloc();
    if (!c.scaler || !c.frame || !c.packet) fail("out of memory setting up the encoder", 0);
    c.frame->format = AV_PIX_FMT_YUV420P;
    c.frame->width = width;
    c.frame->height = height;
    rc = av_frame_get_buffer(c.frame, 0);
    if (rc < 0) fail("cannot allocate a video frame", rc);
    // Zeroed, padding included, so that no stale memory can reach the encoder.
    for (AVBufferRef* buffer : c.frame->buf) {
        if (buffer) std::memset(buffer->data, 0, buffer->size);
    }

    rc = avio_open(&c.format->pb, partial_.c_str(), AVIO_FLAG_WRITE);
    if (rc < 0) fail("cannot write " + partial_.string(), rc);
    c.fileOpen = true;
    rc = avformat_write_header(c.format, nullptr);
    if (rc < 0) fail("cannot write the MP4 header", rc);
}

VideoWriter::~VideoWriter() {
    if (finished_) return;
    codec_.reset();
    std::error_code ec;
    fs::remove(partial_, ec);
}

std::string VideoWriter::encoderName() const { return codec_->encoder->codec->name; }

void VideoWriter::write(const Image& image) {
    if (image.width != width_ || image.height != height_) {
        throw FileError(file_, "frame " + std::to_string(next_) + " is " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                                   ", the video " + std::to_string(width_) + " x " + std::to_string(height_));
    }
    Codec& c = *codec_;
    int rc = av_frame_make_writable(c.frame);
    if (rc < 0) fail("cannot reuse the video frame", rc);
    // The scaler's vector code may read past the end of the last row: it gets a copy with zeroed
    // slack, so nothing behind the image can reach the encoder.
    const std::size_t bytes = image.rgba.size();
    padded_.assign(bytes + 256, 0);
    std::memcpy(padded_.data(), image.rgba.data(), bytes);
    const std::uint8_t* source[1] = {padded_.data()};
    const int stride[1] = {width_ * 4};
    sws_scale(c.scaler, source, stride, 0, height_, c.frame->data, c.frame->linesize);
    c.frame->pts = next_;
    rc = avcodec_send_frame(c.encoder, c.frame);
    if (rc < 0) fail("cannot encode frame " + std::to_string(next_), rc);
    ++next_;
    drain();
}

void VideoWriter::drain() {
    Codec& c = *codec_;
    for (;;) {
        int rc = avcodec_receive_packet(c.encoder, c.packet);
        // EAGAIN: the encoder wants more frames; EOF: flushed to the end.
        if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
        if (rc < 0) fail("cannot encode the video", rc);
        av_packet_rescale_ts(c.packet, c.encoder->time_base, c.stream->time_base);
        c.packet->stream_index = c.stream->index;
        rc = av_interleaved_write_frame(c.format, c.packet);
        if (rc < 0) fail("cannot write to " + partial_.string(), rc);
    }
}

void VideoWriter::finish() {
    Codec& c = *codec_;
    int rc = avcodec_send_frame(c.encoder, nullptr);
    if (rc < 0) fail("cannot flush the encoder", rc);
    drain();
    rc = av_write_trailer(c.format);
    if (rc < 0) fail("cannot finish the MP4", rc);
    rc = avio_closep(&c.format->pb);
    c.fileOpen = false;
    if (rc < 0) fail("cannot close " + partial_.string(), rc);
    std::error_code ec;
    fs::rename(partial_, file_, ec);
    if (ec) throw FileError(file_, "cannot move the finished video into place: " + ec.message());
    finished_ = true;
}

}  // namespace bauvox::app
