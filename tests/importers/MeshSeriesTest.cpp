// Time series of mesh files: ParaView .pvd collections and VTK .series JSON. The hotRoom's
// foamToVTK export as a series against each of its files read alone; hand-written parts joined
// per time with a linear field reproduced; hostile indexes (paths leaving the folder, missing
// files, duplicate times, absurd counts, steps that disagree) ending in clean errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ImporterTestSupport.hpp"
#include "MeshTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/UnstructuredFile.hpp"
#include "bauvox/importers/UnstructuredResampler.hpp"
#include "bauvox/importers/VolumeImporter.hpp"
#include "bauvox/importers/VolumeReader.hpp"

namespace bauvox::importers {
namespace {

namespace fs = std::filesystem;
using test::expectFileError;
using test::expectSameMesh;
using test::sharedData;
using test::TempDir;
using test::ThroughTheReaderProcess;
using test::writeFile;

const std::vector<int> kHotRoomTimes{0, 500, 1000};

/// A folder holding links to the hotRoom's foamToVTK files (the shared data stays where it is).
void linkHotRoomExport(const TempDir& dir) {
    for (const int t : kHotRoomTimes) {
        const std::string name = "hotroom_" + std::to_string(t) + ".vtk";
        fs::create_symlink(sharedData("cfd/openfoam_hotroom/VTK/" + name), dir / name);
    }
}

TEST(MeshSeries, hotRoomExportAsSeriesAndCollectionEqualsEachFileReadAlone) {
    TempDir dir;
    linkHotRoomExport(dir);
    // Listed out of order: the series is sorted by time.
    const fs::path series = writeFile(dir / "hotroom.vtk.series",
                                      R"({"file-series-version":"1.0","files":[{"name":"hotroom_1000.vtk","time":1000},)"
                                      R"({"name":"hotroom_0.vtk","time":0},{"name":"./hotroom_500.vtk","time":500}]})");
    const fs::path pvd = writeFile(dir / "hotroom.pvd", "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n"
                                                        "<!-- <DataSet timestep=\"7\" file=\"commented-out.vtk\"/> -->\n"
                                                        "<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"hotroom_0.vtk\"/>\n"
                                                        "<DataSet timestep='500' part='0' file='hotroom_500.vtk'/>\n"
                                                        "<DataSet file=\"hotroom_1000.vtk\" timestep=\"1e3\"/>\n</Collection>\n</VTKFile>\n");
    EXPECT_EQ(volumeImporterFor(series).format(), "vtk-series");
    EXPECT_EQ(volumeImporterFor(pvd).format(), "pvd");

    const UnstructuredMesh whole = readUnstructuredMesh(series);
    EXPECT_EQ(whole.times, (std::vector<double>{0.0, 500.0, 1000.0}));
    expectSameMesh(readUnstructuredMesh(pvd), whole, "the .pvd against the .series");
    for (std::size_t s = 0; s < kHotRoomTimes.size(); ++s) {
        const UnstructuredMesh alone = readUnstructuredMesh(dir / ("hotroom_" + std::to_string(kHotRoomTimes[s]) + ".vtk"));
        // One step of the series reads only that file: the same mesh as the file (foamToVTK's
        // TimeValue is the series' time).
        expectSameMesh(readUnstructuredMesh(series, {.timeStep = s, .progress = {}}), alone, "step " + std::to_string(s));
        // In the whole series, each field's step s is that file's.
        for (const UnstructuredField& f : alone.fields) {
            const auto it = std::find_if(whole.fields.begin(), whole.fields.end(),
                                         [&](const UnstructuredField& g) { return g.name == f.name && g.location == f.location; });
            ASSERT_NE(it, whole.fields.end()) << f.name;
            EXPECT_EQ(it->steps[s], f.steps[0]) << f.name << " step " << s;
        }
    }
    // T.orig is written at time 0 only: the series has it there and nowhere else.
    const UnstructuredField* orig = whole.field("T.orig");
    ASSERT_NE(orig, nullptr);
    EXPECT_FALSE(orig->steps[0].empty());
    EXPECT_TRUE(orig->steps[1].empty());
    EXPECT_TRUE(orig->steps[2].empty());

    // Through the reader process (each entry's VTK read in the child): the same mesh.
    {
        const ThroughTheReaderProcess reader(true);
        expectSameMesh(readUnstructuredMesh(series), whole, "through the reader process");
    }

    // Resampled: a volume of three steps with the series' times, each the file's own volume.
    const auto volume = readUnstructuredVolume(series, {.field = "T", .timeStep = std::nullopt, .interpolation = std::nullopt, .spacing = 0.5,
                                                        .samplesAlongLongestAxis = 0, .progress = {}});
    ASSERT_EQ(volume->timeStepCount(), 3u);
    EXPECT_EQ(volume->times(), (std::vector<double>{0.0, 500.0, 1000.0}));
    const auto last = readUnstructuredVolume(dir / "hotroom_1000.vtk", {.field = "T", .timeStep = std::nullopt, .interpolation = std::nullopt,
                                                                        .spacing = 0.5, .samplesAlongLongestAxis = 0, .progress = {}});
    ASSERT_EQ(last->dims(), volume->dims());
    const auto a = volume->values<float>(2);
    const auto b = last->values<float>(0);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin()));

