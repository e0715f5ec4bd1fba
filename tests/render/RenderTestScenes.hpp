#pragma once

// Small closed-form scenes shared by the CPU reference tests and the GL tests.

#include <memory>

#include "TestSupport.hpp"
#include "bauvox/core/MeshBuilder.hpp"
#include "bauvox/core/Scene.hpp"

namespace bauvox::test {

/// A 2 m cube of constant value 0.5 centred on the origin (21^3 samples, 0.1 m apart), seen
/// along +x from 5 m away: the central ray crosses exactly 2 m of it.
inline SceneData slabScene(RenderMode mode, double rangeMax, double step) {
    auto volume = constantVolume({21, 21, 21}, 0.5f, 0.1, glm::dvec3(-1.0));
    return makeScene({probeLayer("slab", mode, 0.0, rangeMax)}, {volume}, nullptr, {-5, 0, 0}, {0, 0, 0}, step);
}

/// The same cube with a 7.0 plateau in its middle (indices 8..12 on every axis) and 1.0 elsewhere.
inline std::shared_ptr<Volume> plateauVolume() {
    auto v = constantVolume({21, 21, 21}, 1.0f, 0.1, glm::dvec3(-1.0));
    for (std::uint64_t z = 8; z <= 12; ++z)
        for (std::uint64_t y = 8; y <= 12; ++y)
            for (std::uint64_t x = 8; x <= 12; ++x) v->mutableValues<float>()[v->linearIndex(x, y, z)] = 7.0f;
    return v;
}

/// A wall (a thin box across the view) at x = @p x, 4 m square, mid grey.
inline std::shared_ptr<const Mesh> wallAt(float x) {
    MeshBuilder b;
    b.beginPart("wall", {0.5f, 0.5f, 0.5f, 1.0f}, "IfcWall");
    b.addBox({x - 0.01f, -2.0f, -2.0f}, {x + 0.01f, 2.0f, 2.0f});
    return std::make_shared<const Mesh>(b.build());
}

}  // namespace bauvox::test
