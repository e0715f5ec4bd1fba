#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/PointCloudReader.hpp"

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

namespace {

template <class T> void put(std::string& out, T value, std::endian order = std::endian::little) {
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (order != std::endian::native) {
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    }
    out.append(raw, sizeof(T));
}

template <class T> void putAt(std::string& out, std::size_t at, T value) { std::memcpy(out.data() + at, &value, sizeof(T)); }

std::string errorOf(const fs::path& file, const PointCloudReadOptions& options = {}) {
    try {
        readPointCloud(file, options);
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

void expectBounds(const Box3& b, glm::dvec3 min, glm::dvec3 max, double tolerance) {
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(b.min[a], min[a], tolerance) << "axis " << a;
        EXPECT_NEAR(b.max[a], max[a], tolerance) << "axis " << a;
    }
}

/// LZF output made of literal runs only: valid input for any LZF decoder.
std::string lzfLiterals(const std::string& data) {
    std::string out;
    for (std::size_t i = 0; i < data.size(); i += 32) {
        const std::size_t n = std::min<std::size_t>(32, data.size() - i);
        out += static_cast<char>(n - 1);
        out += data.substr(i, n);
    }
    return out;
}

/// A minimal LAS 1.4 file with @p count points of @p format; point i is at (i, 2i, 3i) * 0.001 + offset.
std::string lasFile(unsigned format, std::uint32_t count, std::uint16_t extraBytes = 0) {
    static const std::uint16_t lengths[] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
    const std::uint16_t length = static_cast<std::uint16_t>(lengths[format] + extraBytes);
    std::string h(375, '\0');
    std::memcpy(h.data(), "LASF", 4);
    h[24] = 1;
    h[25] = 4;
    putAt<std::uint16_t>(h, 94, 375);
    putAt<std::uint32_t>(h, 96, 375);
    h[104] = static_cast<char>(format);
    putAt<std::uint16_t>(h, 105, length);
    putAt<std::uint32_t>(h, 107, format < 6 ? count : 0);
    for (int a = 0; a < 3; ++a) putAt<double>(h, 131 + 8 * static_cast<std::size_t>(a), 0.001);
    putAt<double>(h, 155, 500000.0);
    putAt<double>(h, 163, 5400000.0);
    putAt<double>(h, 171, 100.0);
    putAt<std::uint64_t>(h, 247, count);
    for (std::uint32_t i = 0; i < count; ++i) {
        std::string r(length, '\0');
        putAt<std::int32_t>(r, 0, static_cast<std::int32_t>(i));
        putAt<std::int32_t>(r, 4, static_cast<std::int32_t>(2 * i));
        putAt<std::int32_t>(r, 8, static_cast<std::int32_t>(3 * i));
        putAt<std::uint16_t>(r, 12, static_cast<std::uint16_t>(100 + i));
        if (format < 6) {
            r[14] = static_cast<char>(2 | (3 << 3));  // return 2 of 3
            r[15] = 6;                                // building
        } else {
            r[14] = static_cast<char>(2 | (3 << 4));
            r[16] = 6;
        }
        const int gps = format == 0 || format == 2 ? -1 : (format < 6 ? 20 : 22);
        if (gps >= 0 && format != 2) putAt<double>(r, static_cast<std::size_t>(gps), 1000.5 + i);
        const int rgb = format == 2 ? 20 : (format == 3 || format == 5 ? 28 : (format == 7 || format == 8 || format == 10 ? 30 : -1));
        if (rgb >= 0) putAt<std::uint16_t>(r, static_cast<std::size_t>(rgb), 65535);
        h += r;
    }
    return h;
}

}  // namespace

TEST(PointCloudReader, RealFilesLoadWithTheirKnownCountsAndBounds) {
    const PointCloudFile bunny = readPointCloud(test::sharedData("pointcloud/bunny.pcd"));
    EXPECT_EQ(bunny.format, "pcd");
    EXPECT_EQ(bunny.cloud.size(), 397u);
    expectBounds(bunny.cloud.bounds(), {-0.093938, 0.03742, -0.055026}, {0.059562, 0.1845, 0.057803}, 1e-7);

    const PointCloudFile office = readPointCloud(test::sharedData("pointcloud/office1.pcd"));  // binary_compressed
    EXPECT_EQ(office.cloud.size(), 254456u);
    EXPECT_EQ(office.invalidPoints, 307200u - 254456u);
    expectBounds(office.cloud.bounds(), {-2.65, -2.20, 1.83}, {1.50, 1.58, 5.36}, 0.01);
    EXPECT_EQ(office.cloud.columnNames(), (std::vector<std::string>{"x", "y", "z", "red", "green", "blue"}));
    double maxRed = 0;
    for (double r : office.cloud.field("red")->values) maxRed = std::max(maxRed, r);
    EXPECT_GT(maxRed, 100.0);
    EXPECT_LE(maxRed, 255.0);

    const PointCloudFile ply = readPointCloud(test::sharedData("pointcloud/bunny.ply"));
    EXPECT_EQ(ply.format, "ply");
    EXPECT_EQ(ply.cloud.size(), 35947u);
    expectBounds(ply.cloud.bounds(), {-0.0946899, 0.0329874, -0.0618736}, {0.0610091, 0.187321, 0.0587997}, 1e-7);
    EXPECT_EQ(ply.cloud.columnNames(), (std::vector<std::string>{"x", "y", "z", "confidence", "intensity"}));

    const PointCloudFile simple = readPointCloud(test::sharedData("pointcloud/simple.las"));
    EXPECT_EQ(simple.format, "las");
    EXPECT_EQ(simple.cloud.size(), 1065u);
    // Scale 0.01 and the offsets applied in double precision: the centimetres are exact.
    expectBounds(simple.cloud.bounds(), {635619.85, 848899.70, 406.59}, {638982.55, 853535.43, 586.38}, 1e-6);
    EXPECT_NEAR(simple.cloud.positions()[0].x, 637012.24, 1e-6);
    EXPECT_NEAR(simple.cloud.positions()[0].y, 849028.31, 1e-6);
    EXPECT_EQ(simple.cloud.field("intensity")->values[0], 143.0);
    EXPECT_EQ(simple.cloud.field("red")->values[0], 68.0);
    EXPECT_NEAR(simple.cloud.field("gps_time")->values[0], 245380.78254962614, 1e-9);

    const PointCloudFile autzen = readPointCloud(test::sharedData("pointcloud/autzen_trim.las"));
    EXPECT_EQ(autzen.cloud.size(), 110000u);
    expectBounds(autzen.cloud.bounds(), {636001.76, 848935.20, 406.26}, {637179.22, 849497.90, 520.51}, 1e-6);
}

TEST(PointCloudReader, LazIsRefusedWithAClearMessage) {
    const fs::path laz = test::sharedData("pointcloud/autzen_trim.laz");
    EXPECT_EQ(errorOf(laz), laz.string() + ": compressed LAS is not supported, decompress it first (LAZ)");
}

TEST(PointCloudReader, DescribeGivesTheInfoJson) {
    const PointCloudInfo info = describePointCloud(test::sharedData("pointcloud/bunny.ply"));
    EXPECT_EQ(info.count, 35947u);
    const std::string json = pointCloudInfoJson(info);
    EXPECT_EQ(json.rfind(R"({"kind":"points","format":"ply","count":35947,"invalid":0,"bounds":[[)", 0), 0u) << json;
    EXPECT_NE(json.find(R"("fields":["x","y","z","confidence","intensity"]})"), std::string::npos) << json;
}

TEST(PointCloudReader, ReadsEveryLasPointFormatWithScaleAndOffset) {
    test::TempDir dir;
    for (unsigned format = 0; format <= 10; ++format) {
        const fs::path file = test::writeFile(dir / std::string("f").append(std::to_string(format)).append(".las"), lasFile(format, 5, format == 3 ? 4 : 0));
        const PointCloudFile read = readPointCloud(file);
        ASSERT_EQ(read.cloud.size(), 5u) << format;
        EXPECT_NEAR(read.cloud.positions()[4].x, 500000.004, 1e-9) << format;
        EXPECT_NEAR(read.cloud.positions()[4].y, 5400000.008, 1e-9) << format;
        EXPECT_NEAR(read.cloud.positions()[4].z, 100.012, 1e-9) << format;
        EXPECT_EQ(read.cloud.field("intensity")->values[4], 104.0) << format;
        EXPECT_EQ(read.cloud.field("return_number")->values[0], 2.0) << format;
        EXPECT_EQ(read.cloud.field("number_of_returns")->values[0], 3.0) << format;
        EXPECT_EQ(read.cloud.field("classification")->values[0], 6.0) << format;
        const bool hasGps = format != 0 && format != 2;
        EXPECT_EQ(read.cloud.field("gps_time") != nullptr, hasGps) << format;
        if (hasGps) {
            EXPECT_EQ(read.cloud.field("gps_time")->values[3], 1003.5) << format;
        }
        const bool hasRgb = format == 2 || format == 3 || format == 5 || format == 7 || format == 8 || format == 10;
        ASSERT_EQ(read.cloud.field("red") != nullptr, hasRgb) << format;
        if (hasRgb) {
            EXPECT_EQ(read.cloud.field("blue")->values[1], 0.0) << format;
        }
        EXPECT_EQ(read.cloud.field("nir") != nullptr, format == 8 || format == 10) << format;
    }
}

TEST(PointCloudReader, LasBadHeadersGiveClearErrors) {
    test::TempDir dir;
    std::string lying = lasFile(1, 10);
    putAt<std::uint64_t>(lying, 247, 1'000'000'000'000ull);  // absurd count
    EXPECT_NE(errorOf(test::writeFile(dir / "lying.las", lying)).find("truncated: the header announces 1000000000000 points"), std::string::npos);
    std::string shortRecord = lasFile(3, 2);
    putAt<std::uint16_t>(shortRecord, 105, 20);
    EXPECT_NE(errorOf(test::writeFile(dir / "short.las", shortRecord)).find("point record length 20 is shorter than point format 3 needs (34)"), std::string::npos);
    std::string badFormat = lasFile(1, 2);
    badFormat[104] = 11;
    EXPECT_NE(errorOf(test::writeFile(dir / "fmt.las", badFormat)).find("point data format 11 is not defined"), std::string::npos);
    std::string zeroScale = lasFile(1, 2);
    putAt<double>(zeroScale, 131, 0.0);
    EXPECT_NE(errorOf(test::writeFile(dir / "scale.las", zeroScale)).find("scale or offset"), std::string::npos);
    std::string version = lasFile(1, 2);
    version[25] = 9;
    EXPECT_NE(errorOf(test::writeFile(dir / "version.las", version)).find("LAS version 1.9 is not supported"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "stub.las", "LASF\x01")).find("truncated"), std::string::npos);
}

