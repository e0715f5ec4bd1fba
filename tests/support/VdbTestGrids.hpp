#pragma once

// Sparse OpenVDB grids the bricked-volume tests write (header-only: only test programs that link
// OpenVDB include it).

#include <filesystem>

#include <openvdb/openvdb.h>

namespace bauvox::test {

/// Activates a ball of @p radius voxels about @p centre, 1 at the centre falling to 0.2 at the rim.
inline void fillBall(openvdb::FloatGrid& grid, const openvdb::Coord& centre, int radius) {
    auto accessor = grid.getAccessor();
    for (int z = -radius; z <= radius; ++z)
        for (int y = -radius; y <= radius; ++y)
            for (int x = -radius; x <= radius; ++x) {
                const int r2 = x * x + y * y + z * z;
                if (r2 <= radius * radius) {
                    accessor.setValueOn(centre.offsetBy(x, y, z), 1.0f - 0.8f * static_cast<float>(r2) / static_cast<float>(radius * radius));
                }
            }
}

/// Writes the grid "balls": balls of radius 16 at (20, 20, 20) and at (@p far, @p far, @p far). With
/// the default the box is 4088^3 voxels (254 GiB as dense float32) with a few hundred KiB active.
inline void writeTwoFarBalls(const std::filesystem::path& file, int far = 4075) {
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("balls");
    fillBall(*grid, openvdb::Coord(20, 20, 20), 16);
    fillBall(*grid, openvdb::Coord(far, far, far), 16);
    openvdb::io::File out(file.string());
    out.write({grid});
}

}  // namespace bauvox::test
