#pragma once

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "bauvox/render/FrameSetup.hpp"

// Small pieces of ray-casting math written once for the CPU reference renderer; the GLSL in
// shaders/raycast/ mirrors them line by line. Change both together.

namespace bauvox::render {

/// Replaces direction components too close to zero so the slab test never divides by zero.
inline glm::vec3 safeDirection(const glm::vec3& d) noexcept {
    constexpr float eps = 1e-12f;
    return {std::abs(d.x) < eps ? eps : d.x, std::abs(d.y) < eps ? eps : d.y, std::abs(d.z) < eps ? eps : d.z};
}

/// Ray o + t d against the box [lo, hi]: the entry and exit parameters (t0 <= t1 when hit).
inline void intersectBox(const glm::vec3& o, const glm::vec3& d, const glm::vec3& lo, const glm::vec3& hi,
                         float& t0, float& t1) noexcept {
    const glm::vec3 inv = 1.0f / safeDirection(d);
    const glm::vec3 a = (lo - o) * inv;
    const glm::vec3 b = (hi - o) * inv;
    const glm::vec3 tmin = glm::min(a, b);
    const glm::vec3 tmax = glm::max(a, b);
    t0 = std::max(std::max(tmin.x, tmin.y), tmin.z);
    t1 = std::min(std::min(tmax.x, tmax.y), tmax.z);
}

/// The part [t0, t1] of the unit ray eye + t d that lies in @p layer's box and subset box,
/// clamped to [0, tEnd]; false when empty. (shaders/raycast/layers.glsl: layerSegment.)
/// @p originIndex / @p directionIndex receive the ray in the layer's index space.
inline bool layerSegment(const LayerSetup& layer, const glm::vec3& eye, const glm::vec3& d, float tEnd, float& t0,
                         float& t1, glm::vec3& originIndex, glm::vec3& directionIndex) noexcept {
    originIndex = glm::vec3(layer.buildingToIndex * glm::vec4(eye, 1.0f));
    directionIndex = glm::mat3(layer.buildingToIndex) * d;
    float a = 0.0f, b = 0.0f;
    intersectBox(originIndex, directionIndex, glm::vec3(0.0f), layer.dims - 1.0f, a, b);
    t0 = std::max(a, 0.0f);
    t1 = std::min(b, tEnd);
    if (layer.hasSubset) {
        intersectBox(glm::vec3(layer.buildingToLocal * glm::vec4(eye, 1.0f)), glm::mat3(layer.buildingToLocal) * d,
                     layer.subsetMin, layer.subsetMax, a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
    }
    return t1 > t0;
}

/// Number of samples covering a segment of @p length with step @p step: samples sit at the middle
/// of each step, the last one in the middle of the remainder (see sampleLayout()).
inline int sampleCount(float length, float step) noexcept {
    return std::max(1, static_cast<int>(std::ceil(length / step)));
}

/// Transfer-function table lookup with linear interpolation between entries, as GL's linear
/// filtering of the table texture does. @p x is the normalised value (clamped to [0, 1]).
template <class Table> glm::vec4 lookupTransfer(const Table& table, float x) noexcept {
    const int n = static_cast<int>(table.size());
    const float f = (x == x ? std::clamp(x, 0.0f, 1.0f) : 0.0f) * static_cast<float>(n - 1);
    const int i = std::min(static_cast<int>(f), n - 2);
    const float w = f - static_cast<float>(i);
    return table[static_cast<std::size_t>(i)] * (1.0f - w) + table[static_cast<std::size_t>(i + 1)] * w;
}

}  // namespace bauvox::render
