#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <glm/gtc/type_precision.hpp>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>

#include "ImporterTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/LayerResolution.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/importers/VdbFile.hpp"

using namespace bauvox;
using namespace bauvox::importers;

namespace {

void writeGrids(const std::filesystem::path& file, openvdb::GridPtrVec grids) {
    openvdb::initialize();
    openvdb::io::File out(file.string());
    out.write(grids);
    out.close();
}

std::shared_ptr<BrickedVolume> readBricked(const std::filesystem::path& file, const std::string& grid = {},
                                           std::optional<std::size_t> timeStep = std::nullopt) {
    VdbReadOptions options;
    options.grid = grid;
    options.timeStep = timeStep;
    return readVdbBricked(file, options);
}

/// Every voxel of the bricked read equals the dense read (bit for bit), with the same geometry.
void expectSameAsDense(const Volume& dense, const BrickedVolume& bricked) {
    ASSERT_EQ(bricked.dims(), dense.dims());
    ASSERT_EQ(bricked.scalarType(), dense.scalarType());
    EXPECT_EQ(bricked.spacing(), dense.spacing());
    EXPECT_EQ(bricked.origin(), dense.origin());
    EXPECT_EQ(bricked.direction(), dense.direction());
    EXPECT_EQ(bricked.localToBuilding(), dense.localToBuilding());
    EXPECT_EQ(bricked.name(), dense.name());
    EXPECT_EQ(bricked.unit(), dense.unit());
    const Volume back = bricked.toVolume();
    ASSERT_EQ(back.bytes().size(), dense.bytes().size());
    EXPECT_EQ(std::memcmp(back.bytes().data(), dense.bytes().data(), dense.bytes().size()), 0);
}

/// The layout contract the GPU copies: every stored voxel of every brick, border included, is the
/// dense volume's voxel at its clamped position; a uniform brick's constant is every such voxel.
void expectBricksHoldTheirVoxels(const Volume& dense, const BrickedVolume& bricked) {
    const Dims3& d = dense.dims();
    const Dims3& grid = bricked.brickGrid();
    std::size_t wrong = 0;
    for (std::uint64_t bz = 0; bz < grid[2]; ++bz) {
        for (std::uint64_t by = 0; by < grid[1]; ++by) {
            for (std::uint64_t bx = 0; bx < grid[0]; ++bx) {
                const std::uint32_t entry = bricked.pageTable()[bricked.brickIndex(bx, by, bz)];
                const std::array<std::uint64_t, 3> b{bx, by, bz};
                for (std::uint64_t k = 0; k < kStoredBrickSize; ++k) {
                    for (std::uint64_t j = 0; j < kStoredBrickSize; ++j) {
                        for (std::uint64_t i = 0; i < kStoredBrickSize; ++i) {
                            const std::array<std::uint64_t, 3> s{i, j, k};
                            std::array<std::uint64_t, 3> v{};
                            for (std::size_t a = 0; a < 3; ++a) {
                                const auto p = static_cast<std::int64_t>(b[a] * kBrickSize + s[a]) - 1;
                                v[a] = static_cast<std::uint64_t>(std::clamp<std::int64_t>(p, 0, static_cast<std::int64_t>(d[a]) - 1));
                            }
                            const double expected = dense.valueAt(v[0], v[1], v[2]);
                            double held = 0.0;
                            if (BrickedVolume::isStored(entry)) {
                                const std::byte* brick = bricked.storedBrick(entry).data();
                                const std::size_t at = static_cast<std::size_t>((k * kStoredBrickSize + j) * kStoredBrickSize + i);
                                held = visitScalarType(bricked.scalarType(), [&]<class T>(T) { return static_cast<double>(reinterpret_cast<const T*>(brick)[at]); });
                            } else {
                                held = bricked.uniformValue(entry & ~BrickedVolume::kUniformBrick);
                            }
                            if (!(held == expected || (std::isnan(held) && std::isnan(expected)))) ++wrong;
                        }
                    }
                }
            }
        }
    }
    EXPECT_EQ(wrong, 0u) << "stored voxels that differ from the dense volume";
}

/// Fills a ball of @p radius voxels around @p centre with values that vary inside it.
void fillBall(openvdb::FloatGrid& grid, const openvdb::Coord& centre, int radius) {
    auto accessor = grid.getAccessor();
    for (int z = -radius; z <= radius; ++z) {
        for (int y = -radius; y <= radius; ++y) {
            for (int x = -radius; x <= radius; ++x) {
                const int r2 = x * x + y * y + z * z;
                if (r2 <= radius * radius) accessor.setValueOn(centre.offsetBy(x, y, z), 1.0f + 0.01f * static_cast<float>(r2));
            }
        }
    }
}

}  // namespace

