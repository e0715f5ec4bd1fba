#include "bauvox/render/FrameSetup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/LayerResolution.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/TimeLine.hpp"

namespace bauvox::render {

glm::vec3 PixelRays::direction(float fragX, float fragY) const noexcept {
    const float nx = fragX / static_cast<float>(width) * 2.0f - 1.0f;
    const float ny = fragY / static_cast<float>(height) * 2.0f - 1.0f;
    return glm::normalize(forward + (nx * tanHalfFovY * aspect) * right + (ny * tanHalfFovY) * up);
}

namespace {

/// The modes that draw surfaces contours lie on: cut planes and threshold surfaces (bounded or transparent).
bool showsContours(RenderMode mode) noexcept {
    const RenderModeTraits& t = traits(mode);
    return t.bounded != BoundedKernel::None || t.unbounded == UnboundedKernel::TransparentSurfaces;
}

Box3 sceneBounds(const SceneData& data) {
    Box3 box;
    if (data.mesh) box.extend(data.mesh->bounds());
    for (std::size_t i = 0; i < data.volumes.size() && i < data.scene.volumes.size(); ++i) {
        const BrickedVolume* bricks = layerBricks(data, i);
        if (!data.volumes[i] && !bricks) continue;  // prepareFrame reports it if the frame needs it
        const Box3 local = bricks ? bricks->localBounds() : data.volumes[i]->localBounds();
        box.extend(local.transformed(resolveLayer(data, i).localToBuilding));
    }
    return box;
}

SurfaceSetup surfaceSetup(const SurfaceSettings& s, double threshold) {
    SurfaceSetup out;
    out.threshold = static_cast<float>(threshold);
    out.colour = glm::vec3(s.material.colour);
    out.opacity = static_cast<float>(s.material.opacity);
    out.terms = glm::vec4(static_cast<float>(s.material.ambient), static_cast<float>(s.material.diffuse),
                          static_cast<float>(s.material.specular), static_cast<float>(s.material.shininess));
    return out;
}

ClipSetup clipSetup(const Clipping& clipping) {
    if (clipping.planes.size() > static_cast<std::size_t>(kMaxClipPlanes)) {
        throw Error("more than " + std::to_string(kMaxClipPlanes) + " clip planes");
    }
    ClipSetup out;
    for (const ClipPlane& p : clipping.planes) {
        // Disabled planes keep their slot (so layer masks index planes by position) but remove nothing.
        const glm::dvec3 n = glm::normalize(p.normal);
        out.planes.push_back(p.enabled ? glm::vec4(glm::vec3(n), static_cast<float>(-glm::dot(n, p.point)))
                                       : glm::vec4(0.0f, 0.0f, 0.0f, -1.0f));
        out.planeClipsModel.push_back(p.enabled && p.clipsModel ? 1 : 0);
    }
    if (clipping.box && clipping.box->enabled) {
        out.boxEnabled = true;
        out.boxMin = glm::vec3(clipping.box->min);
        out.boxMax = glm::vec3(clipping.box->max);
        out.boxRemovesInside = clipping.box->removeInside;
        out.boxClipsModel = clipping.box->clipsModel;
    }
    return out;
}

}  // namespace

FrameSetup prepareFrame(const SceneData& data, int width, int height) {
    const Scene& scene = data.scene;
    FrameSetup frame;
    frame.width = width > 0 ? width : scene.render.width;
    frame.height = height > 0 ? height : scene.render.height;
    frame.camera = scene.camera ? *scene.camera : Camera::framing(sceneBounds(data), glm::dvec3(1.0, 1.2, -0.8));
    frame.background = glm::vec3(scene.render.background);
    frame.compositing = scene.render.compositing;
    frame.mesh = data.mesh;
    if (data.mesh) {
        for (const MeshPart& part : data.mesh->parts) {
            const bool visible = part.visible && !(scene.model && partMatchesAny(part, scene.model->hiddenParts));
            frame.partVisible.push_back(visible ? 1 : 0);
            const bool xray = scene.model && partMatchesAny(part, scene.model->xrayParts);
            frame.partXray.push_back(xray ? 1 : 0);
        }
    }
    if (scene.model) {
        const Material& m = scene.model->material;
        frame.meshMaterial.terms = glm::vec4(static_cast<float>(m.ambient), static_cast<float>(m.diffuse),
                                             static_cast<float>(m.specular), static_cast<float>(m.shininess));
        frame.meshMaterial.overrideColour = scene.model->overrideColour;
        frame.meshMaterial.colour = glm::vec3(m.colour);
    }
    frame.clipping = clipSetup(scene.clipping);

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

    // Which scene layers the frame needs: the visible ones, then the invisible ones that a visible
    // layer's condition samples.
    const std::size_t count = std::min(scene.volumes.size(), data.volumes.size());
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < count; ++i) {
        if (scene.volumes[i].visible) order.push_back(i);
    }
    const std::size_t drawnCount = order.size();
    const auto sceneIndexOf = [&](const std::string& name) -> std::size_t {
        for (std::size_t i = 0; i < count; ++i) {
            if (scene.volumes[i].name == name) return i;
        }
        throw Error("a condition or expression names unknown layer \"" + name + "\"");
    };
    // The layer a drawn layer's contours follow (contourSource; itself by default) is sampled as a condition's source is.
    const auto contourSource = [&](std::size_t i) -> std::optional<std::size_t> {
        const VolumeLayer& layer = scene.volumes[i];
        if (!layer.contours || !showsContours(layer.mode)) return std::nullopt;
        return layer.contours->layer.empty() ? i : sceneIndexOf(layer.contours->layer);
    };
    for (std::size_t k = 0; k < drawnCount; ++k) {
        for (const LayerCondition& c : scene.volumes[order[k]].conditions) {
            const std::size_t source = sceneIndexOf(c.layer);
            if (std::find(order.begin(), order.end(), source) == order.end()) order.push_back(source);
        }
        if (const auto source = contourSource(order[k]); source && std::find(order.begin(), order.end(), *source) == order.end()) {
            order.push_back(*source);
        }
    }
    // The operands of derived layers (also of derived condition sources and derived operands).
    std::vector<std::shared_ptr<const Expression>> expressions(count);
    for (std::size_t k = 0; k < order.size(); ++k) {
        const VolumeLayer& layer = scene.volumes[order[k]];
        if (!layer.derived()) continue;
        auto expression = std::make_shared<const Expression>(parseExpression(layer.expression));
        for (const std::string& name : expression->layers) {
            const std::size_t source = sceneIndexOf(name);
            if (std::find(order.begin(), order.end(), source) == order.end()) order.push_back(source);
        }
        expressions[order[k]] = std::move(expression);
    }
    if (order.size() > static_cast<std::size_t>(kMaxLayers)) {
        throw Error("a frame can show at most " + std::to_string(kMaxLayers) + " volume layers (visible ones plus the layers their conditions, contours and derived layers sample), this scene needs " + std::to_string(order.size()));
    }