    const VolumeFileContents contents = volumeImporterFor(pvd).contents(pvd);
    ASSERT_TRUE(contents.mesh);
    EXPECT_EQ(contents.mesh->cells, 4000u);
    EXPECT_EQ(contents.mesh->times, (std::vector<double>{0.0, 500.0, 1000.0}));
}

TEST(MeshSeries, progressRunsForwardAndCancellingStopsTheRead) {
    TempDir dir;
    linkHotRoomExport(dir);
    const fs::path series = writeFile(dir / "h.vtk.series", R"({"file-series-version":"1.0","files":[{"name":"hotroom_0.vtk","time":0},)"
                                                            R"({"name":"hotroom_500.vtk","time":500},{"name":"hotroom_1000.vtk","time":1000}]})");
    std::vector<double> fractions;
    (void)readUnstructuredMesh(series, {.timeStep = std::nullopt, .progress = [&](double f, std::string_view) {
                                            fractions.push_back(f);
                                            return true;
                                        }});
    ASSERT_GE(fractions.size(), 3u);
    EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
    EXPECT_LT(fractions.back(), 1.0);
    EXPECT_GE(fractions.back(), 2.0 / 3.0);  // the last entry reached
    int calls = 0;
    EXPECT_THROW((void)readUnstructuredMesh(series, {.timeStep = std::nullopt, .progress = [&](double, std::string_view) { return ++calls < 2; }}), Cancelled);
    EXPECT_EQ(calls, 2);
}

/// f = 2x + 3y - z + 1 (+ 10 per step): reproduced exactly by point interpolation in hexahedra.
double linear(double x, double y, double z) { return 2 * x + 3 * y - z + 1; }

/// A legacy file of one unit-cube hexahedron at x0 with the point field f (+ @p offset), the cell
/// field "part" = @p x0, and a vector field "v" of @p vectorComponents (0: none).
std::string hexFile(double x0, double offset, int vectorComponents = 3, int cubes = 1) {
    std::string points, values, vectors;
    // Corners in VTK hexahedron order: bottom 0-1-2-3, top 4-5-6-7.
    const double corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    std::string cells;
    for (int c = 0; c < cubes; ++c) {
        cells += "8";
        for (int p = 0; p < 8; ++p) {
            const double x = x0 + c + corner[p][0], y = corner[p][1], z = corner[p][2];
            points += std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\n";
            values += std::to_string(linear(x, y, z) + offset) + " ";
            for (int k = 0; k < vectorComponents; ++k) vectors += std::to_string(k + offset) + " ";
            cells.append(" ").append(std::to_string(8 * c + p));
        }
        cells += "\n";
    }
    const std::string count = std::to_string(8 * cubes);
    std::string text = "# vtk DataFile Version 4.2\npart\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS " + count + " double\n" + points +
                       "CELLS " + std::to_string(cubes) + " " + std::to_string(9 * cubes) + "\n" + cells + "CELL_TYPES " + std::to_string(cubes) + "\n";
    for (int c = 0; c < cubes; ++c) text += "12\n";
    text += "CELL_DATA " + std::to_string(cubes) + "\nSCALARS part double 1\nLOOKUP_TABLE default\n";
    for (int c = 0; c < cubes; ++c) text += std::to_string(x0) + "\n";
    text += "POINT_DATA " + count + "\nSCALARS f double 1\nLOOKUP_TABLE default\n" + values + "\n";
    if (vectorComponents > 0) text += "FIELD extra 1\nv " + std::to_string(vectorComponents) + " " + count + " double\n" + vectors + "\n";
    return text;
}

