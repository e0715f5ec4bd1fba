#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <functional>
#include <set>
#include <type_traits>

#include "ImporterTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/importers/FluentCffFile.hpp"
#include "FluentCffTestFiles.hpp"
#include "bauvox/importers/UnstructuredResampler.hpp"
#include "bauvox/importers/VolumeReader.hpp"

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

namespace {

/// The cell values of a field, read with the HDF5 C API directly (the reference).
std::vector<float> cellField(const fs::path& data, const std::string& path) {
    const hid_t f = H5Fopen(data.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(d);
    std::vector<float> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(space);
    H5Dclose(d);
    H5Fclose(f);
    return v;
}

}  // namespace

TEST(FluentCffFile, RasterisesTheTwoDimensionalRoomFromEitherFile) {
    const fs::path data = test::sharedData("cfd/fluent_room/room.dat.h5");
    const fs::path mesh = test::sharedData("cfd/fluent_room/room.cas.h5");
    EXPECT_TRUE(isFluentCff(data));
    EXPECT_TRUE(isFluentCff(mesh));
    EXPECT_FALSE(isFluentCff(test::sharedData("volume/hdf5/PMA_1x1x1.h5")));
    const auto fromData = readVolume(data);
    const auto fromCase = readVolume(mesh);
    EXPECT_EQ(fromData->name(), "SV_T");
    ASSERT_EQ(fromData->dims(), fromCase->dims());
    EXPECT_EQ(std::memcmp(fromData->bytes().data(), fromCase->bytes().data(), fromData->bytes().size()), 0);
    const Dims3 d = fromData->dims();
    EXPECT_EQ(d[2], 2u);  // a slab of two identical layers
    const Box3 box = fromData->localBounds();
    EXPECT_NEAR(box.max.x - box.min.x, 4.0, 0.02);  // the room is 4 m x 4 m
    EXPECT_NEAR(box.max.y - box.min.y, 4.0, 0.02);

    // Every sample inside the mesh holds the value of one cell; both layers agree.
    const std::vector<float> cells = cellField(data, "/results/1/phase-1/cells/SV_T/1");
    ASSERT_EQ(cells.size(), 4338u);
    const std::set<float> known(cells.begin(), cells.end());
    const auto v = fromData->values<float>();
    std::uint64_t inside = 0;
    std::set<float> seen;
    for (std::uint64_t y = 0; y < d[1]; ++y) {
        for (std::uint64_t x = 0; x < d[0]; ++x) {
            const float a = v[fromData->linearIndex(x, y, 0)], b = v[fromData->linearIndex(x, y, 1)];
            EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || a == b);
            if (std::isnan(a)) continue;
            ++inside;
            EXPECT_TRUE(known.count(a)) << "sample " << x << ", " << y << " = " << a;
            seen.insert(a);
        }
    }
    // The room without its ducts fills most of the box; about 16 samples per cell reach most cells.
    EXPECT_GT(static_cast<double>(inside) / static_cast<double>(d[0] * d[1]), 0.5);
    EXPECT_GT(static_cast<double>(seen.size()), 0.9 * static_cast<double>(known.size()));
    const ValueRange r = fromData->valueRange();
    EXPECT_GE(r.min, *known.begin());
    EXPECT_LE(r.max, *known.rbegin());

    // Fields by name, components, an explicit spacing.
    const auto u = readFluentCff(data, {.field = "SV_BF_V[1]", .spacing = 0.1, .progress = {}});
    EXPECT_EQ(u->name(), "SV_BF_V[1]");
    EXPECT_NEAR(u->spacing().x, 0.1, 1e-12);
    EXPECT_EQ(u->dims()[0], 41u);  // 0 to 4 m in steps of 0.1
    const auto fields = listFluentFields(mesh);
    ASSERT_EQ(fields.size(), 12u);
    EXPECT_EQ(fields[0].name, "SV_BF_V");
    EXPECT_EQ(fields[0].components, 2);
}

