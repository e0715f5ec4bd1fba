#pragma once

// Helpers for the volume importer tests (beside TestSupport's writeFile/readFile): sample bytes in
// either byte order, zlib/gzip and base64 encoding, and checking that a read fails with a
// FileError that names the file and says what is wrong.

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "bauvox/core/Error.hpp"
#include "TestSupport.hpp"
#include "bauvox/core/SizeLimits.hpp"

namespace bauvox::test {

/// @p values as their in-memory bytes (little-endian on the test machines).
template <class T> std::string bytesOf(const std::vector<T>& values) {
    return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

/// @p values with each element's bytes reversed (big-endian on a little-endian machine).
template <class T> std::string swappedBytesOf(const std::vector<T>& values) {
    std::string s = bytesOf(values);
    for (std::size_t i = 0; i < s.size(); i += sizeof(T)) std::reverse(s.begin() + static_cast<std::ptrdiff_t>(i), s.begin() + static_cast<std::ptrdiff_t>(i + sizeof(T)));
    return s;
}

/// One zlib (or, with @p gzip, gzip) stream of @p data.
inline std::string compress(std::string_view data, bool gzip = false) {
    z_stream z{};
    EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, gzip ? 15 + 16 : 15, 8, Z_DEFAULT_STRATEGY), Z_OK);
    std::string out(deflateBound(&z, static_cast<uLong>(data.size())) + 32, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
    z.avail_in = static_cast<uInt>(data.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

/// Base64 of @p data (with padding).
inline std::string base64(std::string_view data) {
    static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < data.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, data.size() - i);
        std::uint32_t v = 0;
        for (std::size_t k = 0; k < 3; ++k) v = (v << 8) | (k < n ? static_cast<unsigned char>(data[i + k]) : 0u);
        for (std::size_t k = 0; k < 4; ++k) out += k <= n ? alphabet[(v >> (18 - 6 * k)) & 63] : '=';
    }
    return out;
}

/// Expects @p read to throw a FileError whose message starts with @p file's path and contains
/// @p fragment (what is wrong).
inline void expectFileError(const std::function<void()>& read, const std::filesystem::path& file, const std::string& fragment) {
    try {
        read();
        ADD_FAILURE() << "expected a FileError about " << file << " containing \"" << fragment << "\"";
    } catch (const FileError& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0u) << message;
        EXPECT_NE(message.find(fragment), std::string::npos) << "message: " << message << "\nexpected to contain: " << fragment;
    }
}


}  // namespace bauvox::test
