// LAS 1.0-1.4 (ASPRS LASer format): a public header block, variable-length records, then fixed
// size point records whose integer X, Y, Z become coordinates through the header's scale and
// offset. Point formats 0-5 (legacy) and 6-10 (LAS 1.4) are read; LAZ is refused.

#include <array>
#include <cmath>

#include "../ByteCursor.hpp"
#include "CloudBuilder.hpp"

namespace bauvox::importers::detail {

namespace fs = std::filesystem;

namespace {

/// Bytes of the standard part of each point format's record.
constexpr std::array<std::uint16_t, 11> kMinimumRecordLength{20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

struct LasLayout {
    bool legacy;       // formats 0-5
    int gpsTime = -1;  // byte offsets, -1 when absent
    int rgb = -1;
    int nir = -1;
};

LasLayout layoutOf(unsigned format) {
    LasLayout l{format <= 5};
    switch (format) {
        case 1: l.gpsTime = 20; break;
        case 2: l.rgb = 20; break;
        case 3: l.gpsTime = 20; l.rgb = 28; break;
        case 4: l.gpsTime = 20; break;
        case 5: l.gpsTime = 20; l.rgb = 28; break;
        case 6: l.gpsTime = 22; break;
        case 7: l.gpsTime = 22; l.rgb = 30; break;
        case 8: l.gpsTime = 22; l.rgb = 30; l.nir = 36; break;
        case 9: l.gpsTime = 22; break;
        case 10: l.gpsTime = 22; l.rgb = 30; l.nir = 36; break;
        default: break;
    }
    return l;
}

}  // namespace

PointCloudFile readLas(const fs::path& file, std::span<const char> bytes, const PointCloudReadOptions& options) {
    ByteCursor c(bytes, file);
    if (c.take(4, "file signature")[0] != 'L') throw FileError(file, "not a LAS file");
    c.seek(24, "version");
    const auto major = c.read<std::uint8_t>("version major");
    const auto minor = c.read<std::uint8_t>("version minor");
    if (major != 1 || minor > 4) {
        throw FileError(file, "LAS version " + std::to_string(major) + "." + std::to_string(minor) + " is not supported (1.0-1.4)");
    }
    c.seek(94, "header size");
    const auto headerSize = c.read<std::uint16_t>("header size");
    const auto dataOffset = c.read<std::uint32_t>("offset to point data");
    c.read<std::uint32_t>("number of variable length records");
    const auto rawFormat = c.read<std::uint8_t>("point data format");
    const auto recordLength = c.read<std::uint16_t>("point record length");
    const std::uint64_t legacyCount = c.read<std::uint32_t>("number of point records");
    // LAZ marks compression in the two high bits of the format byte (laszip sets bit 7).
    if ((rawFormat & 0xC0u) != 0) throw FileError(file, "compressed LAS is not supported, decompress it first (LAZ)");
    const unsigned format = rawFormat;
    if (format > 10) throw FileError(file, "point data format " + std::to_string(format) + " is not defined (0-10)");
    if (format >= 6 && minor < 4) throw FileError(file, "point data format " + std::to_string(format) + " needs LAS 1.4, the file is 1." + std::to_string(minor));
    if (recordLength < kMinimumRecordLength[format]) {
        throw FileError(file, "point record length " + std::to_string(recordLength) + " is shorter than point format " +
                                  std::to_string(format) + " needs (" + std::to_string(kMinimumRecordLength[format]) + ")");
    }
    const std::uint16_t minimumHeader = minor >= 4 ? 375 : (minor == 3 ? 235 : 227);
    if (headerSize < minimumHeader) {
        throw FileError(file, "header size " + std::to_string(headerSize) + " is too small for LAS 1." + std::to_string(minor) +
                                  " (" + std::to_string(minimumHeader) + ")");
    }
    c.seek(131, "scale factors");
    std::array<double, 3> scale{}, offset{};
    for (double& s : scale) s = c.read<double>("scale factor");
    for (double& o : offset) o = c.read<double>("offset");
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(scale[static_cast<std::size_t>(i)]) || scale[static_cast<std::size_t>(i)] == 0.0 ||
            !std::isfinite(offset[static_cast<std::size_t>(i)])) {
            throw FileError(file, "the header's scale or offset is not a finite non-zero number");
        }
    }
    std::uint64_t count = legacyCount;
    if (minor >= 4) {
        c.seek(247, "number of point records (64 bit)");
        const auto count64 = c.read<std::uint64_t>("number of point records");
        if (count64 != 0) count = count64;
    }
    if (dataOffset < headerSize) throw FileError(file, "the point data offset " + std::to_string(dataOffset) + " lies inside the header");
    const std::uint64_t needed = checkedMultiply(count, recordLength, "LAS point data size");
    if (dataOffset > bytes.size() || needed > bytes.size() - dataOffset) {
        throw FileError(file, "truncated: the header announces " + std::to_string(count) + " points of " + std::to_string(recordLength) +
                                  " bytes from byte " + std::to_string(dataOffset) + " (" + std::to_string(needed) +
                                  " bytes), the file has " + std::to_string(bytes.size()) + " bytes");
    }