TEST(FluentCffFile, MissingPartnersAndFieldsAreClearErrors) {
    test::TempDir dir;
    fs::copy_file(test::sharedData("cfd/fluent_room/room.dat.h5"), dir / "alone.dat.h5");
    test::expectFileError([&] { readVolume(dir / "alone.dat.h5"); }, dir / "alone.dat.h5",
                          "is a Fluent data file; its case file (the mesh) roomsp.cas.h5 or alone.cas.h5 is not beside it");
    fs::copy_file(test::sharedData("cfd/fluent_room/room.cas.h5"), dir / "mesh.cas.h5");
    test::expectFileError([&] { readVolume(dir / "mesh.cas.h5"); }, dir / "mesh.cas.h5",
                          "its data file mesh.dat.h5 with the cell fields is not beside it");
    const fs::path data = test::sharedData("cfd/fluent_room/room.dat.h5");
    test::expectFileError([&] { readVolume(data, {.grid = "SV_NOPE", .timeStep = std::nullopt, .progress = {}}); }, data,
                          "no point-data array named \"SV_NOPE\" (arrays: SV_BF_V, SV_D");
    test::expectFileError([&] { readFluentCff(data, {.field = "", .spacing = 1e-7, .progress = {}}); },
                          test::sharedData("cfd/fluent_room/room.cas.h5"), "far too fine");
}

// ---- 3-D cases, written by the tests in Fluent's layout (FluentCffTestFiles.hpp) ----

namespace {

namespace fl = bauvox::test::fluent;

/// The sample positions of a volume (its grid points).
glm::dvec3 samplePosition(const Volume& v, std::uint64_t x, std::uint64_t y, std::uint64_t z) {
    return v.origin() + v.spacing() * glm::dvec3(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z));
}

}  // namespace

TEST(FluentCffFile, ThreeDimensionalHexahedraGiveTheContainingCellsValue) {
    test::TempDir dir;
    const double h = 0.5;
    fl::Case box = fl::boxCase(4, 3, 2, h, fl::BoxCells::Hexahedra);
    box.faceSections = 3;  // several face sections, placed by their ids
    fl::write(box, fl::linearFields(box), dir.path(), "hexes");
    const fs::path cas = dir / "hexes.cas.h5", dat = dir / "hexes.dat.h5";
    EXPECT_TRUE(isFluentCff(cas));

    const UnstructuredMesh mesh = readFluentMesh(dat);
    ASSERT_EQ(mesh.cellCount(), 24u);
    EXPECT_EQ(mesh.points.size(), 5u * 4u * 3u);
    EXPECT_EQ(mesh.faceOffsets.size() - 1, box.faces.size());
    EXPECT_TRUE(std::all_of(mesh.shapes.begin(), mesh.shapes.end(), [](CellShape s) { return s == CellShape::Hexahedron; }));
    ASSERT_EQ(mesh.fields.size(), 2u);
    EXPECT_EQ(mesh.fields[1].name, "SV_U");
    EXPECT_EQ(mesh.fields[1].components, 3);

    // Samples at cell quarters (never on a face), one column of samples beyond x = 2 outside.
    const Box3 grid{glm::dvec3(0.25 * h), glm::dvec3(4 * h + 0.5 * h, 3 * h - 0.25 * h, 2 * h - 0.25 * h)};
    const auto volume = readFluentCff(cas, {.field = "", .spacing = 0.5 * h, .progress = {}, .interpolation = {}, .box = grid});
    EXPECT_EQ(volume->name(), "SV_T");
    const Dims3 d = volume->dims();
    ASSERT_EQ(d, (Dims3{9, 6, 4}));
    const auto v = volume->values<float>();
    for (std::uint64_t z = 0; z < d[2]; ++z) {
        for (std::uint64_t y = 0; y < d[1]; ++y) {
            for (std::uint64_t x = 0; x < d[0]; ++x) {
                const glm::dvec3 p = samplePosition(*volume, x, y, z);
                const float got = v[volume->linearIndex(x, y, z)];
                if (p.x > 4 * h) {
                    EXPECT_TRUE(std::isnan(got)) << p.x;
                    continue;
                }
                const glm::dvec3 centre = (glm::floor(p / h) + 0.5) * h;
                EXPECT_NEAR(got, fl::linear(centre), 1e-5) << p.x << " " << p.y << " " << p.z;
            }
        }
    }
    // The vector's magnitude (3 T) and one component (2 T) from the data file.
    const auto magnitude = readFluentCff(dat, {.field = "SV_U", .spacing = 0.5 * h, .progress = {}, .interpolation = {}, .box = grid});
    const auto component = readFluentCff(dat, {.field = "SV_U[1]", .spacing = 0.5 * h, .progress = {}, .interpolation = {}, .box = grid});
    EXPECT_EQ(magnitude->name(), "SV_U");
    EXPECT_EQ(component->name(), "SV_U[1]");
    const std::uint64_t at = volume->linearIndex(3, 2, 1);
    EXPECT_NEAR(magnitude->values<float>()[at], 3.0 * v[at], 1e-4);
    EXPECT_NEAR(component->values<float>()[at], 2.0 * v[at], 1e-4);

}