TEST(PointCloudReader, ReadsPcdAsciiBinaryAndCompressedAlike) {
    test::TempDir dir;
    const std::string header = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity rgb normal\nSIZE 8 8 8 2 4 4\n"
                               "TYPE F F F U F F\nCOUNT 1 1 1 1 1 3\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";
    const double xs[] = {500000.125, 500001.25, std::nan("")};
    const float rgb = std::bit_cast<float>(0x00FF8001u);
    std::string binary, fieldMajor;
    std::string ascii = header + "DATA ascii\n";
    for (int i = 0; i < 3; ++i) {
        put<double>(binary, xs[i]);
        put<double>(binary, 2.5 * i);
        put<double>(binary, -1.0);
        put<std::uint16_t>(binary, static_cast<std::uint16_t>(7 * i));
        put<float>(binary, rgb);
        for (int k = 0; k < 3; ++k) put<float>(binary, static_cast<float>(k + i));
        char line[256];
        std::snprintf(line, sizeof line, "%s %.17g -1 %d %.9g %d %d %d\n", i == 2 ? "nan" : std::to_string(xs[i]).c_str(), 2.5 * i,
                      7 * i, static_cast<double>(rgb), i, i + 1, i + 2);
        ascii += line;
    }
    // Field-major layout of binary_compressed.
    const std::size_t sizes[] = {8, 8, 8, 2, 4, 12};
    std::size_t recordOffset[6] = {0};
    for (int f = 1; f < 6; ++f) recordOffset[f] = recordOffset[f - 1] + sizes[f - 1];
    for (int f = 0; f < 6; ++f) {
        for (int i = 0; i < 3; ++i) fieldMajor += binary.substr(static_cast<std::size_t>(i) * 42 + recordOffset[f], sizes[f]);
    }
    std::string compressed = header + "DATA binary_compressed\n";
    const std::string packed = lzfLiterals(fieldMajor);
    put<std::uint32_t>(compressed, static_cast<std::uint32_t>(packed.size()));
    put<std::uint32_t>(compressed, static_cast<std::uint32_t>(fieldMajor.size()));
    compressed += packed;

    for (const auto& [name, bytes] : {std::pair{std::string("a.pcd"), ascii}, {std::string("b.pcd"), header + "DATA binary\n" + binary},
                                      {std::string("c.pcd"), compressed}}) {
        const PointCloudFile read = readPointCloud(test::writeFile(dir / name, bytes));
        ASSERT_EQ(read.cloud.size(), 2u) << name;
        EXPECT_EQ(read.invalidPoints, 1u) << name;
        EXPECT_EQ(read.cloud.columnNames(),
                  (std::vector<std::string>{"x", "y", "z", "intensity", "red", "green", "blue", "normal_0", "normal_1", "normal_2"}))
            << name;
        EXPECT_NEAR(read.cloud.positions()[1].x, 500001.25, name == "a.pcd" ? 1e-6 : 0.0) << name;
        EXPECT_EQ(read.cloud.field("intensity")->values[1], 7.0) << name;
        EXPECT_EQ(read.cloud.field("red")->values[0], 255.0) << name;
        EXPECT_EQ(read.cloud.field("green")->values[0], 128.0) << name;
        EXPECT_EQ(read.cloud.field("blue")->values[0], 1.0) << name;
        EXPECT_EQ(read.cloud.field("normal_2")->values[1], 3.0) << name;
    }
}

