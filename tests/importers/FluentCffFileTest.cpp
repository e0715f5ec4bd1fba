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

// ---- cell zones and series of data files ----

namespace {

/// Two zones of a 4 x 2 x 2 box of hexahedra (edge 0.5): "lower" the cells at z < 0.5 (ids 1 to 8,
/// zone id 7), "upper" those above (ids 9 to 16, zone id 9), with different linear fields.
fl::Case twoZoneCase() {
    fl::Case c = fl::boxCase(4, 2, 2, 0.5, fl::BoxCells::Hexahedra);
    c.zones = {{"lower", 7, 1, 8}, {"upper", 9, 9, 16}};
    return c;
}

double upperField(const glm::dvec3& p) { return 100.0 - 5.0 * p.x + 7.0 * p.y + 3.0 * p.z; }

/// SV_T: linear() in the lower zone, upperField() in the upper one (at each cell's centroid).
std::vector<fl::Field> twoZoneFields(const fl::Case& c) {
    fl::Field t{"SV_T", 1, {}, 1};
    for (std::size_t i = 0; i < c.centroids.size(); ++i) t.values.push_back(i < 8 ? fl::linear(c.centroids[i]) : upperField(c.centroids[i]));
    return {t};
}

/// Replaces the string dataset @p path of @p file by @p value (created if missing).
void replaceText(const fs::path& file, const std::string& path, const std::string& value) {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    if (H5Lexists(f, path.c_str(), H5P_DEFAULT) > 0) H5Ldelete(f, path.c_str(), H5P_DEFAULT);
    fl::detail::text(f, path, value);
    H5Fclose(f);
}

}  // namespace

