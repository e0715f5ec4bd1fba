#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "ImporterTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/importers/VolumeReader.hpp"
#include "bauvox/importers/VtkFile.hpp"

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

namespace {

/// The first whitespace-separated token after @p marker in @p text.
std::string tokenAfter(const std::string& text, const std::string& marker) {
    std::size_t p = text.find(marker);
    EXPECT_NE(p, std::string::npos) << marker;
    p += marker.size();
    while (std::isspace(static_cast<unsigned char>(text[p]))) ++p;
    std::size_t e = p;
    while (!std::isspace(static_cast<unsigned char>(text[e]))) ++e;
    return text.substr(p, e - p);
}

std::vector<float> ramp(std::size_t n, float scale = 1.0f) {
    std::vector<float> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = scale * static_cast<float>(i);
    return v;
}

}  // namespace

TEST(VtkLegacyFile, ReadsIronProteinBinaryBigEndianStructuredPoints) {
    const fs::path file = test::sharedData("volume/vtk/ironProt.vtk");
    const auto v = readVolume(file);
    EXPECT_EQ(v->dims(), (Dims3{68, 68, 68}));
    EXPECT_EQ(v->scalarType(), ScalarType::UInt8);
    EXPECT_EQ(v->spacing(), glm::dvec3(1.0));
    const ValueRange r = v->valueRange();
    EXPECT_EQ(r.min, 0.0);
    EXPECT_EQ(r.max, 255.0);
    // The voxels are the 314432 bytes after the LOOKUP_TABLE line.
    const std::string text = test::readFile(file);
    const std::size_t start = text.find("LOOKUP_TABLE default\n") + std::strlen("LOOKUP_TABLE default\n");
    EXPECT_EQ(std::memcmp(text.data() + start, v->bytes().data(), v->bytes().size()), 0);
}

TEST(VtkLegacyFile, ReadsTheKitchenCfdGridResampledWithArraysByName) {
    const fs::path file = test::sharedData("cfd/kitchen.vtk");
    const auto arrays = listVtkArrays(file);
    ASSERT_GE(arrays.size(), 20u);
    EXPECT_EQ(arrays[0].name, "velocity");
    EXPECT_EQ(arrays[0].components, 3);
    EXPECT_EQ(arrays[1].name, "p1");
    const auto hpor = std::find_if(arrays.begin(), arrays.end(), [](const VtkArrayInfo& a) { return a.name == "hpor"; });
    ASSERT_NE(hpor, arrays.end());
    EXPECT_EQ(hpor->type, "bit");

    // Default: the first SCALARS array, p1; the uneven 28 x 24 x 17 grid is resampled.
    const auto p1 = readVolume(file);
    EXPECT_EQ(p1->name(), "p1");
    EXPECT_EQ(p1->scalarType(), ScalarType::Float32);
    const Box3 box = p1->localBounds();
    EXPECT_NEAR(box.min.x, 0.01, 1e-6);
    EXPECT_NEAR(box.max.x, 7.0, 1e-6);
    EXPECT_NEAR(box.max.y, 5.0, 1e-6);
    EXPECT_NEAR(box.max.z, 2.5, 1e-6);
    for (int a = 0; a < 3; ++a) {
        EXPECT_GT(p1->dims()[static_cast<std::size_t>(a)], (std::array<std::uint64_t, 3>{28, 24, 17})[static_cast<std::size_t>(a)]);
        EXPECT_LE(p1->dims()[static_cast<std::size_t>(a)], (std::array<std::uint64_t, 3>{4 * 27 + 1, 4 * 23 + 1, 4 * 16 + 1})[static_cast<std::size_t>(a)]);
    }
    // The corner sample coincides with the first grid node: its value is the file's first p1 value.
    const std::string text = test::readFile(file);
    EXPECT_FLOAT_EQ(p1->values<float>()[0], std::stof(tokenAfter(text, "SCALARS p1 float\nLOOKUP_TABLE default")));

    // A vector array by name is its magnitude; name[k] is one component.
    const auto speed = readVolume(file, {.grid = "velocity", .timeStep = std::nullopt, .progress = {}});
    const auto w = readVolume(file, {.grid = "velocity[2]", .timeStep = std::nullopt, .progress = {}});
    EXPECT_GE(speed->valueRange().min, 0.0);
    EXPECT_LT(w->valueRange().min, 0.0);
    EXPECT_GE(speed->valueRange().max + 1e-6, std::max(-w->valueRange().min, w->valueRange().max));
    // Bit arrays read as 0/1.
    const auto mask = readVolume(file, {.grid = "hpor", .timeStep = std::nullopt, .progress = {}});
    EXPECT_EQ(mask->valueRange().min, 0.0);
    EXPECT_EQ(mask->valueRange().max, 1.0);
}