TEST(VdbBricked, EqualsTheDenseReadAtEveryVoxel) {
    test::TempDir dir;
    openvdb::initialize();
    // A level set: a narrow band of leaves, inactive inside tiles of -background (not background,
    // so they must come back), plus an active 128^3 tile, a NaN voxel and a background of 3.
    auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(60.0f, openvdb::Vec3f(0.0f, 0.0f, 0.0f), 1.0f, 3.0f);
    grid->setName("band");
    ASSERT_EQ(grid->background(), 3.0f);
    grid->tree().addTile(2, openvdb::Coord(128, 0, 0), 7.5f, true);  // level 2: a 128^3 tile
    grid->getAccessor().setValueOn(openvdb::Coord(40, 40, 40), std::numeric_limits<float>::quiet_NaN());
    grid->getAccessor().setValueOn(openvdb::Coord(60, -5, 100), -2.0f);
    // The box starts at -64, so the tile starts on a brick boundary (relative 192, 64, 64): a brick
    // whose border reaches one voxel out of the tile must be gathered, not taken as the tile's value.
    grid->getAccessor().setValueOn(openvdb::Coord(-64, -64, -64), 1.0f);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
    writeGrids(dir / "band.vdb", {grid});

    const auto dense = readVdb(dir / "band.vdb", "band");
    const auto bricked = readBricked(dir / "band.vdb", "band");
    expectSameAsDense(*dense, *bricked);
    expectBricksHoldTheirVoxels(*dense, *bricked);
    // The box's first voxel, from the origin (index * 0.5).
    const glm::dvec3 first = dense->origin() / 0.5;
    const auto at = [&](int x, int y, int z) {
        return glm::u64vec3(static_cast<std::uint64_t>(x - first.x), static_cast<std::uint64_t>(y - first.y), static_cast<std::uint64_t>(z - first.z));
    };
    EXPECT_EQ(first, glm::dvec3(-64.0));
    EXPECT_EQ(dense->dims(), (Dims3{320, 192, 192}));
    // Inside the active tile the bricks are not stored; at the sphere's centre (inside its interior
    // tiles, -3) neither; the band's bricks are.
    for (const glm::u64vec3 v : {at(192, 64, 64), at(0, 0, 0)}) {
        const std::uint64_t brick = bricked->brickIndex(v.x / kBrickSize, v.y / kBrickSize, v.z / kBrickSize);
        EXPECT_FALSE(BrickedVolume::isStored(bricked->pageTable()[brick])) << v.x << " " << v.y << " " << v.z;
    }
    EXPECT_EQ(bricked->valueAt(at(192, 64, 64).x, at(192, 64, 64).y, at(192, 64, 64).z), 7.5);
    EXPECT_EQ(bricked->valueAt(at(0, 0, 0).x, at(0, 0, 0).y, at(0, 0, 0).z), -3.0);
    EXPECT_LT(bricked->storedBrickCount(), bricked->pageTable().size());
    EXPECT_GT(bricked->storedBrickCount(), 20u);

    std::mt19937 random(4);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Dims3& d = dense->dims();
    for (int i = 0; i < 20000; ++i) {
        // Clustered on the sphere's band and around brick borders as well as spread over the box.
        const glm::dvec3 q = i % 2 ? -first + glm::dvec3(60.0 * u(random), 60.0 * u(random), 60.0 * u(random))
                                   : glm::dvec3((u(random) + 1.0) * 0.5 * static_cast<double>(d[0]), (u(random) + 1.0) * 0.5 * static_cast<double>(d[1]),
                                                (u(random) + 1.0) * 0.5 * static_cast<double>(d[2]));
        const double a = bricked->sampleIndex(q), b = sampleTrilinear(*dense, q);
        ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << q.x << " " << q.y << " " << q.z << ": " << a << " vs " << b;
    }
}