TEST(FluentCffFile, ZonesAreListedAndReadAlone) {
    test::TempDir dir;
    const fl::Case c = twoZoneCase();
    fl::write(c, twoZoneFields(c), dir.path(), "zones");
    const fs::path cas = dir / "zones.cas.h5", dat = dir / "zones.dat.h5";

    const std::vector<CellZoneInfo> zones = listFluentZones(dat);
    ASSERT_EQ(zones.size(), 2u);
    EXPECT_EQ(zones[0].name, "lower");
    EXPECT_EQ(zones[0].id, 7);
    EXPECT_EQ(zones[0].cells, 8u);
    EXPECT_EQ(zones[1].name, "upper");
    EXPECT_EQ(zones[1].id, 9);
    // The case alone lists them too (reading needs the data file).
    fs::create_directory(dir / "alone");
    fs::copy_file(cas, dir / "alone" / "zones.cas.h5");
    EXPECT_EQ(listFluentZones(dir / "alone" / "zones.cas.h5").size(), 2u);
    test::expectFileError([&] { readFluentCff(dir / "alone" / "zones.cas.h5"); }, dir / "alone" / "zones.cas.h5", "its data file zones.dat.h5 with the cell fields is not beside it");

    // Samples at cell quarters over the whole box: the zone read has its cell's value, the other is NaN.
    const Box3 grid{glm::dvec3(0.125), glm::dvec3(1.875, 0.875, 0.875)};
    const auto whole = readFluentCff(cas, {.field = "", .spacing = 0.25, .progress = {}, .interpolation = {}, .box = grid});
    for (const char* zone : {"lower", "upper"}) {
        SCOPED_TRACE(zone);
        const bool upper = std::string(zone) == "upper";
        const auto volume = readFluentCff(cas, {.field = "", .spacing = 0.25, .progress = {}, .interpolation = {}, .box = grid, .timeStep = {}, .zones = {zone}});
        const Dims3 d = volume->dims();
        ASSERT_EQ(d, (Dims3{8, 4, 4}));
        ASSERT_EQ(d, whole->dims());
        std::uint64_t inZone = 0;
        for (std::uint64_t z = 0; z < d[2]; ++z) {
            for (std::uint64_t y = 0; y < d[1]; ++y) {
                for (std::uint64_t x = 0; x < d[0]; ++x) {
                    const glm::dvec3 p = samplePosition(*volume, x, y, z);
                    const float got = volume->values<float>()[volume->linearIndex(x, y, z)];
                    const glm::dvec3 centre = (glm::floor(p / 0.5) + 0.5) * 0.5;
                    const bool sampleUpper = p.z > 0.5;
                    EXPECT_NEAR(whole->values<float>()[whole->linearIndex(x, y, z)], sampleUpper ? upperField(centre) : fl::linear(centre), 1e-4);
                    if (sampleUpper != upper) {
                        EXPECT_TRUE(std::isnan(got)) << p.x << " " << p.y << " " << p.z << ": " << got;
                        continue;
                    }
                    ++inZone;
                    EXPECT_NEAR(got, upper ? upperField(centre) : fl::linear(centre), 1e-4) << p.x << " " << p.y << " " << p.z;
                }
            }
        }
        EXPECT_EQ(inZone, 8u * 4u * 2u);
    }
    // Both zones: the whole case, sample for sample (the default grid is the whole mesh's).
    const auto both = readFluentCff(dat, {.field = "", .spacing = 0.25, .progress = {}, .interpolation = {}, .box = {}, .timeStep = {}, .zones = {"upper", "lower"}});
    const auto all = readFluentCff(dat, {.field = "", .spacing = 0.25, .progress = {}, .interpolation = {}, .box = {}});
    ASSERT_EQ(both->dims(), all->dims());
    EXPECT_EQ(both->origin(), all->origin());
    EXPECT_EQ(std::memcmp(both->bytes().data(), all->bytes().data(), all->bytes().size()), 0);

    // Point interpolation averages only the zone's cells to the nodes: next to the node (1, 0.5, 0.5)
    // on the zones' interface, the four upper cells around it (centroids at z = 0.75), not the lower ones.
    const Box3 nearNode{glm::dvec3(1.0, 0.5, 0.5 + 1e-6), glm::dvec3(1.01, 0.51, 0.51)};
    const auto point = readFluentCff(cas, {.field = "", .spacing = 0.01, .progress = {}, .interpolation = CellInterpolation::Point, .box = nearNode, .timeStep = {}, .zones = {"upper"}});
    ASSERT_GE(point->voxelCount(), 4u);
    for (std::uint64_t i = 0; i < point->voxelCount(); ++i) EXPECT_NEAR(point->values<float>()[i], upperField({1.0, 0.5, 0.75}), 0.1) << i;
    // Every zone: the interface nodes average both zones' cells, far from the upper field.
    const auto mixed = readFluentCff(cas, {.field = "", .spacing = 0.01, .progress = {}, .interpolation = CellInterpolation::Point, .box = nearNode});
    EXPECT_GT(std::abs(mixed->values<float>()[0] - upperField({1.0, 0.5, 0.75})), 10.0);

    test::expectFileError([&] { readFluentCff(dat, {.field = "", .spacing = 0.25, .progress = {}, .interpolation = {}, .box = {}, .timeStep = {}, .zones = {"upper", "middle"}}); },
                          cas, "has no cell zone named \"middle\" (zones: lower, upper)");

    // The command line: info lists the zones, import --zone reads one, other files refuse it.
    const auto info = test::runBauvox({"info", cas.string(), "--json"});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find(R"("zones":[{"name":"lower","id":7,"cells":8},{"name":"upper","id":9,"cells":8}])"), std::string::npos) << info.out;
    const auto imported = test::runBauvox({"import", dat.string(), "--zone", "upper", "--spacing", "0.25", "-o", (dir / "upper.vdb").string()});
    ASSERT_EQ(imported.exitCode, 0) << imported.err;
    const auto vdb = readVolume(dir / "upper.vdb");
    EXPECT_EQ(vdb->dims(), all->dims());
    const ValueRange r = vdb->valueRange();
    EXPECT_GE(r.min, 100.0f - 5.0f * 1.75f + 7.0f * 0.25f + 3.0f * 0.75f - 1e-3f);  // only the upper zone's values
    const auto unknown = test::runBauvox({"import", dat.string(), "--zone", "nope", "-o", (dir / "x.vdb").string()});
    EXPECT_NE(unknown.exitCode, 0);
    EXPECT_NE(unknown.err.find("has no cell zone named \"nope\" (zones: lower, upper)"), std::string::npos) << unknown.err;
    const auto notFluent = test::runBauvox({"import", test::sharedData("volume/hdf5/PMA_1x1x1.h5").string(), "--zone", "upper", "-o", (dir / "x.vdb").string()});
    EXPECT_NE(notFluent.exitCode, 0);
    EXPECT_NE(notFluent.err.find("--zone applies to Fluent CFF cases"), std::string::npos) << notFluent.err;

    // Without zone topology every cell is one zone, "all".
    fl::Case plain = fl::boxCase(1, 1, 1, 1.0, fl::BoxCells::Hexahedra);
    fl::write(plain, fl::linearFields(plain), dir.path(), "plain");
    const std::vector<CellZoneInfo> one = listFluentZones(dir / "plain.cas.h5");
    ASSERT_EQ(one.size(), 1u);
    EXPECT_EQ(one[0].name, "all");
    EXPECT_EQ(one[0].cells, 1u);
}