    double smallestSpacing = std::numeric_limits<double>::infinity();
    double largestDiagonal = 0.0;
    std::vector<TimeSample> times;  // per frame layer: its step(s), as resolved
    std::size_t conditionCount = 0;
    for (std::size_t k = 0; k < order.size(); ++k) {
        const VolumeLayer& layer = scene.volumes[order[k]];
        // A layer kept only as bricks is drawn from them (its volume is null); every other from its volume.
        const BrickedVolume* bricks = layerBricks(data, order[k]);
        if (!data.volumes[order[k]] && !bricks) {
            throw Error("layer \"" + layer.name + "\" has no volume" + (layer.derived() ? " (a derived layer is evaluated by evaluateDerivedLayers)" : ""));
        }
        const ResolvedLayer resolved = resolveLayer(data, order[k]);
        const Dims3 gridDims = bricks ? bricks->dims() : data.volumes[order[k]]->dims();
        const glm::dmat4 indexToBuilding = resolved.localToBuilding * (bricks ? bricks->indexToLocal() : data.volumes[order[k]]->indexToLocal());
        const glm::dmat4 buildingToIndex = glm::inverse(indexToBuilding);
        LayerSetup setup;
        setup.name = layer.name;
        setup.volume = data.volumes[order[k]];
        if (bricks) setup.bricks = data.bricks[order[k]];
        setup.timeStep = resolved.timeStep;
        setup.blendStep = resolved.blendStep;
        setup.timeBlend = static_cast<float>(resolved.timeBlend);
        setup.gradientStep = resolved.timeBlend > 0.5 ? resolved.blendStep : resolved.timeStep;
        setup.mode = layer.mode;
        setup.drawn = k < drawnCount;
        setup.buildingToIndex = glm::mat4(buildingToIndex);
        setup.buildingToLocal = glm::mat4(glm::inverse(resolved.localToBuilding));
        setup.normalMatrix = glm::mat3(glm::transpose(glm::dmat3(buildingToIndex)));
        setup.dims = glm::vec3(static_cast<float>(gridDims[0]), static_cast<float>(gridDims[1]), static_cast<float>(gridDims[2]));
        setup.rangeMin = static_cast<float>(resolved.valueRange[0]);
        setup.rangeMax = static_cast<float>(resolved.valueRange[1]);
        setup.accumulationScale = static_cast<float>(resolved.accumulationScale);
        setup.transferTable = layer.transferFunction.sampleTable(kTransferTableSize);
        setup.surface = surfaceSetup(layer.surface, resolved.surfaceThreshold);
        setup.opaqueSurface = surfaceSetup(layer.opaqueSurface, resolved.opaqueSurfaceThreshold);
        setup.maxHits = layer.maxHits;
        setup.cutEnabled = resolved.cutEnabled;
        setup.cutPosition = glm::vec3(resolved.cutPosition);
        if (layer.subset) {
            setup.hasSubset = true;
            setup.subsetMin = glm::vec3(layer.subset->min);
            setup.subsetMax = glm::vec3(layer.subset->max);
        }
        double layerSpacing = std::numeric_limits<double>::infinity();
        for (int c = 0; c < 3; ++c) layerSpacing = std::min(layerSpacing, glm::length(glm::dvec3(indexToBuilding[c])));
        setup.cloudLighting = layer.cloud.lighting;
        setup.rgbaOperator = layer.rgbaOperator;
        setup.cloudReferenceStep = static_cast<float>(layer.cloud.referenceStep > 0.0 ? layer.cloud.referenceStep : layerSpacing);
        setup.needsGradient = setup.drawn && layerNeedsGradient(layer);
        setup.indexToBuilding = glm::mat4(indexToBuilding);
        if (layer.derived()) {
            setup.expression = expressions[order[k]];
            for (const std::string& name : setup.expression->layers) {
                const std::size_t source = sceneIndexOf(name);
                // The expression's grid and its earlier steps need the operand's dense volume (the
                // scene loader says so with the JSON path; a scene built in code hears it here).
                if (layerBricks(data, source)) {
                    throw Error("derived layer " + quoteForMessage(layer.name) + " reads layer " + quoteForMessage(name) +
                                ", which is kept only as bricks (a sparse grid): derived layers read dense layers only");
                }
                setup.operands.push_back(static_cast<int>(std::find(order.begin(), order.end(), source) - order.begin()));
            }
            // Derivatives sample an operand's own grid (raycast/layers.glsl, operandGradient), which a
            // derived layer has not; parseScene refuses this, a scene built in code gets it here.
            for (const ExpressionNode& n : setup.expression->nodes) {
                if (n.op != ExpressionOp::Layer && readsLayer(n.op) && scene.volumes[sceneIndexOf(setup.expression->layers[n.layer])].derived()) {
                    throw Error("derived layer \"" + layer.name + "\": " + std::string(functionName(n.op)) +
                                " takes a layer read from a file, not derived layer \"" + setup.expression->layers[n.layer] + "\"");
                }
            }
        }
        if (setup.drawn) {
            for (const LayerCondition& c : layer.conditions) {
                const std::size_t source = sceneIndexOf(c.layer);
                const auto position = std::find(order.begin(), order.end(), source) - order.begin();
                setup.conditions.push_back({static_cast<int>(position), static_cast<float>(c.min), static_cast<float>(c.max), c.passOutside});
            }
            conditionCount += setup.conditions.size();
            for (std::size_t p = 0; p < scene.clipping.planes.size(); ++p) {
                if (scene.clipping.planes[p].enabled && clipAppliesToLayer(scene.clipping.planes[p].layers, layer.name)) {
                    setup.clipMask |= 1u << p;
                }
            }
            if (frame.clipping.boxEnabled && clipAppliesToLayer(scene.clipping.box->layers, layer.name)) {
                setup.clipMask |= ClipSetup::kBoxBit;
            }
            smallestSpacing = std::min(smallestSpacing, layerSpacing);
            const glm::dvec3 diagonal = glm::dmat3(indexToBuilding) * glm::dvec3(setup.dims - 1.0f);
            largestDiagonal = std::max(largestDiagonal, glm::length(diagonal));
        }
        frame.layers.push_back(std::move(setup));
        times.push_back(TimeSample{resolved.timeStep, resolved.blendStep, resolved.timeBlend});
    }
    for (std::size_t k = 0; k < drawnCount; ++k) {
        const auto source = contourSource(order[k]);
        if (!source) continue;
        const ContourSettings& c = *scene.volumes[order[k]].contours;
        ContourSetup& contours = frame.layers[k].contours;
        contours.source = static_cast<int>(std::find(order.begin(), order.end(), *source) - order.begin());
        contours.base = static_cast<float>(c.base);
        contours.step = static_cast<float>(c.step);
        contours.widthPx = static_cast<float>(c.widthPx);
        const glm::mat4& toBuilding = frame.layers[static_cast<std::size_t>(contours.source)].indexToBuilding;
        contours.spacing = std::min({glm::length(glm::vec3(toBuilding[0])), glm::length(glm::vec3(toBuilding[1])), glm::length(glm::vec3(toBuilding[2]))});
        contours.colour = glm::vec4(c.colour);
    }
    // Operands at an earlier step (prev, rate): a hidden copy of the operand's layer at that step,
    // with its own texture, shared by every node that reads the same operand as far back.
    const std::size_t sceneLayerCount = frame.layers.size();
    for (std::size_t k = 0; k < sceneLayerCount; ++k) {
        if (!frame.layers[k].derived()) continue;
        const std::shared_ptr<const Expression> expression = frame.layers[k].expression;
        for (const ExpressionNode& n : expression->nodes) {
            if (!readsEarlierStep(n.op) || frame.layers[k].earlierOperand(n.layer, stepsBack(n)) >= 0) continue;
            const int operand = frame.layers[k].operands[n.layer];
            int copy = -1;
            for (std::size_t j = sceneLayerCount; j < frame.layers.size(); ++j) {
                if (frame.layers[j].earlierOf == operand && frame.layers[j].stepsEarlier == stepsBack(n)) copy = static_cast<int>(j);
            }
            if (copy < 0) {
                LayerSetup earlier = frame.layers[static_cast<std::size_t>(operand)];
                const auto then = earlierSample(*earlier.volume, times[static_cast<std::size_t>(operand)], stepsBack(n));
                earlier.name.append(" ").append(std::to_string(stepsBack(n))).append(" steps earlier");  // (+= trips GCC 12's -Wrestrict)
                earlier.drawn = false;
                earlier.needsGradient = false;
                earlier.conditions.clear();
                earlier.clipMask = 0;
                earlier.earlierOf = operand;
                earlier.stepsEarlier = stepsBack(n);
                if (then) {
                    earlier.timeStep = then->sample.step;
                    earlier.blendStep = then->sample.blendStep;
                    earlier.timeBlend = static_cast<float>(then->sample.blend);
                    earlier.gradientStep = then->sample.blend > 0.5 ? then->sample.blendStep : then->sample.step;
                    earlier.timeBack = static_cast<float>(then->timeBack);
                } else {
                    earlier.timeBack = std::numeric_limits<float>::quiet_NaN();
                }
                frame.layers.push_back(std::move(earlier));
                copy = static_cast<int>(frame.layers.size() - 1);
            }
            frame.layers[k].earlierOperands.push_back({n.layer, stepsBack(n), copy});
        }
    }
    if (frame.layers.size() > static_cast<std::size_t>(kMaxLayers)) {
        throw Error("a frame can show at most " + std::to_string(kMaxLayers) + " volume layers (visible ones plus the layers their conditions, contours and derived layers sample, earlier steps included), this scene needs " + std::to_string(frame.layers.size()));
    }
    if (conditionCount > static_cast<std::size_t>(kMaxConditions)) {
        throw Error("more than " + std::to_string(kMaxConditions) + " conditions in one frame");
    }