TEST(VtkLegacyFile, ReadsTheOfficeBinaryStructuredGrid) {
    const auto v = readVolume(test::sharedData("cfd/office.binary.vtk"));
    EXPECT_EQ(v->name(), "scalars");
    const ValueRange r = v->valueRange();
    EXPECT_NEAR(r.min, -3.87, 0.01);
    EXPECT_NEAR(r.max, 0.72, 0.01);
    const Box3 box = v->localBounds();
    EXPECT_NEAR(box.min.x, 0.01, 1e-6);
    EXPECT_NEAR(box.max.x, 4.5, 1e-6);
    EXPECT_NEAR(box.max.y, 4.5, 1e-6);
    EXPECT_NEAR(box.max.z, 2.5, 1e-6);
}

TEST(VtkLegacyFile, ResamplingReproducesALinearFieldExactly) {
    // Trilinear interpolation reproduces f = x + 2y - 3z exactly, whatever the uneven spacing.
    test::TempDir dir;
    const std::vector<double> xs{0.0, 0.1, 0.5, 2.0}, ys{0.0, 1.0, 1.25}, zs{-1.0, 0.0};
    std::string text = "# vtk DataFile Version 3.0\nlinear\nASCII\nDATASET RECTILINEAR_GRID\nDIMENSIONS 4 3 2\n";
    const auto coords = [&](const char* name, const std::vector<double>& c) {
        text += std::string(name) + " " + std::to_string(c.size()) + " double\n";
        for (double v : c) text += std::to_string(v) + " ";
        text += "\n";
    };
    coords("X_COORDINATES", xs);
    coords("Y_COORDINATES", ys);
    coords("Z_COORDINATES", zs);
    text += "POINT_DATA 24\nSCALARS f double 1\nLOOKUP_TABLE default\n";
    for (double z : zs) {
        for (double y : ys) {
            for (double x : xs) text += std::to_string(x + 2 * y - 3 * z) + "\n";
        }
    }
    test::writeFile(dir / "r.vtk", text);
    const auto v = readVtkLegacy(dir / "r.vtk", {.array = "", .maxUpsampling = 4, .progress = {}});
    EXPECT_EQ(v->scalarType(), ScalarType::Float64);
    EXPECT_EQ(v->dims()[0], 4u * 3 + 1);  // smallest step 0.1 over 2.0 would be 20 intervals: capped at 4 x 3
    EXPECT_EQ(v->dims()[1], 6u);          // 1.25 / 0.25
    EXPECT_EQ(v->dims()[2], 2u);          // evenly spaced: kept
    for (std::uint64_t k = 0; k < v->dims()[2]; ++k) {
        for (std::uint64_t j = 0; j < v->dims()[1]; ++j) {
            for (std::uint64_t i = 0; i < v->dims()[0]; ++i) {
                const glm::dvec3 p = v->origin() + v->spacing() * glm::dvec3(i, j, k);
                EXPECT_NEAR(v->valueAt(i, j, k), p.x + 2 * p.y - 3 * p.z, 1e-9) << i << " " << j << " " << k;
            }
        }
    }
}