std::string collection(const std::vector<std::string>& dataSets) {
    std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
    for (const std::string& d : dataSets) text += "  <DataSet " + d + "/>\n";
    return text + "</Collection>\n</VTKFile>\n";
}

TEST(MeshSeries, partsOfOneTimeAreJoinedIntoOneMesh) {
    // Two times, each of two parts: the cubes [0,1] and [1,2] along x; f gains 10 per step.
    TempDir dir;
    fs::create_directory(dir / "steps");
    for (int t = 0; t < 2; ++t) {
        writeFile(dir / "steps" / ("a" + std::to_string(t) + ".vtk"), hexFile(0.0, 10.0 * t));
        writeFile(dir / "steps" / ("b" + std::to_string(t) + ".vtk"), hexFile(1.0, 10.0 * t));
    }
    const fs::path pvd = writeFile(dir / "parts.pvd", collection({R"(timestep="0.25" part="1" file="steps/b0.vtk")", R"(timestep="0.25" part="0" file="steps/a0.vtk")",
                                                                 R"(timestep="0.5" part="0" file="steps/a1.vtk")", R"(timestep="0.5" part="1" file="steps/b1.vtk")"}));
    const UnstructuredMesh mesh = readUnstructuredMesh(pvd);
    EXPECT_EQ(mesh.times, (std::vector<double>{0.25, 0.5}));
    ASSERT_EQ(mesh.cellCount(), 2u);
    EXPECT_EQ(mesh.points.size(), 16u);
    EXPECT_EQ(mesh.validate(), std::nullopt);
    // Part 0 first whatever the listing's order: cell 0 is the cube at x = 0.
    const UnstructuredField* part = mesh.field("part");
    ASSERT_NE(part, nullptr);
    EXPECT_EQ(part->steps[0], (std::vector<float>{0.0f, 1.0f}));

    UnstructuredResampleOptions options;
    options.field = "f";
    options.spacing = 0.125;
    options.interpolation = CellInterpolation::Point;
    const auto result = resampleUnstructured(mesh, options);
    const Volume& v = *result.volume;
    ASSERT_EQ(v.timeStepCount(), 2u);
    EXPECT_EQ(v.dims()[0], 17u);  // both cubes: x from 0 to 2
    std::uint64_t checked = 0;
    for (std::size_t s = 0; s < 2; ++s)
        for (std::uint64_t k = 0; k < v.dims()[2]; ++k)
            for (std::uint64_t j = 0; j < v.dims()[1]; ++j)
                for (std::uint64_t i = 0; i < v.dims()[0]; ++i) {
                    const double value = v.valueAt(i, j, k, s);
                    ASSERT_FALSE(std::isnan(value)) << i << " " << j << " " << k;
                    const glm::dvec3 p = v.origin() + v.spacing() * glm::dvec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
                    EXPECT_NEAR(value, linear(p.x, p.y, p.z) + 10.0 * static_cast<double>(s), 1e-4);
                    ++checked;
                }
    EXPECT_EQ(checked, 2u * 17 * 9 * 9);
}

TEST(MeshSeries, curvilinearStructuredGridsMakeASeriesToo) {
    // A sheared 3 x 2 x 2 .vts at two times (the field + 1 at the second): one mesh of two steps.
    TempDir dir;
    for (int t = 0; t < 2; ++t) {
        std::string pts, values;
        for (int k = 0; k < 2; ++k)
            for (int j = 0; j < 2; ++j)
                for (int i = 0; i < 3; ++i) {
                    const glm::dvec3 p(i + 0.3 * j, j + 0.2 * k, k + 0.1 * i);
                    pts += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + " ";
                    values += std::to_string(linear(p.x, p.y, p.z) + t) + " ";
                }
        writeFile(dir / ("sheared_" + std::to_string(t) + ".vts"),
                  "<?xml version=\"1.0\"?>\n<VTKFile type=\"StructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">"
                  "<StructuredGrid WholeExtent=\"0 2 0 1 0 1\"><Piece Extent=\"0 2 0 1 0 1\"><PointData>"
                  "<DataArray type=\"Float64\" Name=\"f\" format=\"ascii\">" + values + "</DataArray></PointData>"
                  "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" + pts +
                  "</DataArray></Points></Piece></StructuredGrid></VTKFile>\n");
    }
    const fs::path series = writeFile(dir / "sheared.vts.series", R"({"file-series-version":"1.0","files":[{"name":"sheared_0.vts","time":10},)"
                                                                  R"({"name":"sheared_1.vts","time":20}]})");
    const UnstructuredMesh mesh = readUnstructuredMesh(series);
    EXPECT_EQ(mesh.times, (std::vector<double>{10.0, 20.0}));
    EXPECT_EQ(mesh.cellCount(), 2u);
    const UnstructuredField* f = mesh.field("f");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(f->steps.size(), 2u);
    ASSERT_EQ(f->steps[0].size(), f->steps[1].size());
    for (std::size_t p = 0; p < f->steps[0].size(); ++p) EXPECT_NEAR(f->steps[1][p] - f->steps[0][p], 1.0f, 1e-5f);
}

