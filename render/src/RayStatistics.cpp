#include "bauvox/render/RayStatistics.hpp"

#include <cassert>

#include "bauvox/render/RayMath.hpp"

namespace bauvox::render {

std::uint64_t countRaySamples(const FrameSetup& frame, const std::vector<float>& distances) {
    assert(distances.size() == static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height));
    std::uint64_t total = 0;
    for (int row = 0; row < frame.height; ++row) {
        const float fragY = static_cast<float>(frame.height - 1 - row) + 0.5f;
        for (int x = 0; x < frame.width; ++x) {
            const glm::vec3 d = frame.rays.direction(static_cast<float>(x) + 0.5f, fragY);
            const float tEnd = distances[static_cast<std::size_t>(row) * static_cast<std::size_t>(frame.width) + static_cast<std::size_t>(x)];
            for (const LayerSetup& layer : frame.layers) {
                if (!layer.drawn) continue;
                float t0 = 0, t1 = 0;
                glm::vec3 o, di;
                if (layerSegment(layer, frame.rays.eye, d, tEnd, t0, t1, o, di)) {
                    total += static_cast<std::uint64_t>(std::min(sampleCount(t1 - t0, frame.stepSize), kMaxSamplesPerRay));
                }
            }
        }
    }
    return total;
}

}  // namespace bauvox::render