TEST(VdbBricked, EveryValueTypeEqualsTheDenseRead) {
    test::TempDir dir;
    openvdb::initialize();
    // bauvox's own files: a recorded box, scalar types stored in wider grids.
    std::vector<Volume> volumes;
    for (ScalarType type : {ScalarType::UInt8, ScalarType::Int8, ScalarType::UInt16, ScalarType::Int16, ScalarType::UInt32, ScalarType::Int32,
                            ScalarType::Float32, ScalarType::Float64}) {
        Volume v({45, 33, 70}, type);
        visitScalarType(type, [&]<class T>(T) {
            auto values = v.mutableValues<T>();
            for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<T>(i % 3000 < 1500 ? 0 : (i * 31) % 97);
        });
        v.setName(std::string(scalarTypeName(type)));
        v.setSpacing({0.1, 0.2, 0.3});
        v.setOrigin({-1.0, 2.0, 0.5});
        volumes.push_back(std::move(v));
    }
    std::vector<const Volume*> pointers;
    for (const Volume& v : volumes) pointers.push_back(&v);
    writeVdb(dir / "all.vdb", pointers);
    for (const Volume& v : volumes) {
        SCOPED_TRACE(v.name());
        const auto dense = readVdb(dir / "all.vdb", v.name());
        const auto bricked = readBricked(dir / "all.vdb", v.name());
        expectSameAsDense(*dense, *bricked);
        expectBricksHoldTheirVoxels(*dense, *bricked);
    }
    // Other programs' int64 and bool grids.
    auto wide = openvdb::Int64Grid::create(-4);
    wide->setName("wide");
    auto mask = openvdb::BoolGrid::create(false);
    mask->setName("mask");
    for (int i = 0; i < 500; ++i) {
        const openvdb::Coord c((i * 37) % 90, (i * 11) % 40 - 20, (i * 5) % 70);
        wide->getAccessor().setValueOn(c, std::int64_t{1} << (i % 40));
        mask->getAccessor().setValueOn(c, true);
    }
    writeGrids(dir / "other.vdb", {wide, mask});
    for (const char* name : {"wide", "mask"}) {
        SCOPED_TRACE(name);
        expectSameAsDense(*readVdb(dir / "other.vdb", name), *readBricked(dir / "other.vdb", name));
    }
}

TEST(VdbBricked, TwoSpheresFarApartLoadWithinTheMemoryCap) {
    test::TempDir dir;
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("spheres");
    fillBall(*grid, openvdb::Coord(20, 20, 20), 16);
    fillBall(*grid, openvdb::Coord(4075, 4075, 4075), 16);
    writeGrids(dir / "far.vdb", {grid});

    // The box is 4088^3 voxels: 254 GiB dense. A 256 MiB cap refuses the dense read and holds the bricks.
    test::ScopedMemoryLimit cap(std::uint64_t{256} << 20);
    test::expectFileError([&] { readVdb(dir / "far.vdb"); }, dir / "far.vdb", "active bounding box");
    const auto bricked = readBricked(dir / "far.vdb");
    EXPECT_EQ(bricked->dims(), (Dims3{4088, 4088, 4088}));
    EXPECT_EQ(bricked->brickGrid(), (Dims3{128, 128, 128}));
    // Each ball (33 voxels across) meets at most 3 bricks per axis with their borders.
    EXPECT_GE(bricked->storedBrickCount(), 2u);
    EXPECT_LE(bricked->storedBrickCount(), 2u * 27u);
    const double denseBytes = 4088.0 * 4088.0 * 4088.0 * 4.0;
    EXPECT_LT(static_cast<double>(bricked->storedBytes()), denseBytes / 10000.0);
    EXPECT_LT(bricked->storedBytes(), std::uint64_t{32} << 20);
    // The balls' voxels, relative to the box's first voxel (4, 4, 4).
    EXPECT_FLOAT_EQ(static_cast<float>(bricked->valueAt(16, 16, 16)), 1.0f);
    EXPECT_FLOAT_EQ(static_cast<float>(bricked->valueAt(16 + 3, 16, 16)), 1.09f);
    EXPECT_FLOAT_EQ(static_cast<float>(bricked->valueAt(4071, 4071, 4071)), 1.0f);
    EXPECT_EQ(bricked->valueAt(2000, 2000, 2000), 0.0);
    EXPECT_FLOAT_EQ(static_cast<float>(bricked->sampleIndex({16.5, 16.0, 16.0})), (1.0f + 1.01f) / 2.0f);
    const ValueRange r = bricked->brickRange(0, 0, 0);
    EXPECT_EQ(r.min, 0.0);
    EXPECT_FLOAT_EQ(static_cast<float>(r.max), 1.0f + 0.01f * 16 * 16);
}

