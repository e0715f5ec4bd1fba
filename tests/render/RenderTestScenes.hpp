#pragma once

// Small closed-form scenes shared by the CPU reference tests and the GL tests.

#include <memory>

#include "TestSupport.hpp"
#include "bauvox/core/DerivedLayers.hpp"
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

/// One translucent pane of a scene: a single quad across the view at x (one surface, so one hit).
struct Pane {
    float x;
    glm::vec4 colour;
};

/// Panes (IfcWindow parts "pane 0", "pane 1", ...), 4 m square, in one mesh.
inline std::shared_ptr<const Mesh> panesAt(const std::vector<Pane>& panes) {
    MeshBuilder b;
    for (std::size_t i = 0; i < panes.size(); ++i) {
        const float x = panes[i].x;
        b.beginPart("pane " + std::to_string(i), panes[i].colour, "IfcWindow");
        b.addQuad({x, -2.0f, -2.0f}, {x, 2.0f, -2.0f}, {x, 2.0f, 2.0f}, {x, -2.0f, 2.0f});
    }
    return std::make_shared<const Mesh>(b.build());
}

}  // namespace bauvox::test

namespace bauvox::test {

/// A field f(p) sampled on 41^3 points, 0.05 m apart, over the box [-1, 1]^3 (building = local).
template <class F> std::shared_ptr<Volume> fieldVolume(F&& f, const std::string& name = "field") {
    auto v = constantVolume({41, 41, 41}, 0.0f, 0.05, glm::dvec3(-1.0));
    auto values = v->mutableValues<float>();
    for (std::uint64_t z = 0; z < 41; ++z)
        for (std::uint64_t y = 0; y < 41; ++y)
            for (std::uint64_t x = 0; x < 41; ++x) {
                const glm::dvec3 p = glm::dvec3(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)) * 0.05 - 1.0;
                values[v->linearIndex(x, y, z)] = static_cast<float>(f(p));
            }
    v->setName(name);
    return v;
}

/// One volume whose time steps are @p steps (same grid, spacing and origin as the first), at
/// @p times (empty: the steps' indices).
inline std::shared_ptr<Volume> timeSeries(const std::vector<std::shared_ptr<const Volume>>& steps, std::vector<double> times = {}) {
    const Volume& first = *steps.front();
    auto v = std::make_shared<Volume>(first.dims(), first.scalarType(), steps.size());
    v->setSpacing(first.spacing());
    v->setOrigin(first.origin());
    v->setName(first.name());
    for (std::size_t s = 0; s < steps.size(); ++s) std::copy(steps[s]->bytes(0).begin(), steps[s]->bytes(0).end(), v->mutableBytes(s).begin());
    if (!times.empty()) v->setTimes(std::move(times));
    return v;
}

/// 0.8 - |p|: positive inside the sphere of radius 0.8 about the origin.
inline std::shared_ptr<Volume> sphereVolume(double radius = 0.8) {
    return fieldVolume([radius](const glm::dvec3& p) { return radius - glm::length(p); }, "sphere");
}

/// A layer in a lit surface mode with the given threshold and a plain white material.
inline VolumeLayer surfaceLayer(const std::string& name, RenderMode mode, double threshold, double opacity = 1.0) {
    VolumeLayer layer = probeLayer(name, mode, -1.0, 1.0);
    layer.surface.threshold = threshold;
    layer.surface.material = Material{{1.0, 1.0, 1.0}, opacity, 0.3, 0.7, 0.0, 32.0};
    return layer;
}

/// The modes GL must match the reference tightly in: along-ray modes and cross-sections (no
/// threshold crossing that filtering precision can move by a sample).
inline bool comparedTightly(RenderMode mode) {
    return traits(mode).unbounded == UnboundedKernel::AlongRay || mode == RenderMode::CrossSection;
}

/// The layer the every-mode comparisons draw (GlModesTest's time blend, GlDerivedLayersTest): a lit
/// surface layer in @p mode over values [-0.8, 0.8], surface at 0 (opacity 0.5), opaque surface at
/// 0.2, a cut at local y = 0.1, cloud reference step 0.05 m, a mostly clear TF; in the modes compared
/// tightly fully opaque, so every value shows.
inline VolumeLayer everyModeLayer(const std::string& name, RenderMode mode) {
    VolumeLayer layer = surfaceLayer(name, mode, 0.0, 0.5);
    layer.valueRange = std::array<double, 2>{-0.8, 0.8};
    layer.transferFunction.setOpacityKnots({{0.0, 0.0}, {0.5, 0.05}, {1.0, 0.6}});
    layer.cuts[1] = CutPlane{true, 0.1};
    layer.opaqueSurface.threshold = 0.2;
    layer.cloud = CloudSettings{true, 0.05};
    if (comparedTightly(mode)) layer.transferFunction.setOpacityKnots({{0.0, 1.0}, {1.0, 1.0}});
    return layer;
}

/// The ray parameter where eye + t d enters the sphere |p| = r about the origin (or -1).
inline double raySphere(const glm::dvec3& eye, const glm::dvec3& d, double r) {
    const double b = glm::dot(eye, d);
    const double c = glm::dot(eye, eye) - r * r;
    const double disc = b * b - c;
    return disc < 0.0 ? -1.0 : -b - std::sqrt(disc);
}

/// Layer "b"'s grid for the derived-layer tests: 25^3 samples 0.07 m apart over the local box
/// [-0.84, 0.84]^3, placed 0.1 m along x and 0.05 m along y in the building, so its samples lie
/// between those of fieldVolume's grid; the field is @p f of the building position.
template <class F> std::shared_ptr<Volume> shiftedFieldVolume(F&& f) {
    auto v = constantVolume({25, 25, 25}, 0.0f, 0.07, glm::dvec3(-0.84));
    glm::dmat4 placement(1.0);
    placement[3] = glm::dvec4(0.1, 0.05, 0.0, 1.0);
    v->setLocalToBuilding(placement);
    auto values = v->mutableValues<float>();
    for (std::uint64_t z = 0; z < 25; ++z)
        for (std::uint64_t y = 0; y < 25; ++y)
            for (std::uint64_t x = 0; x < 25; ++x) {
                const glm::dvec3 p = v->indexToBuilding() * glm::dvec4(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z), 1.0);
                values[v->linearIndex(x, y, z)] = static_cast<float>(f(p));
            }
    v->setName("b");
    return v;
}

/// A scene of two hidden file layers "a" (@p a on fieldVolume's grid) and "b" (shiftedFieldVolume of
/// @p b) and the visible derived layer @p derived (its expression reads them), evaluated as the
/// scene loader does; camera at @p eye looking at @p target.
inline SceneData derivedScene(VolumeLayer derived, std::shared_ptr<const Volume> a, std::shared_ptr<const Volume> b,
                              const glm::dvec3& eye, const glm::dvec3& target, int size = 64,
                              std::shared_ptr<const Mesh> mesh = nullptr) {
    VolumeLayer layerA = probeLayer("a", RenderMode::Maximum, 0.0, 1.0);
    VolumeLayer layerB = probeLayer("b", RenderMode::Maximum, 0.0, 1.0);
    layerA.visible = layerB.visible = false;
    derived.file.clear();
    SceneData data = makeScene({derived, layerA, layerB}, {nullptr, std::move(a), std::move(b)}, std::move(mesh), eye, target, 0.01, size);
    evaluateDerivedLayers(data);
    return data;
}

}  // namespace bauvox::test