    const LasLayout layout = layoutOf(format);
    std::vector<std::string> names{"intensity", "return_number", "number_of_returns", "classification",
                                   "scan_angle", "user_data", "point_source_id"};
    if (layout.gpsTime >= 0) names.emplace_back("gps_time");
    if (layout.rgb >= 0) {
        names.emplace_back("red");
        names.emplace_back("green");
        names.emplace_back("blue");
    }
    if (layout.nir >= 0) names.emplace_back("nir");
    CloudBuilder builder(file, names);
    builder.reserve(count);
    std::vector<double> values(names.size());
    const char* base = bytes.data() + dataOffset;
    for (std::uint64_t i = 0; i < count; ++i) {
        const char* r = base + i * recordLength;
        const auto u8 = [&](int at) { return static_cast<double>(static_cast<unsigned char>(r[at])); };
        const auto u16 = [&](int at) { return static_cast<double>(ByteCursor::decode<std::uint16_t>(r + at)); };
        const glm::dvec3 p{ByteCursor::decode<std::int32_t>(r) * scale[0] + offset[0],
                           ByteCursor::decode<std::int32_t>(r + 4) * scale[1] + offset[1],
                           ByteCursor::decode<std::int32_t>(r + 8) * scale[2] + offset[2]};
        std::size_t v = 0;
        values[v++] = u16(12);
        const auto returns = static_cast<unsigned char>(r[14]);
        if (layout.legacy) {
            values[v++] = returns & 0x07u;
            values[v++] = (returns >> 3) & 0x07u;
            values[v++] = static_cast<unsigned char>(r[15]) & 0x1Fu;
            values[v++] = static_cast<double>(static_cast<std::int8_t>(r[16]));  // whole degrees
            values[v++] = u8(17);
            values[v++] = u16(18);
        } else {
            values[v++] = returns & 0x0Fu;
            values[v++] = (returns >> 4) & 0x0Fu;
            values[v++] = u8(16);
            values[v++] = ByteCursor::decode<std::int16_t>(r + 18) * 0.006;  // 0.006 degree steps
            values[v++] = u8(17);
            values[v++] = u16(20);
        }
        if (layout.gpsTime >= 0) values[v++] = ByteCursor::decode<double>(r + layout.gpsTime);
        if (layout.rgb >= 0) {
            values[v++] = u16(layout.rgb);
            values[v++] = u16(layout.rgb + 2);
            values[v++] = u16(layout.rgb + 4);
        }
        if (layout.nir >= 0) values[v++] = u16(layout.nir);
        builder.add(p, values.data());
        reportEvery(options.progress, i + 1, count);
    }
    return builder.finish("las");
}

}  // namespace bauvox::importers::detail