    double step = scene.render.stepSize > 0.0 ? scene.render.stepSize
                                              : (std::isfinite(smallestSpacing) ? 0.5 * smallestSpacing : 0.01);
    // Keep every ray segment below kMaxSamplesPerRay samples, so the shader's loop bound never truncates.
    step = std::max(step, largestDiagonal / (kMaxSamplesPerRay - 1));
    frame.stepSize = static_cast<float>(step);
    // A cloud layer's TF opacity refers to its reference step; store it corrected for this frame's
    // step, 1 - (1 - a)^(step / reference), so a sample needs no pow() (only the shorter last one).
    for (LayerSetup& layer : frame.layers) {
        if (traits(layer.mode).unbounded != UnboundedKernel::Cloud) continue;
        const float exponent = frame.stepSize / layer.cloudReferenceStep;
        for (glm::vec4& entry : layer.transferTable) entry.a = 1.0f - std::pow(1.0f - std::min(entry.a, 1.0f), exponent);
    }
    return frame;
}

void coarsenForInteraction(FrameSetup& frame, int factor) {
    if (factor < 1) throw Error("an interactive frame cannot be finer than the frame (factor " + std::to_string(factor) + ")");
    if (factor == 1) return;
    const auto f = static_cast<float>(factor);
    frame.stepSize *= f;
    frame.detailLevel = std::log2(f);
    // The tables hold 1 - (1 - a)^e for the frame's step; for a step f times as long the
    // opacity is 1 - (1 - a)^(e f) = 1 - (1 - table)^f.
    for (LayerSetup& layer : frame.layers) {
        if (traits(layer.mode).unbounded != UnboundedKernel::Cloud) continue;
        for (glm::vec4& entry : layer.transferTable) entry.a = 1.0f - std::pow(1.0f - std::min(entry.a, 1.0f), f);
    }
}