TEST(MeshSeries, hostileIndexesEndInCleanErrors) {
    TempDir dir;
    writeFile(dir / "a.vtk", hexFile(0.0, 0.0));
    writeFile(dir / "a1.vtk", hexFile(0.0, 1.0));
    writeFile(dir / "two.vtk", hexFile(0.0, 0.0, 3, 2));
    writeFile(dir / "vector2.vtk", hexFile(0.0, 0.0, 2));
    writeFile(dir / "novector.vtk", hexFile(0.0, 0.0, 0));
    writeFile(dir / "moved.vtk", hexFile(0.5, 0.0));
    writeFile(dir / "image.vtk", "# vtk DataFile Version 3.0\nimage\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nSPACING 1 1 1\nORIGIN 0 0 0\n"
                                 "POINT_DATA 8\nSCALARS f float 1\nLOOKUP_TABLE default\n0 1 2 3 4 5 6 7\n");
    fs::create_directory(dir / "inner");
    writeFile(dir / "outside.vtk", hexFile(0.0, 0.0));
    writeFile(dir / "nested.vtu.series", R"({"file-series-version":"1.0","files":[{"name":"a.vtk","time":0}]})");
    const auto series = [](const std::string& files) { return R"({"file-series-version":"1.0","files":[)" + files + "]}"; };
    struct Case {
        std::string name, text, fragment;
    };
    std::string many = "{\"file-series-version\":\"1.0\",\"files\":[";
    for (int i = 0; i <= 100000; ++i) many += std::string(i ? "," : "") + "{\"name\":\"a.vtk\",\"time\":" + std::to_string(i) + "}";
    many += "]}";
    std::vector<std::string> manyParts;
    for (int i = 0; i <= 4096; ++i) manyParts.push_back("timestep=\"0\" part=\"" + std::to_string(i) + "\" file=\"a.vtk\"");
    const std::vector<Case> cases{
        {"absolute.vtk.series", series(R"({"name":"/etc/passwd","time":0})"), "files[0]: the file name \"/etc/passwd\" is absolute"},
        {"escape.vtk.series", series(R"({"name":"inner/../../x.vtk","time":0})"), "leaves the series file's folder"},
        {"missing.vtk.series", series(R"({"name":"a.vtk","time":0},{"name":"gone.vtk","time":1})"), "time 1: \"" + (dir / "gone.vtk").string() + "\" does not exist"},
        {"folder.vtk.series", series(R"({"name":"inner","time":0})"), "is not a file"},
        {"duplicate.vtk.series", series(R"({"name":"a.vtk","time":2},{"name":"a1.vtk","time":2})"), "are both time 2: a time may appear once"},
        {"version.vtk.series", R"({"file-series-version":"2.0","files":[{"name":"a.vtk","time":0}]})", "is not 1.0"},
        {"notimes.vtk.series", series(R"({"name":"a.vtk"})"), "files[0]"},
        {"empty.vtk.series", series(""), "files"},
        {"badjson.vtk.series", "{\"file-series-version\":\"1.0\",\"files\":[{\"name\":", "invalid JSON"},
        {"many.vtk.series", many, "more than the 100000 a series may list"},
        {"nested.vtk.series", series(R"({"name":"nested.vtu.series","time":0})"), "is a series or a case itself"},
        {"cells.vtk.series", series(R"({"name":"a.vtk","time":0},{"name":"two.vtk","time":1})"),
         "time 1: the mesh (16 points, 2 cells) differs from the one at time 0 (8 points, 1 cells); moving or changing meshes are not supported"},
        {"moving.vtk.series", series(R"({"name":"a.vtk","time":0},{"name":"moved.vtk","time":1})"), "moving or changing meshes are not supported"},
        {"components.vtk.series", series(R"({"name":"a.vtk","time":0},{"name":"vector2.vtk","time":1})"), "field \"v\" has 2 components, at time 0 3"},
        {"image.vtk.series", series(R"({"name":"image.vtk","time":0})"), "is not an unstructured or structured grid"},
        {"nan.pvd", collection({R"(timestep="nan" file="a.vtk")"}), "DataSet 0 timestep"},
        {"nofile.pvd", collection({R"(timestep="0")"}), "DataSet 0: no file attribute"},
        {"samepart.pvd", collection({R"(timestep="0" part="0" file="a.vtk")", R"(timestep="0" part="0" file="a1.vtk")"}), "are both time 0 part 0"},
        {"partfields.pvd", collection({R"(timestep="0" part="0" file="a.vtk")", R"(timestep="0" part="1" file="novector.vtk")"}),
         "time 0: the parts of one time have different fields"},
        {"entity.pvd", collection({R"(timestep="0" file="a&bogus;.vtk")"}), "unknown XML entity"},
        {"unclosed.pvd", "<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"0\" file=\"a.vtk", "is not closed"},
        {"nothing.pvd", collection({}), "the collection lists no DataSet"},
        {"cut.pvd", collection({R"(timestep="0" file="a.vtk")"}).substr(0, collection({R"(timestep="0" file="a.vtk")"}).find("/>") + 2), "the collection does not end"},
        {"parts.pvd", collection(manyParts), "time 0 has more than 4096 parts"},
    };
    for (const Case& c : cases) {
        const fs::path file = writeFile(dir / c.name, c.text);
        expectFileError([&] { (void)readUnstructuredMesh(file); }, file, c.fragment);
    }
    // A step that does not exist, and a field missing at a step when it is resampled.
    const fs::path ok = writeFile(dir / "ok.vtk.series", series(R"({"name":"novector.vtk","time":0},{"name":"a.vtk","time":1})"));
    expectFileError([&] { (void)readUnstructuredMesh(ok, {.timeStep = 2, .progress = {}}); }, ok, "time step 2 does not exist (the series has 2 times)");
    expectFileError([&] {
        (void)readUnstructuredVolume(ok, {.field = "v", .timeStep = std::nullopt, .interpolation = std::nullopt, .spacing = 0.5, .samplesAlongLongestAxis = 0,
                                          .progress = {}});
    }, ok, "field \"v\" has no values at time step 0");
    EXPECT_EQ(readUnstructuredMesh(ok).times, (std::vector<double>{0.0, 1.0}));
}