TEST(VtkLegacyFile, AsciiStructuredPointsWithFieldDataAndTypes) {
    test::TempDir dir;
    const std::string text =
        "# vtk DataFile Version 4.2\ntest\nASCII\nDATASET STRUCTURED_POINTS\n"
        "FIELD FieldData 1\nTIME 1 1 double\n12.5\n"
        "DIMENSIONS 3 2 1\nORIGIN 1 2 3\nSPACING 0.5 0.5 1\nPOINT_DATA 6\n"
        "SCALARS density short 1\nLOOKUP_TABLE default\n-3 -2 -1 0 1 2\n"
        "METADATA\nINFORMATION 0\n\n"
        "VECTORS flow float\n1 0 0  0 3 4  0 0 0  1 1 1  2 0 0  0 0 5\n"
        "FIELD extra 1\ncounts 1 6 int\n10 20 30 40 50 60\n";
    test::writeFile(dir / "p.vtk", text);
    const auto density = readVolume(dir / "p.vtk");
    EXPECT_EQ(density->scalarType(), ScalarType::Int16);
    EXPECT_EQ(density->values<std::int16_t>()[0], -3);
    EXPECT_EQ(density->origin(), glm::dvec3(1, 2, 3));
    EXPECT_EQ(density->spacing(), glm::dvec3(0.5, 0.5, 1));
    const auto flow = readVolume(dir / "p.vtk", {.grid = "flow", .timeStep = std::nullopt, .progress = {}});
    EXPECT_FLOAT_EQ(flow->values<float>()[1], 5.0f);
    EXPECT_FLOAT_EQ(flow->values<float>()[3], std::sqrt(3.0f));
    const auto counts = readVolume(dir / "p.vtk", {.grid = "counts", .timeStep = std::nullopt, .progress = {}});
    EXPECT_EQ(counts->scalarType(), ScalarType::Int32);
    EXPECT_EQ(counts->values<std::int32_t>()[5], 60);
}

TEST(VtkLegacyFile, ALookupTableSectionIsSkippedOnce) {
    // Found by the bad-file corpus: the fuzz seed points_ascii.vtk did not read, the LOOKUP_TABLE
    // section's data was skipped twice ("truncated: data ends after 0 of 8 values").
    test::TempDir dir;
    const std::string text =
        "# vtk DataFile Version 3.0\ntest\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 2 1\nPOINT_DATA 6\n"
        "SCALARS density short 1\nLOOKUP_TABLE default\n-3 -2 -1 0 1 2\n"
        "LOOKUP_TABLE t 2\n0 0 0 1  1 1 1 1\n"
        "SCALARS after float 1\nLOOKUP_TABLE default\n6 5 4 3 2 1\n";
    test::writeFile(dir / "t.vtk", text);
    EXPECT_EQ(readVolume(dir / "t.vtk")->values<std::int16_t>()[1], -2);
    const auto after = readVolume(dir / "t.vtk", {.grid = "after", .timeStep = std::nullopt, .progress = {}});
    EXPECT_FLOAT_EQ(after->values<float>()[0], 6.0f);
}

