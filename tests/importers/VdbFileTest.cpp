#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include <openvdb/openvdb.h>

#include "ImporterTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/importers/VolumeReader.hpp"

using namespace bauvox;
using namespace bauvox::importers;

namespace {

template <class T> Volume patterned(ScalarType type, const std::string& name) {
    Volume v({5, 4, 3}, type, 1);
    auto values = v.mutableValues<T>();
    for (std::size_t i = 0; i < values.size(); ++i) {
        // Zeros included: they become inactive VDB voxels and must still come back.
        values[i] = static_cast<T>(i % 7 == 0 ? 0 : (static_cast<int>(i) * 37 % 251) - (std::is_signed_v<T> ? 100 : 0));
    }
    v.setName(name);
    v.setUnit("m/s");
    v.setSpacing({0.1, 0.2, 0.3});
    v.setOrigin({-1.0, 2.0, 0.5});
    glm::dmat4 m(1.0);
    m[0][1] = 0.5;  // a shear, to see every entry survive
    m[3] = {100.0, -50.0, 3.25, 1.0};
    v.setLocalToBuilding(m);
    return v;
}

void expectSame(const Volume& a, const Volume& b) {
    EXPECT_EQ(a.dims(), b.dims());
    EXPECT_EQ(a.scalarType(), b.scalarType());
    EXPECT_EQ(a.name(), b.name());
    EXPECT_EQ(a.unit(), b.unit());
    EXPECT_EQ(a.localToBuilding(), b.localToBuilding());
    // The transform is bit-exact too.
    EXPECT_EQ(a.spacing(), b.spacing());
    EXPECT_EQ(a.origin(), b.origin());
    EXPECT_EQ(a.direction(), b.direction());
    ASSERT_EQ(a.timeStepCount(), b.timeStepCount());
    for (std::size_t s = 0; s < a.timeStepCount(); ++s) {
        const auto x = a.bytes(s), y = b.bytes(s);
        ASSERT_EQ(x.size(), y.size());
        EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size()), 0) << "step " << s;
    }
}

}  // namespace

TEST(VdbFile, RoundTripIsBitExactForEveryScalarType) {
    test::TempDir dir;
    const Volume volumes[] = {
        patterned<std::uint8_t>(ScalarType::UInt8, "u8"),     patterned<std::int8_t>(ScalarType::Int8, "i8"),
        patterned<std::uint16_t>(ScalarType::UInt16, "u16"),  patterned<std::int16_t>(ScalarType::Int16, "i16"),
        patterned<std::uint32_t>(ScalarType::UInt32, "u32"),  patterned<std::int32_t>(ScalarType::Int32, "i32"),
        patterned<float>(ScalarType::Float32, "f32"),         patterned<double>(ScalarType::Float64, "f64"),
    };
    std::vector<const Volume*> pointers;
    for (const Volume& v : volumes) pointers.push_back(&v);
    writeVdb(dir / "all.vdb", pointers, "unit test");
    EXPECT_FALSE(std::filesystem::exists(dir / "all.vdb.part"));
    for (const Volume& v : volumes) {
        SCOPED_TRACE(v.name());
        expectSame(v, *readVdb(dir / "all.vdb", v.name()));
    }
    const auto grids = listVdbGrids(dir / "all.vdb");
    ASSERT_EQ(grids.size(), 8u);
    const auto f32 = std::find_if(grids.begin(), grids.end(), [](const VdbGridInfo& g) { return g.name == "f32"; });
    ASSERT_NE(f32, grids.end());
    EXPECT_EQ(f32->valueType, "float");
    EXPECT_NEAR(f32->voxelSize.y, 0.2, 1e-12);
    EXPECT_EQ(f32->indexBox, (std::array<std::int64_t, 6>{0, 0, 0, 4, 3, 2}));
}

TEST(VdbFile, NaNVoxelsAndTimeSeriesSurvive) {
    test::TempDir dir;
    Volume v({3, 3, 3}, ScalarType::Float32, 4);
    for (std::size_t s = 0; s < 4; ++s) {
        auto values = v.mutableValues<float>(s);
        for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(s * 100 + i);
        values[13] = std::nanf("");
    }
    v.setName("series");
    v.setTimes({0.0, 0.25, 0.5, 0.75});
    const Volume* list[] = {&v};
    writeVdb(dir / "series.vdb", list);
    const auto back = readVdb(dir / "series.vdb", "series");
    ASSERT_EQ(back->timeStepCount(), 4u);
    EXPECT_EQ(back->times(), v.times());
    EXPECT_TRUE(std::isnan(back->values<float>(2)[13]));
    EXPECT_EQ(back->values<float>(3)[26], 326.0f);
    // Without a grid name the series the first grid belongs to is read.
    EXPECT_EQ(readVdb(dir / "series.vdb")->timeStepCount(), 4u);
    for (const VdbGridInfo& g : listVdbGrids(dir / "series.vdb")) {
        EXPECT_EQ(g.name, "series.t000" + std::to_string(g.timeStep));
    }
}

