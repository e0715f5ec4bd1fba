#include "viewer/ValueProbe.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "bauvox/render/RayMath.hpp"

namespace bauvox::app {

void ValueProbe::update(const SceneData& data, const std::vector<std::size_t>& sceneIndices, int width, int height) {
    // Probe every layer, shown or hidden: a copy of the data with the probe-able layers made visible.
    SceneData probeData;
    probeData.scene = data.scene;
    probeData.scene.volumes.clear();
    probeData.mesh = data.mesh;
    std::vector<LayerValue> templates;
    for (std::size_t i = 0; i < data.scene.volumes.size() && i < data.volumes.size(); ++i) {
        const VolumeLayer& layer = data.scene.volumes[i];
        if (templates.size() == static_cast<std::size_t>(render::kMaxLayers)) continue;
        VolumeLayer shown = layer;
        shown.visible = true;
        LayerValue t;
        switch (traits(layer.mode).probe) {
            case ProbeKind::ModeValue: t.kind = Kind::AlongRay; break;
            case ProbeKind::ValueAtHit:
            case ProbeKind::ValueAtHitElseCrossings: t.kind = Kind::AtHit; break;
            case ProbeKind::MaximumAlongRay:
                // The compositing modes have no single value per ray: probe them as maximum layers.
                shown.mode = RenderMode::Maximum;
                t.kind = Kind::MaximumAlongRay;
                break;
        }
        probeData.scene.volumes.push_back(std::move(shown));
        probeData.volumes.push_back(data.volumes[i]);
        const std::shared_ptr<const BrickedVolume> bricks = i < data.bricks.size() ? data.bricks[i] : nullptr;
        probeData.bricks.push_back(bricks);
        probeData.placements.push_back(i < data.placements.size() ? data.placements[i] : std::nullopt);
        t.sceneIndex = i < sceneIndices.size() ? sceneIndices[i] : i;
        t.name = layer.name;
        t.mode = layer.mode;
        t.visible = layer.visible;
        t.unit = data.volumes[i] ? data.volumes[i]->unit() : bricks->unit();
        templates.push_back(std::move(t));
    }
    render::FrameSetup frame = render::prepareFrame(probeData, width, height);
    // Values, hits, crossings and parts do not depend on the lighting: no gradient is computed for
    // the probe (seconds on the GUI thread for a large lit layer; the GPU has its own copy).
    for (render::LayerSetup& l : frame.layers) l.needsGradient = false;
    Key key;
    for (const render::LayerSetup& l : frame.layers) {
        const void* grid = l.volume ? static_cast<const void*>(l.volume.get()) : static_cast<const void*>(l.bricks.get());
        key.volumes.emplace_back(grid, l.timeStep, l.blended() ? l.blendStep : l.timeStep);
    }
    key.mesh = frame.mesh.get();
    key.partVisible = frame.partVisible;
    key.partXray = frame.partXray;
    if (prepared_ && key == key_) {
        // Same voxels and triangles: only the view and the parameters changed.
        prepared_->frame = std::move(frame);
    } else {
        prepared_ = render::ReferenceRenderer::prepare(frame);
        key_ = std::move(key);
    }
    templates_ = std::move(templates);
}

std::size_t ValueProbe::gradientBytes() const noexcept {
    if (!prepared_) return 0;
    std::size_t bytes = 0;
    for (const auto& g : prepared_->gradients) bytes += g.size() * sizeof(glm::vec3);
    for (const auto& g : prepared_->brickedGradients) bytes += static_cast<std::size_t>(g.bytes());
    return bytes;
}

ValueProbe::Result ValueProbe::probe(float fragX, float fragY) const {
    using render::ReferenceRenderer;
    Result result;
    const ReferenceRenderer::Prepared& p = *prepared_;
    const glm::vec3 d = p.frame.rays.direction(fragX, fragY);
    const std::size_t count = std::min(p.frame.layers.size(), templates_.size());
    // The ray ends where the view's ray ends: at the mesh or the nearest shown bounded layer.
    const auto mesh = ReferenceRenderer::traceMesh(p, d);
    float tEnd = mesh.distance;
    std::vector<ReferenceRenderer::BoundedHit> hits(count);
    for (std::size_t i = 0; i < count; ++i) {
        if (!isBounded(p.frame.layers[i].mode)) continue;
        hits[i] = ReferenceRenderer::boundedHit(p, i, d, mesh.distance);
        if (templates_[i].visible && hits[i].hit) tEnd = std::min(tEnd, hits[i].distance);
    }
    if (tEnd < render::kNoHit) result.surfacePoint = glm::dvec3(p.frame.rays.eye + tEnd * d);
    if (const auto picked = ReferenceRenderer::pickPart(p, d, mesh, tEnd); picked.hit) {
        result.part = picked.part;
        result.partPoint = glm::dvec3(p.frame.rays.eye + picked.distance * d);
        result.partTranslucent = picked.translucent;
    }
    for (std::size_t i = 0; i < count; ++i) {
        LayerValue v = templates_[i];
        const RenderMode mode = p.frame.layers[i].mode;
        const bool crossingsShortOfHit = traits(mode).probe == ProbeKind::ValueAtHitElseCrossings;
        if (crossingsShortOfHit && !(hits[i].hit && hits[i].distance <= tEnd + 1e-4f)) {
            // Short of its opaque surface: how many transparent surfaces the ray crosses.
            const auto layer = ReferenceRenderer::integrateLayer(p, i, d, tEnd);
            v.kind = Kind::Crossings;
            v.surfaces = layer.hits;
            v.hit = layer.hits > 0;
            v.value = p.frame.layers[i].surface.threshold;
        } else if (isBounded(mode)) {
            v.hit = hits[i].hit && hits[i].distance <= tEnd + 1e-4f;
            v.value = hits[i].value;
        } else {
            const auto layer = ReferenceRenderer::integrateLayer(p, i, d, tEnd);
            v.hit = layer.contributes;
            v.value = layer.value;
            v.surfaces = layer.hits;
        }
        if (isBounded(mode) && hits[i].hit) {
            v.layerPoint = glm::dvec3(p.frame.rays.eye + hits[i].distance * d);
        } else {
            // Entry into the box [0, dims - 1] in index space, where t is still the building distance.
            const render::LayerSetup& l = p.frame.layers[i];
            const glm::vec3 o = glm::vec3(l.buildingToIndex * glm::vec4(p.frame.rays.eye, 1.0f));
            const glm::vec3 di = glm::vec3(l.buildingToIndex * glm::vec4(d, 0.0f));
            float t0 = 0.0f, t1 = 0.0f;
            render::intersectBox(o, di, glm::vec3(0.0f), l.dims - 1.0f, t0, t1);
            t0 = std::max(t0, 0.0f);
            if (t0 <= t1 && t0 < tEnd) v.layerPoint = glm::dvec3(p.frame.rays.eye + t0 * d);
        }
        result.layers.push_back(std::move(v));
    }
    return result;
}

std::string ValueProbe::formatValue(double value, const std::string& unit) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g", value);
    return unit.empty() ? std::string(text) : std::string(text) + " " + unit;
}

std::string ValueProbe::describe(const LayerValue& v) {
    std::string text = v.name + " ";
    if (!v.hit) {
        text += "–";
    } else {
        switch (v.kind) {
            case Kind::AlongRay: text += formatValue(v.value, v.unit) + " (" + std::string(renderModeName(v.mode)) + ")"; break;
            case Kind::AtHit:
                text += formatValue(v.value, v.unit) + (traits(v.mode).uses(kSettingCuts) ? " on the cut" : " at the surface");
                break;
            case Kind::MaximumAlongRay: text += "max " + formatValue(v.value, v.unit) + " along the ray"; break;
            case Kind::Crossings:
                text += std::to_string(v.surfaces) + (v.surfaces == 1 ? " surface" : " surfaces") + " at " + formatValue(v.value, v.unit);
                break;
        }
    }
    if (!v.visible) text += " [hidden]";
    return text;
}

}  // namespace bauvox::app