TEST(VtkLegacyFile, EveryBadInputGivesAClearError) {
    test::TempDir dir;
    const std::string head = "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\nPOINT_DATA 24\n";
    struct Case {
        std::string name, content, fragment;
    };
    const std::vector<Case> cases{
        {"empty.vtk", "", "file is empty"},
        {"random.vtk", "\x7f\x45\x4c\x46 not vtk", "not a valid legacy VTK file"},
        {"truncated.vtk", head + "SCALARS s float\nLOOKUP_TABLE default\n" + std::string(50, 'x'), "truncated: array \"s\" needs 96 bytes"},
        {"overflow.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4294967296 4294967296 4294967296\nPOINT_DATA 1\n", "overflows 64 bits"},
        {"count.vtk", head.substr(0, head.size() - 14) + "POINT_DATA 25\nSCALARS s float\n" + std::string(100, 'x'), "POINT_DATA 25 does not match DIMENSIONS (24 points)"},
        {"type.vtk", head + "SCALARS s quaternion\n", "data type \"quaternion\" is not supported"},
        {"garbage.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nSPACING 1 one 1\n", "SPACING: \"one\" is not a number"},
        {"asciiData.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 1\nPOINT_DATA 2\nSCALARS s float\n1.0 abc\n", "value 1 \"abc\" is not a number"},
        {"missing.vtk", head + "SCALARS s float\n" + std::string(96, '\0'), "no point-data array named \"nope\" (arrays: s)"},
        {"polydata.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n", "DATASET POLYDATA is not a grid"},
        {"mode.vtk", "# vtk DataFile Version 3.0\nt\nHEX\n", "line 3 must be ASCII or BINARY"},
        {"curvy.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS 2 2 1\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 1.5 1 0\nPOINT_DATA 4\nSCALARS s float\nLOOKUP_TABLE default\n1 2 3 4\n", "no 3-D cells"},
        {"cells.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nCELL_DATA 1\nSCALARS s float\n1\n", "holds only cell data"},
        {"keyword.vtk", head + "FROBNICATE 3\n", "unsupported keyword \"FROBNICATE\""},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        test::writeFile(dir / c.name, c.content);
        const std::string array = c.name == "missing.vtk" ? "nope" : "";
        test::expectFileError([&] { readVolume(dir / c.name, {.grid = array, .timeStep = std::nullopt, .progress = {}}); }, dir / c.name, c.fragment);
    }
}

TEST(VtiFile, ReadsTheCompressedHydrogenOrbital) {
    const auto v = readVolume(test::sharedData("volume/vtk/hydrogen.vti"));
    EXPECT_EQ(v->dims(), (Dims3{64, 64, 64}));
    EXPECT_EQ(v->scalarType(), ScalarType::Float32);
    EXPECT_EQ(v->name(), "probability_density");
    const ValueRange r = v->valueRange();
    EXPECT_EQ(r.min, 0.0);
    EXPECT_EQ(r.max, 1.0);
}

namespace {

std::string vtiFile(const std::string& fileAttributes, const std::string& arrays, const std::string& appended = {},
                    const std::string& extent = "0 3 0 2 0 1", const std::string& pieces = {}) {
    std::string s = "<?xml version=\"1.0\"?>\n<!-- a comment -->\n<VTKFile type=\"ImageData\" version=\"1.0\" " + fileAttributes +
                    ">\n  <ImageData WholeExtent=\"" + extent + "\" Origin=\"1 2 3\" Spacing=\"0.5 0.25 2\" Direction=\"1 0 0 0 1 0 0 0 1\">\n";
    s += pieces.empty() ? "  <Piece Extent=\"" + extent + "\">\n    <PointData Scalars=\"b\">\n" + arrays + "    </PointData>\n  </Piece>\n" : pieces;
    s += "  </ImageData>\n";
    if (!appended.empty()) s += "  <AppendedData encoding=\"raw\">\n   _" + appended + "\n  </AppendedData>\n";
    return s + "</VTKFile>\n";
}

std::string header32(std::size_t n) { return test::bytesOf(std::vector<std::uint32_t>{static_cast<std::uint32_t>(n)}); }

}  // namespace