TEST(VdbBricked, HostileBoxesAreRefusedCleanly) {
    test::TempDir dir;
    openvdb::initialize();
    // Voxels 2^31 apart: the page table's size overflows; 2^21 apart: it is over the cap.
    auto wide = openvdb::FloatGrid::create(0.0f);
    wide->setName("wide");
    wide->getAccessor().setValueOn(openvdb::Coord(-(1 << 30), -(1 << 30), -(1 << 30)), 1.0f);
    wide->getAccessor().setValueOn(openvdb::Coord((1 << 30), (1 << 30), (1 << 30)), 1.0f);
    auto large = openvdb::FloatGrid::create(0.0f);
    large->setName("large");
    large->getAccessor().setValueOn(openvdb::Coord(0, 0, 0), 1.0f);
    large->getAccessor().setValueOn(openvdb::Coord(1 << 21, 1 << 21, 1 << 21), 1.0f);
    auto vec = openvdb::Vec3SGrid::create();
    vec->setName("vec");
    vec->getAccessor().setValue(openvdb::Coord(0, 0, 0), openvdb::Vec3s(1, 2, 3));
    writeGrids(dir / "hostile.vdb", {wide, large, vec});

    test::ScopedMemoryLimit cap(std::uint64_t{256} << 20);
    const auto path = dir / "hostile.vdb";
    test::expectFileError([&] { readBricked(path, "wide"); }, path, "overflows");
    test::expectFileError([&] { readBricked(path, "large"); }, path, "page table");
    test::expectFileError([&] { readBricked(path, "large"); }, path, "memory limit");

    // The other failures say what the dense reader says.
    for (const char* name : {"vec", "missing"}) {
        std::string denseMessage, brickedMessage;
        try {
            readVdb(path, name);
        } catch (const FileError& e) {
            denseMessage = e.what();
        }
        try {
            readBricked(path, name);
        } catch (const FileError& e) {
            brickedMessage = e.what();
        }
        EXPECT_FALSE(denseMessage.empty());
        EXPECT_EQ(brickedMessage, denseMessage);
    }

    // A time series is read one step at a time.
    Volume series({3, 3, 3}, ScalarType::Float32, 2);
    series.setName("series");
    const Volume* list[] = {&series};
    writeVdb(dir / "series.vdb", list);
    test::expectFileError([&] { readBricked(dir / "series.vdb"); }, dir / "series.vdb", "one time step at a time");
    EXPECT_EQ(readBricked(dir / "series.vdb", "series", 1)->dims(), (Dims3{3, 3, 3}));
}

// Scenes (loadSceneData) keep an OpenVDB grid as bricks under the sparse-grid rule (keepsOnlyAsBricks).

namespace {

/// A scene of the layers @p layersJson (a JSON array's contents) over files in @p dir.
Scene sceneOf(const std::filesystem::path& dir, const std::string& layersJson) {
    return parseScene(R"({"bauvox_scene": 1, "volumes": [)" + layersJson + "]}", dir);
}

}  // namespace

