#include "bauvox/render/FrameSetup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "bauvox/core/Error.hpp"

namespace bauvox::render {

glm::vec3 PixelRays::direction(float fragX, float fragY) const noexcept {
    const float nx = fragX / static_cast<float>(width) * 2.0f - 1.0f;
    const float ny = fragY / static_cast<float>(height) * 2.0f - 1.0f;
    return glm::normalize(forward + (nx * tanHalfFovY * aspect) * right + (ny * tanHalfFovY) * up);
}

bool isRenderModeSupported(RenderMode mode) noexcept {
    switch (mode) {
        case RenderMode::Accumulation:
        case RenderMode::Maximum:
        case RenderMode::Minimum:
        case RenderMode::Average: return true;
        default: return false;
    }
}

namespace {

Box3 sceneBounds(const SceneData& data) {
    Box3 box;
    if (data.mesh) box.extend(data.mesh->bounds());
    for (std::size_t i = 0; i < data.volumes.size(); ++i) {
        const Volume& v = *data.volumes[i];
        Box3 b = v.localBounds().transformed(data.scene.volumes[i].transform * v.localToBuilding());
        box.extend(b);
    }
    return box;
}

}  // namespace

FrameSetup prepareFrame(const SceneData& data, int width, int height) {
    const Scene& scene = data.scene;
    FrameSetup frame;
    frame.width = width > 0 ? width : scene.render.width;
    frame.height = height > 0 ? height : scene.render.height;
    frame.camera = scene.camera ? *scene.camera : Camera::framing(sceneBounds(data), glm::dvec3(1.0, 1.2, -0.8));
    frame.background = glm::vec3(scene.render.background);
    frame.mesh = data.mesh;
    if (data.mesh) {
        for (const MeshPart& part : data.mesh->parts) {
            bool visible = part.visible;
            if (scene.model) {
                for (const std::string& pattern : scene.model->hiddenParts) visible = visible && !partMatches(part, pattern);
            }
            frame.partVisible.push_back(visible ? 1 : 0);
        }
    }

    const double aspect = static_cast<double>(frame.width) / static_cast<double>(frame.height);
    frame.viewProjection = glm::mat4(frame.camera.projectionMatrix(aspect) * frame.camera.viewMatrix());
    const glm::dvec3 forward = glm::normalize(frame.camera.target - frame.camera.position);
    const glm::dvec3 right = glm::normalize(glm::cross(forward, frame.camera.up));
    const glm::dvec3 up = glm::cross(right, forward);
    frame.rays.eye = glm::vec3(frame.camera.position);
    frame.rays.forward = glm::vec3(forward);
    frame.rays.right = glm::vec3(right);
    frame.rays.up = glm::vec3(up);
    frame.rays.tanHalfFovY = static_cast<float>(std::tan(0.5 * glm::radians(frame.camera.fovYDegrees)));
    frame.rays.aspect = static_cast<float>(aspect);
    frame.rays.width = frame.width;
    frame.rays.height = frame.height;

    frame.lighting.towardsLight = glm::vec3(glm::normalize(scene.light.direction));
    frame.lighting.ambient = static_cast<float>(scene.light.ambient);
    frame.lighting.diffuse = static_cast<float>(scene.light.diffuse);
    frame.lighting.headlight = scene.light.headlight;

    double smallestSpacing = std::numeric_limits<double>::infinity();
    double largestDiagonal = 0.0;
    for (std::size_t i = 0; i < scene.volumes.size() && i < data.volumes.size(); ++i) {
        const VolumeLayer& layer = scene.volumes[i];
        if (!layer.visible) continue;
        if (!isRenderModeSupported(layer.mode)) {
            throw Error("layer \"" + layer.name + "\": mode \"" + std::string(renderModeName(layer.mode)) +
                        "\" is not implemented in this build (available: accumulation, maximum, minimum, average)");
        }
        if (static_cast<int>(frame.layers.size()) == kMaxLayers) {
            throw Error("more than " + std::to_string(kMaxLayers) + " visible volume layers");
        }
        const Volume& volume = *data.volumes[i];
        const glm::dmat4 indexToBuilding = layer.transform * volume.indexToBuilding();
        LayerSetup setup;
        setup.name = layer.name;
        setup.volume = data.volumes[i];
        setup.timeStep = layer.timeStep;
        setup.mode = layer.mode;
        setup.buildingToIndex = glm::mat4(glm::inverse(indexToBuilding));
        setup.dims = glm::vec3(static_cast<float>(volume.dims()[0]), static_cast<float>(volume.dims()[1]),
                               static_cast<float>(volume.dims()[2]));
        double lo = 0.0, hi = 1.0;
        if (layer.valueRange) {
            lo = (*layer.valueRange)[0];
            hi = (*layer.valueRange)[1];
        } else if (const ValueRange r = volume.valueRange(layer.timeStep); r.valid()) {
            lo = r.min;
            hi = r.max > r.min ? r.max : r.min + 1.0;
        }
        setup.rangeMin = static_cast<float>(lo);
        setup.rangeMax = static_cast<float>(hi);
        setup.accumulationScale = static_cast<float>(layer.accumulation.scale);
        setup.transferTable = layer.transferFunction.sampleTable(kTransferTableSize);

        for (int c = 0; c < 3; ++c) smallestSpacing = std::min(smallestSpacing, glm::length(glm::dvec3(indexToBuilding[c])));
        const glm::dvec3 diagonal = glm::dmat3(indexToBuilding) * glm::dvec3(setup.dims - 1.0f);
        largestDiagonal = std::max(largestDiagonal, glm::length(diagonal));
        frame.layers.push_back(std::move(setup));
    }

    double step = scene.render.stepSize > 0.0 ? scene.render.stepSize
                                              : (std::isfinite(smallestSpacing) ? 0.5 * smallestSpacing : 0.01);
    // Keep every ray segment below kMaxSamplesPerRay samples, so the shader's loop bound never truncates.
    step = std::max(step, largestDiagonal / (kMaxSamplesPerRay - 1));
    frame.stepSize = static_cast<float>(step);
    return frame;
}

}  // namespace bauvox::render