TEST(FluentCffFile, PointInterpolationIsExactInsideAHexahedronBox) {
    test::TempDir dir;
    fl::Case box = fl::boxCase(4, 4, 4, 1.0, fl::BoxCells::Hexahedra);
    fl::write(box, fl::linearFields(box), dir.path(), "cube");
    // Nodes of the inner 3 x 3 x 3 cubes (1 to 3) are interior: their averaged value is the field there.
    const Box3 grid{glm::dvec3(1.05, 1.1, 1.15), glm::dvec3(2.95, 2.95, 2.95)};
    const auto point = readFluentCff(dir / "cube.cas.h5", {.field = "SV_T", .spacing = 0.3, .progress = {}, .interpolation = CellInterpolation::Point, .box = grid});
    const Dims3 d = point->dims();
    ASSERT_GT(d[0] * d[1] * d[2], 100u);
    for (std::uint64_t z = 0; z < d[2]; ++z) {
        for (std::uint64_t y = 0; y < d[1]; ++y) {
            for (std::uint64_t x = 0; x < d[0]; ++x) {
                const glm::dvec3 p = samplePosition(*point, x, y, z);
                EXPECT_NEAR(point->values<float>()[point->linearIndex(x, y, z)], fl::linear(p), 1e-4) << p.x << " " << p.y << " " << p.z;
            }
        }
    }
}

TEST(FluentCffFile, ThreeDimensionalTetrahedraGiveTheContainingCellsValue) {
    test::TempDir dir;
    fl::Case box = fl::boxCase(3, 3, 3, 1.0, fl::BoxCells::Tetrahedra);
    fl::write(box, fl::linearFields(box), dir.path(), "tets");
    const UnstructuredMesh mesh = readFluentMesh(dir / "tets.cas.h5");
    ASSERT_EQ(mesh.cellCount(), 6u * 27u);
    EXPECT_TRUE(std::all_of(mesh.shapes.begin(), mesh.shapes.end(), [](CellShape s) { return s == CellShape::Tetra; }));

    // Samples at odd offsets (off the Kuhn planes x = y, y = z, x = z in almost every cube).
    const Box3 grid{glm::dvec3(0.11, 0.13, 0.17), glm::dvec3(3.3, 3.0, 3.0)};  // no sample on x = 3
    const auto volume = readFluentCff(dir / "tets.dat.h5", {.field = "", .spacing = 0.29, .progress = {}, .interpolation = {}, .box = grid});
    const Dims3 d = volume->dims();
    std::uint64_t checked = 0, outside = 0;
    for (std::uint64_t z = 0; z < d[2]; ++z) {
        for (std::uint64_t y = 0; y < d[1]; ++y) {
            for (std::uint64_t x = 0; x < d[0]; ++x) {
                const glm::dvec3 p = samplePosition(*volume, x, y, z);
                const float got = volume->values<float>()[volume->linearIndex(x, y, z)];
                if (p.x > 3.0) {
                    EXPECT_TRUE(std::isnan(got)) << p.x;
                    ++outside;
                    continue;
                }
                const glm::dvec3 cube = glm::floor(p), f = p - cube;
                if (std::abs(f.x - f.y) < 1e-3 || std::abs(f.y - f.z) < 1e-3 || std::abs(f.x - f.z) < 1e-3) continue;  // on a shared face
                // The Kuhn tetrahedron holding p: its axes in decreasing order of p's fraction.
                std::array<int, 3> order{0, 1, 2};
                std::sort(order.begin(), order.end(), [&](int a, int b) { return f[a] > f[b]; });
                glm::dvec3 centre = cube;
                centre[order[0]] += 0.75;
                centre[order[1]] += 0.5;
                centre[order[2]] += 0.25;
                EXPECT_NEAR(got, fl::linear(centre), 1e-5) << p.x << " " << p.y << " " << p.z;
                ++checked;
            }
        }
    }
    EXPECT_GE(checked, 900u);
    EXPECT_GT(outside, 0u);
}