TEST(FluentCffFile, DamagedZoneTopologyIsAnErrorNamingTheCase) {
    test::TempDir dir;
    fl::Case c = twoZoneCase();
    c.zones[1].minId = 8;  // overlaps "lower"
    fl::write(c, twoZoneFields(c), dir.path(), "overlap");
    test::expectFileError([&] { listFluentZones(dir / "overlap.dat.h5"); }, dir / "overlap.cas.h5",
                          "/meshes/1/cells/zoneTopology: zones \"lower\" and \"upper\" share cell 8");
    c = twoZoneCase();
    c.zones[1].maxId = 17;
    fl::write(c, twoZoneFields(c), dir.path(), "beyond");
    test::expectFileError([&] { readFluentCff(dir / "beyond.cas.h5"); }, dir / "beyond.cas.h5", "zone \"upper\" has cells 9 to 17, outside 1 to 16");
    c = twoZoneCase();
    fl::write(c, twoZoneFields(c), dir.path(), "names");
    replaceText(dir / "names.cas.h5", "/meshes/1/cells/zoneTopology/name", "lower");
    test::expectFileError([&] { readFluentCff(dir / "names.cas.h5"); }, dir / "names.cas.h5", "zoneTopology/name lists 1 names for 2 zones");
}

TEST(FluentCffFile, TheRoomHasOneZoneAndTwoDimensionalZonesFilterCells) {
    const fs::path data = test::sharedData("cfd/fluent_room/room.dat.h5");
    const std::vector<CellZoneInfo> zones = listFluentZones(data);
    ASSERT_EQ(zones.size(), 1u);
    EXPECT_EQ(zones[0].name, "fluid");
    EXPECT_EQ(zones[0].id, 2);
    EXPECT_EQ(zones[0].cells, 4338u);
    const auto whole = readFluentCff(data, {.field = "", .spacing = 0.05, .progress = {}});
    ASSERT_EQ(whole->times(), std::vector<double>{0.0});  // the room's flow time

    // A copy whose cells 1 to 2000 are zone "a" and the rest zone "b": each zone's samples are
    // the whole room's, the other zone's NaN, and together they are the room.
    test::TempDir dir;
    fs::copy_file(test::sharedData("cfd/fluent_room/room.cas.h5"), dir / "room.cas.h5");
    fs::copy_file(data, dir / "room.dat.h5");
    {
        const hid_t f = H5Fopen((dir / "room.cas.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        ASSERT_GE(f, 0);
        H5Ldelete(f, "/meshes/1/cells/zoneTopology", H5P_DEFAULT);
        H5Fclose(f);
    }
    {
        // The zone group alone, in the writer's layout.
        const hid_t f = H5Fopen((dir / "room.cas.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        fl::detail::group(f, "/meshes/1/cells/zoneTopology");
        const hid_t zt = H5Gopen2(f, "/meshes/1/cells/zoneTopology", H5P_DEFAULT);
        const std::uint64_t n = 2;
        fl::detail::attribute(zt, "nZones", H5T_NATIVE_UINT64, &n);
        H5Gclose(zt);
        fl::detail::dataset(f, "/meshes/1/cells/zoneTopology/id", H5T_STD_I32LE, H5T_NATIVE_INT32, std::vector<std::int32_t>{2, 3}, {2});
        fl::detail::dataset(f, "/meshes/1/cells/zoneTopology/minId", H5T_STD_U64LE, H5T_NATIVE_UINT64, std::vector<std::uint64_t>{1, 2001}, {2});
        fl::detail::dataset(f, "/meshes/1/cells/zoneTopology/maxId", H5T_STD_U64LE, H5T_NATIVE_UINT64, std::vector<std::uint64_t>{2000, 4338}, {2});
        fl::detail::text(f, "/meshes/1/cells/zoneTopology/name", "a;b");
        H5Fclose(f);
    }
    const auto a = readFluentCff(dir / "room.cas.h5", {.field = "", .spacing = 0.05, .progress = {}, .interpolation = {}, .box = {}, .timeStep = {}, .zones = {"a"}});
    const auto b = readFluentCff(dir / "room.cas.h5", {.field = "", .spacing = 0.05, .progress = {}, .interpolation = {}, .box = {}, .timeStep = {}, .zones = {"b"}});
    ASSERT_EQ(a->dims(), whole->dims());
    ASSERT_EQ(b->dims(), whole->dims());
    EXPECT_EQ(a->origin(), whole->origin());
    const auto va = a->values<float>(), vb = b->values<float>(), vw = whole->values<float>();
    std::uint64_t inA = 0, inB = 0;
    for (std::size_t i = 0; i < vw.size(); ++i) {
        EXPECT_FALSE(!std::isnan(va[i]) && !std::isnan(vb[i])) << i;
        if (!std::isnan(va[i])) {
            ++inA;
            EXPECT_EQ(va[i], vw[i]) << i;
        } else if (!std::isnan(vb[i])) {
            ++inB;
            EXPECT_EQ(vb[i], vw[i]) << i;
        } else {
            EXPECT_TRUE(std::isnan(vw[i])) << i;
        }
    }
    EXPECT_GT(inA, 100u);
    EXPECT_GT(inB, 100u);
    test::expectFileError([&] { readFluentCff(dir / "room.dat.h5", {.field = "", .spacing = 0.05, .progress = {}, .interpolation = {}, .box = {}, .timeStep = {}, .zones = {"fluid"}}); },
                          dir / "room.cas.h5", "has no cell zone named \"fluid\" (zones: a, b)");
}

namespace {

/// SV_T at a time: linear() at each centroid plus 10 t; SV_U (T, 0, 0).
std::vector<fl::Field> fieldsAt(const fl::Case& c, double t) {
    fl::Field temperature{"SV_T", 1, {}, 1}, u{"SV_U", 3, {}, 1};
    for (const glm::dvec3& centre : c.centroids) {
        temperature.values.push_back(fl::linear(centre) + 10.0 * t);
        u.values.insert(u.values.end(), {fl::linear(centre) + 10.0 * t, 0.0, 0.0});
    }
    return {temperature, u};
}

}  // namespace

TEST(FluentCffFile, DataFilesBesideACaseAreATimeSeriesByFlowTime) {
    test::TempDir dir;
    const fl::Case c = fl::boxCase(2, 2, 2, 1.0, fl::BoxCells::Hexahedra);
    fl::writeCase(c, dir.path(), "run");
    // Out of filename order: run-1 is the latest, run-2 the first.
    const std::vector<std::pair<std::string, double>> files{{"run-1-00300.dat.h5", 0.5}, {"run-1-00100.dat.h5", 0.1}, {"run-1-00200.dat.h5", 0.25}};
    for (const auto& [name, t] : files) fl::writeData(8, fieldsAt(c, t), dir / name, "run.cas.h5", t);
    // Not part of the series: a data file of another case in the same folder.
    fl::writeData(8, fieldsAt(c, 9.0), dir / "other.dat.h5", "other.cas.h5", 9.0);

    const Box3 grid{glm::dvec3(0.25), glm::dvec3(1.75)};
    for (const fs::path& given : {dir / "run.cas.h5", dir / "run-1-00300.dat.h5"}) {
        SCOPED_TRACE(given.filename().string());
        const auto volume = readFluentCff(given, {.field = "", .spacing = 0.5, .progress = {}, .interpolation = {}, .box = grid});
        ASSERT_EQ(volume->timeStepCount(), 3u);
        EXPECT_EQ(volume->times(), (std::vector<double>{0.1, 0.25, 0.5}));
        const Dims3 d = volume->dims();
        ASSERT_EQ(d, (Dims3{4, 4, 4}));
        for (std::size_t step = 0; step < 3; ++step) {
            for (std::uint64_t i = 0; i < d[0] * d[1] * d[2]; ++i) {
                const glm::dvec3 p = samplePosition(*volume, i % d[0], (i / d[0]) % d[1], i / (d[0] * d[1]));
                const glm::dvec3 centre = glm::floor(p) + 0.5;
                EXPECT_NEAR(volume->values<float>(step)[i], fl::linear(centre) + 10.0 * volume->times()[step], 1e-4) << step << ": " << p.x << " " << p.y << " " << p.z;
            }
        }
        // One step by its index in flow-time order.
        const auto second = readFluentCff(given, {.field = "", .spacing = 0.5, .progress = {}, .interpolation = {}, .box = grid, .timeStep = 1});
        ASSERT_EQ(second->timeStepCount(), 1u);
        EXPECT_EQ(second->times(), std::vector<double>{0.25});
        EXPECT_EQ(std::memcmp(second->bytes().data(), volume->bytes(1).data(), second->bytes().size()), 0);
    }
    test::expectFileError([&] { readFluentCff(dir / "run.cas.h5", {.field = "", .spacing = 0.5, .progress = {}, .interpolation = {}, .box = {}, .timeStep = 3}); },
                          dir / "run.cas.h5", "the case has 3 data files (flow times 0.1, 0.25, 0.5); time step 3 does not exist");
    // Fluent writes the case's name as it was given, with a folder of the machine that ran it.
    fs::create_directory(dir / "windows");
    fl::writeCase(c, dir / "windows", "run");
    fl::writeData(8, fieldsAt(c, 0.75), dir / "windows" / "step.dat.h5", "D:\\cfd\\run.cas.h5", 0.75);
    EXPECT_EQ(readFluentCff(dir / "windows" / "step.dat.h5", {.field = "", .spacing = 0.5, .progress = {}})->times(), std::vector<double>{0.75});

    const UnstructuredMesh mesh = readFluentMesh(dir / "run.cas.h5");
    EXPECT_EQ(mesh.times, (std::vector<double>{0.1, 0.25, 0.5}));
    ASSERT_EQ(mesh.fields.size(), 2u);
    ASSERT_EQ(mesh.fields[0].steps.size(), 3u);
    EXPECT_NEAR(mesh.fields[0].steps[2][0], fl::linear(c.centroids[0]) + 5.0, 1e-4);

    // info lists the times; import writes every step with its time.
    const auto info = test::runBauvox({"info", (dir / "run-1-00100.dat.h5").string(), "--json"});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find(R"("times":[0.1,0.25,0.5])"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find(R"("timesteps":3)"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find(R"("zones":[{"name":"all","id":0,"cells":8}])"), std::string::npos) << info.out;
    const auto imported = test::runBauvox({"import", (dir / "run.cas.h5").string(), "--spacing", "0.5", "-o", (dir / "run.h5").string()});
    ASSERT_EQ(imported.exitCode, 0) << imported.err;
    const auto back = readVolume(dir / "run.h5");
    EXPECT_EQ(back->times(), (std::vector<double>{0.1, 0.25, 0.5}));
    const auto one = test::runBauvox({"import", (dir / "run.cas.h5").string(), "--time", "2", "--spacing", "0.5", "-o", (dir / "last.h5").string()});
    ASSERT_EQ(one.exitCode, 0) << one.err;
    const auto last = readVolume(dir / "last.h5");  // one volume: the .h5 writer keeps times for series only
    ASSERT_EQ(last->timeStepCount(), 1u);
    ASSERT_EQ(last->dims(), back->dims());
    EXPECT_EQ(std::memcmp(last->bytes().data(), back->bytes(2).data(), last->bytes().size()), 0);
}

TEST(FluentCffFile, BadDataFilesOfASeriesAreErrorsNamingTheFile) {
    const fl::Case c = fl::boxCase(2, 2, 2, 1.0, fl::BoxCells::Hexahedra);
    const fl::Case small = fl::boxCase(2, 2, 1, 1.0, fl::BoxCells::Hexahedra);
    const fl::Case large = fl::boxCase(2, 2, 4, 1.0, fl::BoxCells::Hexahedra);
    struct Bad {
        const char* name;
        std::function<void(const fs::path& folder)> write;  ///< adds run-9.dat.h5 (or breaks one)
        std::string fragment;
    };
    const std::vector<Bad> bad{
        {"fewer cells", [&](const fs::path& folder) { fl::writeData(4, fieldsAt(small, 0.7), folder / "run-9.dat.h5", "run.cas.h5", 0.7); },
         "field \"SV_T\" has cells 1 to 4, run-1.dat.h5 has cells 1 to 8: not a data file of the same mesh"},
        {"more cells", [&](const fs::path& folder) { fl::writeData(16, fieldsAt(large, 0.7), folder / "run-9.dat.h5", "run.cas.h5", 0.7); },
         "/results/1/phase-1/cells/SV_T/1: ids 1 to 16 are outside 1 to 8"},
        {"no flow time", [&](const fs::path& folder) { fl::writeData(8, fieldsAt(c, 0.7), folder / "run-9.dat.h5", "run.cas.h5"); },
         "has no flow time (no (flow-time T) in /settings/Data Variables); each of the 3 data files of run.cas.h5 needs one"},
        {"a time twice", [&](const fs::path& folder) { fl::writeData(8, fieldsAt(c, 0.2), folder / "run-9.dat.h5", "run.cas.h5", 0.2); },
         "has flow time 0.2, as run-2.dat.h5 has: two data files of run.cas.h5 at one time"},
        {"a field missing", [&](const fs::path& folder) { fl::writeData(8, {fieldsAt(c, 0.7)[1]}, folder / "run-9.dat.h5", "run.cas.h5", 0.7); },
         "has no cell field \"SV_T\" (/results/1/phase-1/cells/SV_T/1), which run-1.dat.h5 of the same case has"},
    };
    test::TempDir dir;
    for (const Bad& b : bad) {
        SCOPED_TRACE(b.name);
        const fs::path folder = dir / std::to_string(&b - bad.data());
        fs::create_directory(folder);
        fl::writeCase(c, folder, "run");
        fl::writeData(8, fieldsAt(c, 0.1), folder / "run-1.dat.h5", "run.cas.h5", 0.1);
        fl::writeData(8, fieldsAt(c, 0.2), folder / "run-2.dat.h5", "run.cas.h5", 0.2);
        b.write(folder);
        test::expectFileError([&] { readFluentCff(folder / "run.cas.h5", {.field = "SV_T", .spacing = 0.5, .progress = {}}); }, folder / "run-9.dat.h5", b.fragment);
    }
}

TEST(FluentCffFile, TwoDimensionalSeriesRasteriseEachStep) {
    // Two renamed copies of the room's data file (their Case File names roomsp.cas.h5, which is not
    // here: they belong to room.cas.h5 by name), the second with SV_T + 1 at flow time 2.5.
    test::TempDir dir;
    fs::copy_file(test::sharedData("cfd/fluent_room/room.cas.h5"), dir / "room.cas.h5");
    fs::copy_file(test::sharedData("cfd/fluent_room/room.dat.h5"), dir / "room-0100.dat.h5");
    fs::copy_file(test::sharedData("cfd/fluent_room/room.dat.h5"), dir / "room-0050.dat.h5");
    const std::string path = "/results/1/phase-1/cells/SV_T/1";
    std::vector<float> t = cellField(dir / "room-0100.dat.h5", path);
    std::vector<double> plusOne(t.begin(), t.end());
    for (double& v : plusOne) v += 1.0;
    replaceDataset(dir / "room-0100.dat.h5", path, plusOne, {plusOne.size()});
    replaceText(dir / "room-0100.dat.h5", "/settings/Data Variables", "(37 (\n (flow-time 2.5)\n (time-step 100)))");
    replaceText(dir / "room-0050.dat.h5", "/settings/Data Variables", "(37 (\n (flow-time 1.25)\n (time-step 50)))");
    const auto volume = readFluentCff(dir / "room-0050.dat.h5", {.field = "", .spacing = 0.05, .progress = {}});
    ASSERT_EQ(volume->timeStepCount(), 2u);
    EXPECT_EQ(volume->times(), (std::vector<double>{1.25, 2.5}));
    const auto first = volume->values<float>(0), second = volume->values<float>(1);
    std::uint64_t inside = 0;
    for (std::size_t i = 0; i < first.size(); ++i) {
        EXPECT_EQ(std::isnan(first[i]), std::isnan(second[i])) << i;
        if (std::isnan(first[i])) continue;
        ++inside;
        EXPECT_NEAR(second[i], first[i] + 1.0f, 1e-3f) << i;
    }
    EXPECT_GT(inside, 1000u);
    const auto info = test::runBauvox({"info", (dir / "room.cas.h5").string(), "--json"});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find(R"("times":[1.25,2.5])"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find(R"("zones":[{"name":"fluid","id":2,"cells":4338}])"), std::string::npos) << info.out;
}