TEST(VtiFile, EveryEncodingOfADataArrayReadsTheSameValues) {
    test::TempDir dir;
    const std::vector<float> values = ramp(24, 0.5f);
    const std::string raw = test::bytesOf(values);
    std::string ascii;
    for (float v : values) ascii += std::to_string(v) + " ";
    const std::string da = "      <DataArray type=\"Float32\" Name=\"";
    // A compressed array in two blocks of 64 and 32 bytes.
    const std::string z1 = test::compress(raw.substr(0, 64)), z2 = test::compress(raw.substr(64));
    const std::string zheader = test::bytesOf(std::vector<std::uint32_t>{2, 64, 32, static_cast<std::uint32_t>(z1.size()),
                                                                         static_cast<std::uint32_t>(z2.size())});
    const std::vector<std::pair<std::string, std::string>> files{
        {"ascii.vti", vtiFile("byte_order=\"LittleEndian\"", da + "a\" format=\"ascii\">\n" + ascii + "\n</DataArray>\n" + da + "b\" format=\"ascii\">" + ascii + "</DataArray>\n")},
        {"binary.vti", vtiFile("byte_order=\"LittleEndian\"", da + "b\" format=\"binary\">\n" + test::base64(header32(96)) + test::base64(raw) + "\n</DataArray>\n")},
        {"joint.vti", vtiFile("byte_order=\"LittleEndian\"", da + "b\" format=\"binary\">" + test::base64(header32(96) + raw) + "</DataArray>\n")},
        {"appended.vti", vtiFile("byte_order=\"LittleEndian\" header_type=\"UInt32\"", da + "b\" format=\"appended\" offset=\"0\"/>\n", header32(96) + raw)},
        {"appended64.vti", vtiFile("byte_order=\"LittleEndian\" header_type=\"UInt64\"", da + "b\" format=\"appended\" offset=\"0\"/>\n",
                                   test::bytesOf(std::vector<std::uint64_t>{96}) + raw)},
        {"big.vti", vtiFile("byte_order=\"BigEndian\"", da + "b\" format=\"appended\" offset=\"0\"/>\n",
                            test::swappedBytesOf(std::vector<std::uint32_t>{96}) + test::swappedBytesOf(values))},
        {"zlib.vti", vtiFile("byte_order=\"LittleEndian\" compressor=\"vtkZLibDataCompressor\"", da + "b\" format=\"appended\" offset=\"0\"/>\n",
                             zheader + z1 + z2)},
        {"zlib64.vti", vtiFile("byte_order=\"LittleEndian\" compressor=\"vtkZLibDataCompressor\"",
                               da + "b\" format=\"binary\">" + test::base64(zheader) + test::base64(z1 + z2) + "</DataArray>\n")},
    };
    for (const auto& [name, content] : files) {
        SCOPED_TRACE(name);
        test::writeFile(dir / name, content);
        const auto v = readVolume(dir / name);
        ASSERT_EQ(v->dims(), (Dims3{4, 3, 2}));
        EXPECT_EQ(v->name(), "b");  // PointData's active Scalars
        EXPECT_EQ(v->origin(), glm::dvec3(1, 2, 3));
        EXPECT_EQ(v->spacing(), glm::dvec3(0.5, 0.25, 2));
        const auto got = v->values<float>();
        EXPECT_EQ(std::vector<float>(got.begin(), got.end()), values);
    }
    // Appended base64: each array's header and data encoded separately, at a character offset.
    const std::string second = test::base64(header32(96)) + test::base64(raw);
    std::string text = vtiFile("byte_order=\"LittleEndian\"", da + "a\" format=\"appended\" offset=\"0\"/>\n" + da + "b\" format=\"appended\" offset=\"" +
                                   std::to_string(second.size()) + "\"/>\n");
    text.insert(text.find("</VTKFile>"), "<AppendedData encoding=\"base64\">_" + second + second + "</AppendedData>\n");
    test::writeFile(dir / "b64.vti", text);
    const auto v = readVti(dir / "b64.vti", {.array = "a", .maxUpsampling = 4, .progress = {}});
    EXPECT_EQ(v->values<float>()[23], values[23]);
}

TEST(VtiFile, PiecesExtentOffsetAndComponents) {
    test::TempDir dir;
    // Whole extent 2..5 x 0..2 x 0..1 in two pieces split along z; a 2-component array.
    std::string pieces;
    for (int z = 0; z < 2; ++z) {
        std::string data;
        for (int i = 0; i < 12; ++i) data += std::to_string(3 * (i + 12 * z)) + " " + std::to_string(4 * (i + 12 * z)) + " ";
        pieces += "  <Piece Extent=\"2 5 0 2 " + std::to_string(z) + " " + std::to_string(z) + "\"><PointData>"
                  "<DataArray type=\"Int16\" Name=\"v\" NumberOfComponents=\"2\" format=\"ascii\">" + data + "</DataArray></PointData></Piece>\n";
    }
    test::writeFile(dir / "p.vti", vtiFile("", "", {}, "2 5 0 2 0 1", pieces));
    const auto length = readVolume(dir / "p.vti");
    ASSERT_EQ(length->dims(), (Dims3{4, 3, 2}));
    EXPECT_EQ(length->scalarType(), ScalarType::Float32);
    EXPECT_EQ(length->origin(), glm::dvec3(1 + 0.5 * 2, 2, 3));  // the extent starts at index 2
    for (std::size_t i = 0; i < 24; ++i) EXPECT_FLOAT_EQ(length->values<float>()[i], 5.0f * static_cast<float>(i));
    const auto second = readVolume(dir / "p.vti", {.grid = "v[1]", .timeStep = std::nullopt, .progress = {}});
    EXPECT_FLOAT_EQ(second->values<float>()[23], 4.0f * 23);
}

