#include "bauvox/render/Gradient.hpp"

#include <cmath>
#include <thread>

namespace bauvox::render {

std::vector<glm::vec3> computeGradient(const Volume& volume, std::size_t step) {
    const Dims3& d = volume.dims();
    const std::size_t nx = d[0], ny = d[1], nz = d[2];
    std::vector<float> values(static_cast<std::size_t>(volume.voxelCount()));
    visitScalarType(volume.scalarType(), [&]<class T>(T) {
        const auto src = volume.values<T>(step);
        for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(src[i]);
    });
    const ValueRange range = volume.valueRange(step);
    const float scale = range.valid() && range.max > range.min ? static_cast<float>(1.0 / (range.max - range.min)) : 1.0f;

    std::vector<glm::vec3> out(values.size(), glm::vec3(0.0f));
    const std::size_t strides[3] = {1, nx, nx * ny};
    const std::size_t sizes[3] = {nx, ny, nz};
    const auto slab = [&](std::size_t zBegin, std::size_t zEnd) {
        for (std::size_t z = zBegin; z < zEnd; ++z) {
            for (std::size_t y = 0; y < ny; ++y) {
                for (std::size_t x = 0; x < nx; ++x) {
                    const std::size_t i = x + nx * (y + ny * z);
                    const float centre = values[i];
                    if (std::isnan(centre)) continue;
                    const std::size_t coord[3] = {x, y, z};
                    glm::vec3 g(0.0f);
                    for (int a = 0; a < 3; ++a) {
                        const bool hasLow = coord[a] > 0 && !std::isnan(values[i - strides[a]]);
                        const bool hasHigh = coord[a] + 1 < sizes[a] && !std::isnan(values[i + strides[a]]);
                        const float low = hasLow ? values[i - strides[a]] : centre;
                        const float high = hasHigh ? values[i + strides[a]] : centre;
                        const float span = static_cast<float>((hasLow ? 1 : 0) + (hasHigh ? 1 : 0));
                        g[a] = span > 0.0f ? (high - low) / span * scale : 0.0f;
                    }
                    out[i] = g;
                }
            }
        }
    };
    const std::size_t threads = std::max<std::size_t>(1, std::min<std::size_t>(std::thread::hardware_concurrency(), nz));
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(slab, nz * t / threads, nz * (t + 1) / threads);
    for (auto& th : pool) th.join();
    return out;
}

}  // namespace bauvox::render
