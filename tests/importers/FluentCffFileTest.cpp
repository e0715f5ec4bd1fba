#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <set>

#include "ImporterTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/importers/FluentCffFile.hpp"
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