TEST(VtiFile, EveryBadInputGivesAClearError) {
    test::TempDir dir;
    const std::string raw = test::bytesOf(ramp(24));
    const std::string da = "<DataArray type=\"Float32\" Name=\"b\" format=\"appended\" offset=\"0\"/>\n";
    const std::string zheader = test::bytesOf(std::vector<std::uint32_t>{1, 96, 96, 20});
    struct Case {
        std::string name, content, fragment;
    };
    const std::vector<Case> cases{
        {"empty.vti", "", "file is empty"},
        {"random.vti", "PK\x03\x04 a zip file", "not a valid VTK XML ImageData file"},
        {"truncated.vti", vtiFile("", da, header32(96) + raw.substr(0, 10)), "truncated"},
        {"size.vti", vtiFile("", da, header32(12) + raw), "holds 12 bytes but its extent needs 96"},
        {"huge.vti", vtiFile("", da, header32(96) + raw, "0 99999 0 99999 0 999"), "more than the memory limit"},
        {"type.vti", vtiFile("", "<DataArray type=\"String\" Name=\"b\" format=\"ascii\">x</DataArray>\n"), "type \"String\" is not supported"},
        {"garbage.vti", vtiFile("", "<DataArray type=\"Float32\" Name=\"b\" format=\"ascii\">1 2 zwei</DataArray>\n"), "value 2 \"zwei\" is not a number"},
        {"base64.vti", vtiFile("", "<DataArray type=\"Float32\" Name=\"b\" format=\"binary\">AAAA*AAA</DataArray>\n"), "is not base64"},
        {"zlib.vti", vtiFile("compressor=\"vtkZLibDataCompressor\"", da, zheader + std::string(20, 'z')), "corrupt compressed data"},
        {"blocks.vti", vtiFile("compressor=\"vtkZLibDataCompressor\"", da, test::bytesOf(std::vector<std::uint32_t>{4000000000u, 96, 96})), "inconsistent compression header"},
        {"compressor.vti", vtiFile("compressor=\"vtkLZ4DataCompressor\"", da, header32(96) + raw), "compressor \"vtkLZ4DataCompressor\" is not supported"},
        {"polydata.vti", "<?xml version=\"1.0\"?><VTKFile type=\"PolyData\"></VTKFile>", "VTK XML file of type \"PolyData\" is not ImageData"},
        {"extent.vti", vtiFile("", da, header32(96) + raw, "0 3 0 2 5 1"), "axis 2 is empty"},
        {"unclosed.vti", "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 1 0 1 0 1\"", "is not closed"},
        {"noappended.vti", vtiFile("", da), "has no <AppendedData>"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        test::writeFile(dir / c.name, c.content);
        test::expectFileError([&] { readVolume(dir / c.name); }, dir / c.name, c.fragment);
    }
    test::writeFile(dir / "a.vti", vtiFile("", da, header32(96) + raw));
    test::expectFileError([&] { readVolume(dir / "a.vti", {.grid = "nope", .timeStep = std::nullopt, .progress = {}}); }, dir / "a.vti",
                          "no point-data array named \"nope\" (arrays: b)");
    test::expectFileError([&] { readVolume(dir / "a.vti", {.grid = "b[1]", .timeStep = std::nullopt, .progress = {}}); }, dir / "a.vti",
                          "has 1 component(s); component 1 does not exist");
}