TEST(MeshSeries, infoAndImportThroughTheExecutable) {
    TempDir dir;
    linkHotRoomExport(dir);
    const fs::path pvd = writeFile(dir / "hotroom.pvd", collection({R"(timestep="0" file="hotroom_0.vtk")", R"(timestep="1000" file="hotroom_1000.vtk")"}));
    const auto info = test::runBauvox({"info", pvd.string(), "--json"});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find("\"format\":\"pvd\""), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("\"times\":[0.0,1000.0]"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("{\"name\":\"T\",\"class\":\"cell_data\",\"components\":1,\"times\":[0.0,1000.0]}"), std::string::npos) << info.out;
    const fs::path out = dir / "t.vdb";
    const auto import = test::runBauvox({"import", pvd.string(), "--array", "T", "--time", "1", "-o", out.string()});
    ASSERT_EQ(import.exitCode, 0) << import.err;
    // Step 1 is time 1000: the volume of that file alone. (A one-step .vdb keeps no time.)
    const auto imported = readVolume(out);
    ASSERT_EQ(imported->timeStepCount(), 1u);
    const auto alone = readVolume(dir / "hotroom_1000.vtk", {.grid = "T", .timeStep = std::nullopt, .progress = {}, .spacing = 0.0, .interpolation = ""});
    ASSERT_EQ(imported->dims(), alone->dims());
    const auto a = imported->values<float>(0);
    const auto b = alone->values<float>(0);
    EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), [](float x, float y) { return x == y || (std::isnan(x) && std::isnan(y)); }));
    // A missing entry: the series and the file named, exit 1.
    const fs::path broken = writeFile(dir / "broken.pvd", collection({R"(timestep="0" file="nope.vtk")"}));
    const auto bad = test::runBauvox({"info", broken.string()});
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.err.find("bauvox: error: " + broken.string() + ": time 0: \"" + (dir / "nope.vtk").string() + "\" does not exist"), std::string::npos)
        << bad.err;
}

}  // namespace
}  // namespace bauvox::importers
