#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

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
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(a.spacing()[c], b.spacing()[c], 1e-12);
        EXPECT_NEAR(a.origin()[c], b.origin()[c], 1e-12);
    }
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