TEST(PointCloudReader, PcdBadHeadersGiveClearErrors) {
    test::TempDir dir;
    const std::string start = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
    EXPECT_NE(errorOf(test::writeFile(dir / "a.pcd", start + "WIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n")).find("POINTS 3 does not equal WIDTH x HEIGHT = 4"),
              std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "b.pcd", start + "WIDTH 5000000000\nHEIGHT 5000000000\nDATA binary\n")).find("WIDTH x HEIGHT"),
              std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "c.pcd", start + "WIDTH 1000\nPOINTS 1000\nDATA binary\n" + std::string(24, '\0'))).find("truncated"),
              std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "d.pcd", start + "WIDTH 2\nPOINTS 2\nDATA ascii\n1 2 3\n1 2 x\n")).find("data row 2: value 3: \"x\" is not a number"),
              std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "e.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n")).find("SIZE 3 is invalid"),
              std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "f.pcd", "VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n")).find("needs the fields x, y and z"),
              std::string::npos);
    std::string corrupt = start + "WIDTH 2\nPOINTS 2\nDATA binary_compressed\n";
    put<std::uint32_t>(corrupt, 3);
    put<std::uint32_t>(corrupt, 24);
    corrupt += std::string("\x40\x00\x00", 3);  // a back reference before any output
    EXPECT_NE(errorOf(test::writeFile(dir / "g.pcd", corrupt)).find("LZF data is corrupt"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "h.pcd", start + "WIDTH 1\n")).find("no DATA line"), std::string::npos);
}

