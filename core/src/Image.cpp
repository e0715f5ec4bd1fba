#include "bauvox/core/Image.hpp"

#include <png.h>

#include <cstdio>
#include <memory>
#include <string>
#include <system_error>

#include "bauvox/core/Error.hpp"

namespace bauvox {

namespace {

struct FileCloser {
    void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors through a callback that must not return; we throw through it. libpng is
// built as C but tolerates this (its state is discarded with the png_struct afterwards).
[[noreturn]] void pngError(png_structp png, png_const_charp message) {
    const auto* file = static_cast<const std::filesystem::path*>(png_get_error_ptr(png));
    throw FileError(*file, std::string("PNG error: ") + message);
}
void pngWarning(png_structp, png_const_charp) {}

}  // namespace

void writePng(const Image& image, const std::filesystem::path& file) {
    if (image.width <= 0 || image.height <= 0 ||
        image.rgba.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4) {
        throw FileError(file, "cannot write an empty or inconsistent image");
    }
    std::filesystem::path temporary = file;
    temporary += ".part";
    {
        FilePtr out(std::fopen(temporary.c_str(), "wb"));
        if (!out) throw FileError(file, "cannot open for writing: " + std::generic_category().message(errno));
        png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING,
                                                  const_cast<std::filesystem::path*>(&file), pngError, pngWarning);
        png_infop info = png ? png_create_info_struct(png) : nullptr;
        if (!info) {
            png_destroy_write_struct(&png, nullptr);
            throw FileError(file, "out of memory in libpng");
        }
        try {
            png_init_io(png, out.get());
            png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
                         PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                         PNG_FILTER_TYPE_DEFAULT);
            png_write_info(png, info);
            for (int y = 0; y < image.height; ++y) {
                png_write_row(png, const_cast<png_bytep>(image.pixel(0, y)));
            }
            png_write_end(png, nullptr);
        } catch (...) {
            png_destroy_write_struct(&png, &info);
            out.reset();
            std::filesystem::remove(temporary);
            throw;
        }
        png_destroy_write_struct(&png, &info);
        if (std::fflush(out.get()) != 0) {
            out.reset();
            std::filesystem::remove(temporary);
            throw FileError(file, "write failed: " + std::generic_category().message(errno));
        }
    }
    std::error_code ec;
    std::filesystem::rename(temporary, file, ec);
    if (ec) {
        std::filesystem::remove(temporary);
        throw FileError(file, "cannot move the written file into place: " + ec.message());
    }
}

Image readPng(const std::filesystem::path& file) {
    FilePtr in(std::fopen(file.c_str(), "rb"));
    if (!in) throw FileError(file, "cannot open: " + std::generic_category().message(errno));
    png_byte signature[8] = {};
    if (std::fread(signature, 1, 8, in.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
        throw FileError(file, "not a PNG file");
    }
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING,
                                             const_cast<std::filesystem::path*>(&file), pngError, pngWarning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info) {
        png_destroy_read_struct(&png, nullptr, nullptr);
        throw FileError(file, "out of memory in libpng");
    }
    Image image;
    try {
        png_init_io(png, in.get());
        png_set_sig_bytes(png, 8);
        png_set_user_limits(png, 1 << 15, 1 << 15);
        png_read_info(png, info);
        // Normalise every colour type and depth to 8-bit RGBA.
        png_set_expand(png);
        png_set_strip_16(png);
        png_set_gray_to_rgb(png);
        png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
        png_set_interlace_handling(png);
        png_read_update_info(png, info);
        image = Image(static_cast<int>(png_get_image_width(png, info)), static_cast<int>(png_get_image_height(png, info)));
        if (png_get_rowbytes(png, info) != static_cast<std::size_t>(image.width) * 4) {
            throw FileError(file, "unexpected PNG row layout");
        }
        std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
        for (int y = 0; y < image.height; ++y) rows[static_cast<std::size_t>(y)] = image.pixel(0, y);
        png_read_image(png, rows.data());
        png_read_end(png, nullptr);
    } catch (...) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw;
    }
    png_destroy_read_struct(&png, &info, nullptr);
    return image;
}

}  // namespace bauvox