void drawFromBricks(FrameSetup& frame, std::size_t index, std::shared_ptr<const BrickedVolume> bricks) {
    LayerSetup& layer = frame.layers.at(index);
    const std::string name = quoteForMessage(layer.name);
    if (layer.derived()) throw Error("layer " + name + ": a derived layer cannot be drawn from bricks");
    const glm::dmat4 indexToBuilding = bricks->localToBuilding() * bricks->indexToLocal();
    const glm::dvec3 dims(static_cast<double>(bricks->dims()[0]), static_cast<double>(bricks->dims()[1]), static_cast<double>(bricks->dims()[2]));
    const double diagonal = glm::length(glm::dmat3(indexToBuilding) * (dims - 1.0));
    if (static_cast<double>(frame.stepSize) < diagonal / (kMaxSamplesPerRay - 1)) {
        throw Error("layer " + name + ": a step of " + std::to_string(frame.stepSize) + " m takes more than " + std::to_string(kMaxSamplesPerRay) +
                    " samples across its bricks' grid");
    }
    const glm::dmat4 buildingToIndex = glm::inverse(indexToBuilding);
    layer.volume = nullptr;
    layer.bricks = std::move(bricks);
    layer.timeStep = layer.blendStep = layer.gradientStep = 0;
    layer.timeBlend = 0.0f;
    layer.buildingToIndex = glm::mat4(buildingToIndex);
    layer.indexToBuilding = glm::mat4(indexToBuilding);
    layer.buildingToLocal = glm::mat4(glm::inverse(layer.bricks->localToBuilding()));
    layer.normalMatrix = glm::mat3(glm::transpose(glm::dmat3(buildingToIndex)));
    layer.dims = glm::vec3(dims);
}

}  // namespace bauvox::render