TEST(PointCloudReader, ReadsPlyInAllThreeEncodings) {
    test::TempDir dir;
    const auto header = [](const char* format) {
        return std::string("ply\nformat ") + format + " 1.0\ncomment test\nelement camera 1\nproperty list uchar float view\n"
               "element vertex 2\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
               "property list uchar int flags\nproperty float intensity\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    };
    const std::string ascii = header("ascii") + "2 1.5 2.5\n500000.125 1 2 200 2 7 8 0.5\n500001.5 3 4 10 0 0.25\n3 0 1 1\n";
    for (std::endian order : {std::endian::little, std::endian::big}) {
        std::string body;
        put<std::uint8_t>(body, 2);
        put<float>(body, 1.5f, order);
        put<float>(body, 2.5f, order);
        const double rows[2][3] = {{500000.125, 1, 2}, {500001.5, 3, 4}};
        for (int i = 0; i < 2; ++i) {
            for (double v : rows[i]) put<double>(body, v, order);
            put<std::uint8_t>(body, i == 0 ? 200 : 10);
            put<std::uint8_t>(body, i == 0 ? 2 : 0);
            if (i == 0) {
                put<std::int32_t>(body, 7, order);
                put<std::int32_t>(body, 8, order);
            }
            put<float>(body, i == 0 ? 0.5f : 0.25f, order);
        }
        const std::string file = header(order == std::endian::little ? "binary_little_endian" : "binary_big_endian") + body;
        const PointCloudFile read = readPointCloud(test::writeFile(dir / (order == std::endian::little ? "le.ply" : "be.ply"), file));
        ASSERT_EQ(read.cloud.size(), 2u);
        EXPECT_EQ(read.cloud.positions()[0].x, 500000.125);
        EXPECT_EQ(read.cloud.positions()[1].z, 4.0);
        EXPECT_EQ(read.cloud.field("red")->values[0], 200.0);
        EXPECT_EQ(read.cloud.field("intensity")->values[1], 0.25);
    }
    const PointCloudFile read = readPointCloud(test::writeFile(dir / "a.ply", ascii));
    ASSERT_EQ(read.cloud.size(), 2u);
    EXPECT_EQ(read.cloud.columnNames(), (std::vector<std::string>{"x", "y", "z", "red", "intensity"}));
    EXPECT_EQ(read.cloud.positions()[1].x, 500001.5);
}

TEST(PointCloudReader, PlyBadInputGivesClearErrors) {
    test::TempDir dir;
    const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    EXPECT_NE(errorOf(test::writeFile(dir / "a.ply", head + std::string(12, '\0'))).find("truncated: 1000000000000 vertices"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "b.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5 abc\n"))
                  .find("line 9: vertex 1 property z: \"abc\" is not a number"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "c.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n"))
                  .find("truncated"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "d.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n")).find("unknown property type \"float128\""),
              std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "e.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int i\nend_header\n3 0 1 2\n")).find("has no vertex element"),
              std::string::npos);
    const std::string lists = "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uint int i\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    std::string hugeList = lists;
    put<std::uint32_t>(hugeList, 4000000000u);
    EXPECT_NE(errorOf(test::writeFile(dir / "f.ply", hugeList)).find("list length"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "g.ply", "ply\nformat ascii 1.0\nelement vertex 1\n")).find("no end_header"), std::string::npos);
}

