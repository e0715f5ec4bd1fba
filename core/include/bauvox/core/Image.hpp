#pragma once

#include <cassert>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace bauvox {

/// An 8-bit RGBA picture, rows from top to bottom (as in PNG files).
struct Image {
    int width = 0;
    int height = 0;
    /// width * height * 4 bytes.
    std::vector<std::uint8_t> rgba;

    Image() = default;
    /// A width x height image filled with transparent black. Precondition: both > 0.
    Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4, 0) {
        assert(w > 0 && h > 0);
    }
    /// Pointer to the four bytes of pixel (x, y), y counted from the top.
    std::uint8_t* pixel(int x, int y) noexcept {
        return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
    }
    const std::uint8_t* pixel(int x, int y) const noexcept {
        return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
    }
};

/// Writes @p image as an 8-bit RGBA PNG. The file is written beside its destination and renamed
/// into place, so a failure never leaves a half-written file. @throws FileError.
void writePng(const Image& image, const std::filesystem::path& file);

/// Reads any PNG as 8-bit RGBA. @throws FileError naming the file and what is wrong.
Image readPng(const std::filesystem::path& file);

}  // namespace bauvox
