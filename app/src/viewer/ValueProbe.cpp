#include "viewer/ValueProbe.hpp"

#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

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
        if (!render::isRenderModeSupported(layer.mode) || templates.size() == static_cast<std::size_t>(render::kMaxLayers)) {
            continue;
        }
        VolumeLayer shown = layer;
        shown.visible = true;
        probeData.scene.volumes.push_back(std::move(shown));
        probeData.volumes.push_back(data.volumes[i]);
        LayerValue t;
        t.sceneIndex = i < sceneIndices.size() ? sceneIndices[i] : i;
        t.name = layer.name;
        t.mode = layer.mode;
        t.visible = layer.visible;
        t.unit = data.volumes[i]->unit();
        templates.push_back(std::move(t));
    }
    render::FrameSetup frame = render::prepareFrame(probeData, width, height);
    Key key;
    for (const render::LayerSetup& l : frame.layers) key.volumes.emplace_back(l.volume.get(), l.timeStep);
    key.mesh = frame.mesh.get();
    key.partVisible = frame.partVisible;
    if (prepared_ && key == key_) {
        // Same voxels and triangles: only the view and the parameters changed.
        prepared_->frame = std::move(frame);
    } else {
        prepared_ = render::ReferenceRenderer::prepare(frame);
        key_ = std::move(key);
    }
    templates_ = std::move(templates);
}

ValueProbe::Result ValueProbe::probe(float fragX, float fragY) const {
    Result result;
    const render::ReferenceRenderer::Prepared& p = *prepared_;
    const glm::vec3 d = p.frame.rays.direction(fragX, fragY);
    const auto mesh = render::ReferenceRenderer::traceMesh(p, d);
    if (mesh.hit) result.meshPoint = glm::dvec3(p.frame.rays.eye + mesh.distance * d);
    for (std::size_t i = 0; i < p.frame.layers.size() && i < templates_.size(); ++i) {
        LayerValue v = templates_[i];
        const auto layer = render::ReferenceRenderer::integrateLayer(p, i, d, mesh.distance);
        v.hit = layer.contributes;
        v.value = layer.value;
        result.layers.push_back(std::move(v));
    }
    return result;
}

std::string ValueProbe::formatValue(double value, const std::string& unit) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g", value);
    return unit.empty() ? std::string(text) : std::string(text) + " " + unit;
}

}  // namespace bauvox::app