TEST(PointCloudReader, ReadsTextWithHeaderDelimiterAndColumnMapping) {
    test::TempDir dir;
    const PointCloudFile csv = readPointCloud(test::writeFile(dir / "a.csv", "X,Y,Z,Intensity\n636001.761,848935.203,406.26,12\n1,2,3,4\n"));
    ASSERT_EQ(csv.cloud.size(), 2u);
    EXPECT_EQ(csv.cloud.positions()[0].x, 636001.761);
    EXPECT_EQ(csv.cloud.columnNames(), (std::vector<std::string>{"x", "y", "z", "intensity"}));

    const PointCloudFile xyz = readPointCloud(test::writeFile(dir / "b.xyz", "# scan\n1 2 3 0.5 9\n4\t5 6 0.25 8\n"));
    EXPECT_EQ(xyz.cloud.columnNames(), (std::vector<std::string>{"x", "y", "z", "column4", "column5"}));
    EXPECT_EQ(xyz.cloud.field("column4")->values[1], 0.25);

    PointCloudReadOptions mapping;
    mapping.columns = {"value", "x", "-", "y", "z"};
    const PointCloudFile mapped = readPointCloud(test::writeFile(dir / "c.txt", "7;1;99;2;3\n8;4;99;5;6\n"), mapping);
    EXPECT_EQ(mapped.cloud.positions()[1], glm::dvec3(4, 5, 6));
    EXPECT_EQ(mapped.cloud.columnNames(), (std::vector<std::string>{"x", "y", "z", "value"}));

    const PointCloudFile cloudCompare = readPointCloud(test::writeFile(dir / "d.txt", "//X,Y,Z,Scalar\n1,2,3,4\n"));
    EXPECT_NE(cloudCompare.cloud.field("scalar"), nullptr);
}

TEST(PointCloudReader, TextErrorsNameTheLine) {
    test::TempDir dir;
    const fs::path bad = test::writeFile(dir / "a.xyz", "1 2 3\n4 5 6\n7 8 nine\n");
    EXPECT_EQ(errorOf(bad), bad.string() + ": line 3: column 3 (\"z\"): \"nine\" is not a number");
    EXPECT_NE(errorOf(test::writeFile(dir / "b.xyz", "1 2 3\n4 5\n")).find("line 2: has 2 columns, expected at least 3"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "c.csv", "a,b,c\n1,2,3\n")).find("names no x, y and z"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "d.csv", "# only a comment\n")).find("has no points"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "e.csv", "")).find("file is empty"), std::string::npos);
    EXPECT_NE(errorOf(dir / "missing.pcd").find("no such file"), std::string::npos);
    EXPECT_NE(errorOf(test::writeFile(dir / "f.e57", "x")).find("unsupported point cloud format"), std::string::npos);
}