TEST(FluentCffFile, ThreeDimensionalWedgesGiveTheContainingCellsValue) {
    test::TempDir dir;
    fl::Case box = fl::boxCase(4, 4, 4, 1.0, fl::BoxCells::Wedges);
    fl::write(box, fl::linearFields(box), dir.path(), "wedges");
    const UnstructuredMesh mesh = readFluentMesh(dir / "wedges.cas.h5");
    ASSERT_EQ(mesh.cellCount(), 128u);
    EXPECT_TRUE(std::all_of(mesh.shapes.begin(), mesh.shapes.end(), [](CellShape s) { return s == CellShape::Wedge; }));
    const Box3 grid{glm::dvec3(0.05, 0.11, 0.13), glm::dvec3(4.0, 4.0, 4.0)};
    const auto volume = readFluentCff(dir / "wedges.cas.h5", {.field = "", .spacing = 0.23, .progress = {}, .interpolation = {}, .box = grid});
    const Dims3 d = volume->dims();
    std::uint64_t checked = 0;
    for (std::uint64_t z = 0; z < d[2]; ++z) {
        for (std::uint64_t y = 0; y < d[1]; ++y) {
            for (std::uint64_t x = 0; x < d[0]; ++x) {
                const glm::dvec3 p = samplePosition(*volume, x, y, z);
                const glm::dvec3 cube = glm::floor(p), f = p - cube;
                if (std::abs(f.x - f.y) < 1e-3) continue;  // on the wedges' shared face
                // The wedge's node mean: its triangle's mean, half-way up.
                const glm::dvec3 centre = cube + (f.x > f.y ? glm::dvec3(2.0 / 3, 1.0 / 3, 0.5) : glm::dvec3(1.0 / 3, 2.0 / 3, 0.5));
                EXPECT_NEAR(volume->values<float>()[volume->linearIndex(x, y, z)], fl::linear(centre), 1e-5) << p.x << " " << p.y << " " << p.z;
                ++checked;
            }
        }
    }
    EXPECT_GE(checked, 1500u);
    // Point interpolation in the cubes whose nodes are all interior (1 to 3): the cell values
    // averaged there are the linear field, which the wedges' shape functions reproduce.
    const Box3 inner{glm::dvec3(1.05, 1.1, 1.15), glm::dvec3(2.95, 2.95, 2.95)};
    const auto point = readFluentCff(dir / "wedges.cas.h5", {.field = "SV_T", .spacing = 0.3, .progress = {}, .interpolation = CellInterpolation::Point, .box = inner});
    const auto v = point->values<float>();
    for (std::uint64_t i = 0; i < v.size(); ++i) {
        const Dims3 pd = point->dims();
        const glm::dvec3 p = samplePosition(*point, i % pd[0], (i / pd[0]) % pd[1], i / (pd[0] * pd[1]));
        EXPECT_NEAR(v[i], fl::linear(p), 1e-4) << p.x << " " << p.y << " " << p.z;
    }
}