TEST(VdbFile, MissingGridListsTheGrids) {
    test::TempDir dir;
    const Volume v = patterned<float>(ScalarType::Float32, "temperature");
    const Volume* list[] = {&v};
    writeVdb(dir / "t.vdb", list);
    try {
        readVdb(dir / "t.vdb", "velocity");
        FAIL();
    } catch (const FileError& e) {
        EXPECT_EQ(std::string(e.what()), (dir / "t.vdb").string() + ": no grid named \"velocity\" (grids: temperature)");
    }
}

TEST(VdbFile, BadFilesGiveFileErrors) {
    test::TempDir dir;
    const Volume v = patterned<float>(ScalarType::Float32, "f");
    const Volume* list[] = {&v};
    writeVdb(dir / "good.vdb", list);
    std::ifstream in(dir / "good.vdb", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dir / "cut.vdb", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    std::ofstream(dir / "random.vdb", std::ios::binary) << "not a vdb file, just text";
    std::ofstream(dir / "empty.vdb", std::ios::binary);
    for (const char* name : {"cut.vdb", "random.vdb", "empty.vdb", "missing.vdb"}) {
        SCOPED_TRACE(name);
        try {
            readVolume(dir / name);
            FAIL() << "expected FileError";
        } catch (const FileError& e) {
            EXPECT_EQ(e.file(), dir / name);
        }
    }
    Volume unnamed({2, 2, 2}, ScalarType::Float32);
    const Volume* bad[] = {&unnamed};
    EXPECT_THROW(writeVdb(dir / "unnamed.vdb", bad), FileError);
}

namespace {

/// Writes grids with OpenVDB's own API, as another tool would (no bauvox metadata).
void writeForeign(const std::filesystem::path& file, const openvdb::GridPtrVec& grids) {
    openvdb::io::File out(file.string());
    out.write(grids);
    out.close();
}

}  // namespace

TEST(VdbFile, ForeignSparseGridKeepsTransformActiveBoxAndBackground) {
    openvdb::initialize();
    test::TempDir dir;
    auto grid = openvdb::FloatGrid::create(-5.0f);  // background: what inactive voxels read as
    grid->setName("density");
    grid->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
    grid->transform().postTranslate(openvdb::Vec3d(1.0, 2.0, 3.0));
    auto acc = grid->getAccessor();
    acc.setValue(openvdb::Coord(10, 20, 30), 1.5f);   // two blobs far apart: a sparse grid
    acc.setValue(openvdb::Coord(13, 24, 31), 2.5f);
    acc.setValue(openvdb::Coord(11, 21, 30), 7.0f);
    auto ints = openvdb::Int32Grid::create(0);
    ints->setName("labels");
    ints->getAccessor().setValue(openvdb::Coord(-2, 0, 0), -7);
    ints->getAccessor().setValue(openvdb::Coord(1, 1, 1), 9);
    auto mask = openvdb::BoolGrid::create(false);
    mask->setName("mask");
    mask->getAccessor().setValue(openvdb::Coord(0, 0, 0), true);
    mask->getAccessor().setValue(openvdb::Coord(2, 0, 0), true);
    auto doubles = openvdb::DoubleGrid::create(0.0);
    doubles->setName("precise");
    doubles->getAccessor().setValue(openvdb::Coord(0, 0, 0), 1.0 / 3.0);
    writeForeign(dir / "foreign.vdb", {grid, ints, mask, doubles});

    const auto v = readVolume(dir / "foreign.vdb", {.grid = "density", .timeStep = std::nullopt, .progress = {}});
    EXPECT_EQ(v->dims(), (Dims3{4, 5, 2}));  // the active box (10,20,30)..(13,24,31), not the whole index space
    EXPECT_EQ(v->scalarType(), ScalarType::Float32);
    EXPECT_EQ(v->spacing(), glm::dvec3(0.5));
    EXPECT_EQ(v->origin(), glm::dvec3(1.0 + 0.5 * 10, 2.0 + 0.5 * 20, 3.0 + 0.5 * 30));
    EXPECT_EQ(v->valueAt(0, 0, 0), 1.5);
    EXPECT_EQ(v->valueAt(3, 4, 1), 2.5);
    EXPECT_EQ(v->valueAt(1, 1, 0), 7.0);
    EXPECT_EQ(v->valueAt(2, 2, 1), -5.0);  // inactive: the background
    const auto labels = readVolume(dir / "foreign.vdb", {.grid = "labels", .timeStep = std::nullopt, .progress = {}});
    EXPECT_EQ(labels->scalarType(), ScalarType::Int32);
    EXPECT_EQ(labels->dims(), (Dims3{4, 2, 2}));
    EXPECT_EQ(labels->valueAt(0, 0, 0), -7.0);
    EXPECT_EQ(labels->origin(), glm::dvec3(-2, 0, 0));
    const auto m = readVolume(dir / "foreign.vdb", {.grid = "mask", .timeStep = std::nullopt, .progress = {}});
    EXPECT_EQ(m->scalarType(), ScalarType::UInt8);
    EXPECT_EQ(m->values<std::uint8_t>()[0], 1);
    EXPECT_EQ(m->values<std::uint8_t>()[1], 0);
    EXPECT_EQ(m->values<std::uint8_t>()[2], 1);
    EXPECT_EQ(readVolume(dir / "foreign.vdb", {.grid = "precise", .timeStep = std::nullopt, .progress = {}})->values<double>()[0], 1.0 / 3.0);
    // Without a name: the first grid.
    EXPECT_EQ(readVolume(dir / "foreign.vdb")->name(), "density");
    const auto grids = listVdbGrids(dir / "foreign.vdb");
    ASSERT_EQ(grids.size(), 4u);
    EXPECT_EQ(grids[0].activeVoxelCount, 3u);
    EXPECT_EQ(grids[0].indexBox, (std::array<std::int64_t, 6>{10, 20, 30, 13, 24, 31}));
    EXPECT_EQ(grids[2].valueType, "bool");
}

TEST(VdbFile, SparseGridWhoseActiveBoxIsTooLargeIsRefused) {
    openvdb::initialize();
    test::TempDir dir;
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("far");
    grid->getAccessor().setValue(openvdb::Coord(0, 0, 0), 1.0f);
    grid->getAccessor().setValue(openvdb::Coord(100000, 100000, 100000), 1.0f);
    writeForeign(dir / "far.vdb", {grid});
    test::expectFileError([&] { readVolume(dir / "far.vdb"); }, dir / "far.vdb", "more than the memory limit");
    auto vec = openvdb::Vec3SGrid::create();
    vec->setName("vectors");
    vec->getAccessor().setValue(openvdb::Coord(0, 0, 0), openvdb::Vec3s(1, 2, 3));
    writeForeign(dir / "vec.vdb", {vec});
    test::expectFileError([&] { readVolume(dir / "vec.vdb"); }, dir / "vec.vdb", "unsupported value type vec3s");
}

TEST(VdbFile, TimeSeriesStepsAndLargeVolumesConvertInSlabs) {
    test::TempDir dir;
    // 40 x 30 x 50 uint16 is stored as an Int32Grid and converted slab by slab both ways.
    Volume big({40, 30, 50}, ScalarType::UInt16, 3);
    for (std::size_t s = 0; s < 3; ++s) {
        auto values = big.mutableValues<std::uint16_t>(s);
        for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<std::uint16_t>((i * 31 + s * 1000) % 65536);
    }
    big.setName("scan");
    big.setSpacing({0.06472222223333333, 0.0542391304478261, 1e-3});
    big.setOrigin({0.0099999988, -3.25, 1e5});
    big.setTimes({0.0, 1.5, 3.0});
    const Volume* list[] = {&big};
    writeVdb(dir / "big.vdb", list, "test");
    const auto all = readVdb(dir / "big.vdb", VdbReadOptions{.grid = "scan", .timeStep = std::nullopt, .progress = {}});
    expectSame(big, *all);
    EXPECT_EQ(all->spacing(), big.spacing());  // bit-exact, not only near
    EXPECT_EQ(all->origin(), big.origin());
    const auto one = readVdb(dir / "big.vdb", VdbReadOptions{.grid = "scan", .timeStep = 2, .progress = {}});
    ASSERT_EQ(one->timeStepCount(), 1u);
    EXPECT_EQ(std::memcmp(one->bytes().data(), big.bytes(2).data(), big.bytes(2).size()), 0);
    EXPECT_EQ(one->times(), (std::vector<double>{3.0}));
    test::expectFileError([&] { readVdb(dir / "big.vdb", VdbReadOptions{.grid = "scan", .timeStep = 3, .progress = {}}); },
                          dir / "big.vdb", "has 3 time step(s); step 3 does not exist");
    // Cancelling through the progress callback stops the read.
    EXPECT_THROW(readVdb(dir / "big.vdb", VdbReadOptions{.grid = "scan", .timeStep = std::nullopt,
                                                         .progress = [](double f, std::string_view) { return f < 0.5; }}),
                 Cancelled);
}