TEST(VdbBricked, SceneKeepsAGridTooLargeToDensifyAsBricksAndTheRestDense) {
    test::TempDir dir;
    openvdb::initialize();
    auto far = openvdb::FloatGrid::create(0.0f);
    far->setName("spheres");
    fillBall(*far, openvdb::Coord(20, 20, 20), 16);
    fillBall(*far, openvdb::Coord(4075, 4075, 4075), 16);
    writeGrids(dir / "far.vdb", {far});
    auto near = openvdb::FloatGrid::create(0.0f);
    near->setName("ball");
    fillBall(*near, openvdb::Coord(0, 0, 0), 10);
    writeGrids(dir / "near.vdb", {near});

    test::ScopedMemoryLimit cap(std::uint64_t{256} << 20);
    const SceneData data = loadSceneData(sceneOf(dir.path(), R"({"name": "far", "file": "far.vdb", "mode": "maximum"},
                                                               {"name": "near", "file": "near.vdb", "mode": "maximum"})"));
    ASSERT_EQ(data.volumes.size(), 2u);
    EXPECT_EQ(data.volumes[0], nullptr) << "the 4088^3 box is never densified";
    ASSERT_NE(layerBricks(data, 0), nullptr);
    EXPECT_EQ(layerBricks(data, 0)->dims(), (Dims3{4088, 4088, 4088}));
    EXPECT_LT(layerBricks(data, 0)->storedBytes(), std::uint64_t{32} << 20);
    ASSERT_NE(data.volumes[1], nullptr) << "a small grid stays dense";
    EXPECT_EQ(layerBricks(data, 1), nullptr);

    // Resolution reads the bricks: the range is the balls' (background 0 to a rim of 1 + 0.01 * 256),
    // the box is the grid's, one step.
    const ResolvedLayer r = resolveLayer(data, 0);
    EXPECT_EQ(r.valueRange[0], 0.0);
    EXPECT_FLOAT_EQ(static_cast<float>(r.valueRange[1]), 1.0f + 0.01f * 256.0f);
    EXPECT_EQ(r.timeStep, 0u);
    EXPECT_EQ(r.timeBlend, 0.0);
    const Box3 box = layerBricks(data, 0)->localBounds();
    EXPECT_EQ(box.min, glm::dvec3(4.0));
    EXPECT_EQ(box.max, glm::dvec3(4091.0));
}

TEST(VdbBricked, SparseGridRuleNamesItsThresholds) {
    const std::uint64_t cap = std::uint64_t{256} << 20;
    test::ScopedMemoryLimit limit(cap);
    VdbGridShape shape;
    shape.scalarType = ScalarType::Float32;
    // Fits the cap, small box: dense however empty.
    shape.dims = {256, 256, 256};
    shape.activeVoxels = 1;
    EXPECT_FALSE(keepsOnlyAsBricks(shape));
    // Over the cap (4 bytes a voxel): bricks, even when full.
    shape.dims = {512, 512, 257};
    shape.activeVoxels = 512 * 512 * 257;
    EXPECT_TRUE(keepsOnlyAsBricks(shape));
    // Under the cap, more than kSparseGridMinimumVoxels: bricks below 1 active in kSparseGridActiveRatio.
    test::ScopedMemoryLimit wide(std::uint64_t{8} << 30);
    shape.dims = {1024, 512, 257};
    const std::uint64_t box = 1024ull * 512 * 257;
    shape.activeVoxels = box / kSparseGridActiveRatio - 1;
    EXPECT_TRUE(keepsOnlyAsBricks(shape));
    shape.activeVoxels = box / kSparseGridActiveRatio + 1;
    EXPECT_FALSE(keepsOnlyAsBricks(shape));
    // A time series stays dense (the bricked reader reads one grid).
    shape.activeVoxels = 1;
    shape.timeSteps = 2;
    EXPECT_FALSE(keepsOnlyAsBricks(shape));
    // Sides whose product passes 2^64 are compared without overflow.
    shape.timeSteps = 1;
    shape.dims = {std::uint64_t{1} << 31, std::uint64_t{1} << 31, std::uint64_t{1} << 31};
    EXPECT_TRUE(keepsOnlyAsBricks(shape));
}

TEST(VdbBricked, SceneRefusesDerivedLayersOverBricksByJsonPathAndLoadsLitOnes) {
    test::TempDir dir;
    openvdb::initialize();
    auto far = openvdb::FloatGrid::create(0.0f);
    far->setName("spheres");
    fillBall(*far, openvdb::Coord(0, 0, 0), 4);
    fillBall(*far, openvdb::Coord(2000, 0, 0), 4);
    writeGrids(dir / "far.vdb", {far});
    // The box, 2009 x 9 x 9 float32 voxels (636 KiB), is over a 512 KiB cap: kept as bricks.
    test::ScopedMemoryLimit cap(std::uint64_t{512} << 10);
    const auto expectSceneError = [&](const std::string& layers, const std::string& path, const std::string& words) {
        try {
            loadSceneData(sceneOf(dir.path(), layers));
            ADD_FAILURE() << "accepted: " << layers;
        } catch (const SceneError& e) {
            EXPECT_EQ(e.jsonPath(), path) << e.what();
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        }
    };
    expectSceneError(R"({"name": "far", "file": "far.vdb", "mode": "maximum"},
                        {"name": "twice", "expression": "2 * far", "mode": "maximum"})",
                     "volumes[1].expression", "reads layer \"far\", which is kept only as bricks");
    // Lit or unlit, it loads as bricks (a lit mode's gradient is computed from them).
    for (const char* mode : {"cross-section", "boundary", "cloud"}) {
        SCOPED_TRACE(mode);
        const SceneData data = loadSceneData(sceneOf(dir.path(), std::string(R"({"name": "far", "file": "far.vdb", "mode": ")") + mode + R"("})"));
        ASSERT_NE(layerBricks(data, 0), nullptr);
        EXPECT_EQ(data.volumes.at(0), nullptr);
        EXPECT_EQ(layerBricks(data, 0)->dims(), (Dims3{2009, 9, 9}));
    }
}