TEST(FluentCffFile, MixedAndPolyhedralCellsAndTheCommandLine) {
    test::TempDir dir;
    const fl::Case mixed = fl::mixedCase();
    std::vector<fl::Field> fields = fl::linearFields(mixed);
    fields.push_back({"SV_VOF", 1, {0.25, 0.5, 0.75, 1.0}, 2});  // a second phase's volume fraction
    fl::write(mixed, fields, dir.path(), "mixed");
    const UnstructuredMesh mesh = readFluentMesh(dir / "mixed.cas.h5");
    ASSERT_EQ(mesh.fields.size(), 3u);
    EXPECT_EQ(mesh.fields[2].name, "phase-2/SV_VOF");
    const auto vof = readFluentCff(dir / "mixed.cas.h5", {.field = "phase-2/SV_VOF", .spacing = 0.05, .progress = {}, .interpolation = {}, .box = {}});
    EXPECT_EQ(vof->name(), "phase-2/SV_VOF");
    EXPECT_EQ(vof->valueRange().min, 0.25f);
    EXPECT_EQ(vof->valueRange().max, 1.0f);
    ASSERT_EQ(mesh.cellCount(), 4u);
    EXPECT_EQ(mesh.shapes[0], CellShape::Hexahedron);
    EXPECT_EQ(mesh.shapes[1], CellShape::Pyramid);
    EXPECT_EQ(mesh.shapes[2], CellShape::Polyhedron);
    EXPECT_EQ(mesh.shapes[3], CellShape::Tetra);
    EXPECT_EQ(mesh.cellOffsets[3] - mesh.cellOffsets[2], 10u);  // the pentagonal prism's 10 nodes
    EXPECT_EQ(mesh.polyFaceOffsets[3] - mesh.polyFaceOffsets[2], 7u);

    // A point inside each cell gets its value; points outside every cell are NaN.
    const std::vector<glm::dvec3> at{{0.3, 0.6, 0.4}, {0.5, 0.45, 1.2}, {2.2, 0.5, 0.7}, {2.7, 0.6, 0.6}, {0.5, 0.5, -0.5}, {2.4, 0.95, 0.5}, {0.05, 0.05, 1.4}};
    UnstructuredResampleOptions options;
    options.field = "SV_T";
    const std::vector<double> got = sampleUnstructured(mesh, at, options);
    for (std::size_t c = 0; c < 4; ++c) EXPECT_NEAR(got[c], fl::linear(mixed.centroids[c]), 1e-5) << c;
    for (std::size_t i = 4; i < at.size(); ++i) EXPECT_TRUE(std::isnan(got[i])) << i << ": " << got[i];

    // bauvox info --json: the mesh's counts and fields.
    const auto info = test::runBauvox({"info", (dir / "mixed.cas.h5").string(), "--json"});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    for (const char* key : {"\"kind\":\"volume\"", "\"format\":\"fluent-cff\"", "\"cells\":4", "\"points\":17", "\"name\":\"SV_U\""}) {
        EXPECT_NE(info.out.find(key), std::string::npos) << key << " in " << info.out;
    }
    EXPECT_NE(info.out.find("\"faces\":" + std::to_string(mixed.faces.size())), std::string::npos) << info.out;

    // bauvox import: resampled with point interpolation at a given spacing.
    const auto imported = test::runBauvox({"import", (dir / "mixed.dat.h5").string(), "--array", "SV_U", "--spacing", "0.05",
                                           "--interpolation", "point", "-o", (dir / "mixed.vdb").string()});
    ASSERT_EQ(imported.exitCode, 0) << imported.err;
    const auto vdb = readVolume(dir / "mixed.vdb");
    EXPECT_NEAR(vdb->spacing().x, 0.05, 1e-9);
    EXPECT_EQ(vdb->dims()[0], 61u);  // x from 0 to 3
    const ValueRange r = vdb->valueRange();
    EXPECT_GT(r.max, r.min);
    const auto bad = test::runBauvox({"import", (dir / "mixed.dat.h5").string(), "--interpolation", "nearest", "-o", (dir / "x.vdb").string()});
    EXPECT_NE(bad.exitCode, 0);
    EXPECT_NE(bad.err.find("bauvox: error: "), std::string::npos) << bad.err;
}

TEST(FluentCffFile, TwoDimensionalCasesRefuseThreeDimensionalOptions) {
    const fs::path data = test::sharedData("cfd/fluent_room/room.dat.h5");
    test::expectFileError([&] { readFluentCff(data, {.field = "", .spacing = 0.0, .progress = {}, .interpolation = CellInterpolation::Point, .box = {}}); },
                          test::sharedData("cfd/fluent_room/room.cas.h5"), "is a 2-D Fluent case");
    test::expectFileError([&] { readFluentMesh(data); }, test::sharedData("cfd/fluent_room/room.cas.h5"), "has no 3-D cells");
}

namespace {

/// Replaces dataset @p path of @p file by @p values (as uint64 or float64 of shape @p dims),
/// keeping its minId/maxId attributes when it had them.
template <class T>
void replaceDataset(const fs::path& file, const std::string& path, const std::vector<T>& values, std::vector<hsize_t> dims) {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    std::uint64_t ids[2] = {0, 0};
    const hid_t old = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
    ASSERT_GE(old, 0) << path;
    for (int i = 0; i < 2; ++i) {
        const char* name = i == 0 ? "minId" : "maxId";
        if (H5Aexists(old, name) > 0) {
            const hid_t a = H5Aopen(old, name, H5P_DEFAULT);
            H5Aread(a, H5T_NATIVE_UINT64, &ids[i]);
            H5Aclose(a);
        }
    }
    H5Dclose(old);
    H5Ldelete(f, path.c_str(), H5P_DEFAULT);
    H5Fclose(f);
    const hid_t again = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t type = std::is_floating_point_v<T> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_UINT64;
    fl::detail::dataset(again, path, type, type, values, dims, ids[0], ids[1]);
    H5Fclose(again);
}

/// Sets the uint64 attribute @p name of object @p path.
void setAttribute(const fs::path& file, const std::string& path, const char* name, std::uint64_t value) {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t object = H5Oopen(f, path.c_str(), H5P_DEFAULT);
    if (H5Aexists(object, name) > 0) H5Adelete(object, name);
    fl::detail::attribute(object, name, H5T_NATIVE_UINT64, &value);
    H5Oclose(object);
    H5Fclose(f);
}

/// The uint64 values of dataset @p path.
std::vector<std::uint64_t> datasetValues(const fs::path& file, const std::string& path) {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(d);
    std::vector<std::uint64_t> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    H5Dread(d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(space);
    H5Dclose(d);
    H5Fclose(f);
    return v;
}

}  // namespace

TEST(FluentCffFile, DamagedThreeDimensionalCasesAreCleanErrorsNamingTheDataset) {
    test::TempDir dir;
    const fl::Case mixed = fl::mixedCase();
    const std::uint64_t faces = mixed.faces.size();
    fl::write(mixed, fl::linearFields(mixed), dir.path(), "valid");
    const std::vector<std::uint64_t> nnodes = datasetValues(dir / "valid.cas.h5", "/meshes/1/faces/nodes/1/nnodes");
    const std::vector<std::uint64_t> faceNodes = datasetValues(dir / "valid.cas.h5", "/meshes/1/faces/nodes/1/nodes");
    const std::vector<std::uint64_t> c0 = datasetValues(dir / "valid.cas.h5", "/meshes/1/faces/c0/1");

    struct Damage {
        const char* name;
        std::function<void(const fs::path& cas, const fs::path& dat)> apply;
        bool inData;  ///< the message names the data file
        std::string fragment;
    };
    const auto shorter = [](std::vector<std::uint64_t> v) {
        v.pop_back();
        return v;
    };
    const auto changed = [](std::vector<std::uint64_t> v, std::size_t at, std::uint64_t value) {
        v[at] = value;
        return v;
    };
    const std::vector<Damage> damages{
        {"truncated face node counts",
         [&](const fs::path& cas, const fs::path&) { replaceDataset(cas, "/meshes/1/faces/nodes/1/nnodes", shorter(nnodes), {nnodes.size() - 1}); }, false,
         "dataset /meshes/1/faces/nodes/1/nnodes has " + std::to_string(faces - 1) + " values, its ids need " + std::to_string(faces)},
        {"truncated face node lists",
         [&](const fs::path& cas, const fs::path&) { replaceDataset(cas, "/meshes/1/faces/nodes/1/nodes", shorter(faceNodes), {faceNodes.size() - 1}); },
         false, "dataset /meshes/1/faces/nodes/1/nodes has " + std::to_string(faceNodes.size() - 1) + " values"},
        {"a face of two nodes",
         [&](const fs::path& cas, const fs::path&) { replaceDataset(cas, "/meshes/1/faces/nodes/1/nnodes", changed(nnodes, 2, 2), {nnodes.size()}); }, false,
         "/meshes/1/faces/nodes/1/nnodes: face 3 has 2 nodes, a 3-D face 3 to 4096"},
        {"an absurd face node count",
         [&](const fs::path& cas, const fs::path&) { replaceDataset(cas, "/meshes/1/faces/nodes/1/nnodes", changed(nnodes, 0, 30000), {nnodes.size()}); },
         false, "face 1 has 30000 nodes"},
        {"a node id out of range",
         [&](const fs::path& cas, const fs::path&) { replaceDataset(cas, "/meshes/1/faces/nodes/1/nodes", changed(faceNodes, 5, 999), {faceNodes.size()}); },
         false, "/meshes/1/faces/nodes/1/nodes: face 2 has node id 999, outside 1 to 17"},
        {"a cell id out of range",
         [&](const fs::path& cas, const fs::path&) { replaceDataset(cas, "/meshes/1/faces/c0/1", changed(c0, 4, 77), {c0.size()}); }, false,
         "/meshes/1/faces/c0/1: cell id 77 is out of range"},
        {"a face without its c0 cell",
         [&](const fs::path& cas, const fs::path&) { replaceDataset(cas, "/meshes/1/faces/c0/1", changed(c0, 4, 0), {c0.size()}); }, false,
         "face 5 has no cell on its c0 side"},
        {"c0 ids for fewer faces than their section",
         [&](const fs::path& cas, const fs::path&) { replaceDataset(cas, "/meshes/1/faces/c0/1", shorter(c0), {c0.size() - 1}); }, false,
         "dataset /meshes/1/faces/c0/1 has " + std::to_string(faces - 1) + " values"},
        {"a section beyond the face count",
         [&](const fs::path& cas, const fs::path&) { setAttribute(cas, "/meshes/1/faces/c0/1", "maxId", faces + 5); }, false,
         "/meshes/1/faces/c0/1: ids 1 to " + std::to_string(faces + 5) + " are outside 1 to " + std::to_string(faces)},
        {"two coordinates per node",
         [&](const fs::path& cas, const fs::path&) { replaceDataset(cas, "/meshes/1/nodes/coords/1", std::vector<double>(34, 0.5), {17, 2}); }, false,
         "dataset /meshes/1/nodes/coords/1 has 2 coordinates per node, a 3-D case 3"},
        {"missing nodes",
         [&](const fs::path& cas, const fs::path&) {
             replaceDataset(cas, "/meshes/1/nodes/coords/1", std::vector<double>(48, 0.5), {16, 3});
             setAttribute(cas, "/meshes/1/nodes/coords/1", "maxId", 16);
         },
         false, "node 17 has no (finite) coordinates in /meshes/1/nodes/coords"},
        {"an absurd node count", [&](const fs::path& cas, const fs::path&) { setAttribute(cas, "/meshes/1", "nodeCount", std::uint64_t{1} << 50); }, false,
         "the mesh's nodes"},
        {"an absurd face count", [&](const fs::path& cas, const fs::path&) { setAttribute(cas, "/meshes/1", "faceCount", std::uint64_t{1} << 50); }, false,
         "the mesh's faces"},
        {"a cell count beyond any file", [&](const fs::path& cas, const fs::path&) { setAttribute(cas, "/meshes/1", "cellCount", std::uint64_t{1} << 62); },
         false, "/meshes/1: attribute cellCount is missing or not a count"},
        {"a hexahedron with five faces",
         [&](const fs::path& cas, const fs::path&) {
             replaceDataset(cas, "/meshes/1/cells/ctype/1/cell-types", std::vector<std::uint64_t>{4, 4, 7, 2}, {4});
         },
         false, "cell 2 is a hexahedron with 5 faces (from c0/c1); the mesh is not conformal"},
        {"an unknown cell type",
         [&](const fs::path& cas, const fs::path&) { replaceDataset(cas, "/meshes/1/cells/ctype/1/cell-types", std::vector<std::uint64_t>{4, 5, 9, 2}, {4}); },
         false, "cell-types: cell 3 has type 9, not a Fluent cell type"},
        {"a polyhedron that is not closed",
         [&](const fs::path& cas, const fs::path&) {
             // Every cell a polyhedron, and one of the prism's pentagons given to the cube instead.
             const auto pentagon = std::find_if(mixed.faces.begin(), mixed.faces.end(), [](const auto& f) { return f.size() == 5; });
             replaceDataset(cas, "/meshes/1/cells/ctype/1/cell-types", std::vector<std::uint64_t>{7, 7, 7, 7}, {4});
             replaceDataset(cas, "/meshes/1/faces/c0/1", changed(c0, static_cast<std::size_t>(pentagon - mixed.faces.begin()), 1), {c0.size()});
         },
         false, "cell 1: the polyhedron is not closed"},
        {"hanging nodes",
         [&](const fs::path& cas, const fs::path&) {
             const hid_t f = H5Fopen(cas.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
             H5Gclose(H5Gcreate2(f, "/meshes/1/cells/tree", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
             H5Fclose(f);
         },
         false, "uses hanging-node adaption (a cell tree, /meshes/1/cells/tree), which bauvox does not read"},
        {"a field shorter than the cells",
         [&](const fs::path&, const fs::path& dat) { replaceDataset(dat, "/results/1/phase-1/cells/SV_T/1", std::vector<double>{1, 2, 3}, {3}); }, true,
         "dataset /results/1/phase-1/cells/SV_T/1 has 3 values, its ids need 4"},
        {"a field section beyond the cells",
         [&](const fs::path&, const fs::path& dat) { setAttribute(dat, "/results/1/phase-1/cells/SV_T/1", "maxId", 9); }, true,
         "/results/1/phase-1/cells/SV_T/1: ids 1 to 9 are outside 1 to 4"},
    };
    for (const Damage& damage : damages) {
        SCOPED_TRACE(damage.name);
        const fs::path folder = dir / std::to_string(&damage - damages.data());
        fs::create_directory(folder);
        fs::copy_file(dir / "valid.cas.h5", folder / "valid.cas.h5");
        fs::copy_file(dir / "valid.dat.h5", folder / "valid.dat.h5");
        damage.apply(folder / "valid.cas.h5", folder / "valid.dat.h5");
        const fs::path named = damage.inData ? folder / "valid.dat.h5" : folder / "valid.cas.h5";
        test::expectFileError([&] { readVolume(folder / "valid.dat.h5"); }, named, damage.fragment);
    }
}
