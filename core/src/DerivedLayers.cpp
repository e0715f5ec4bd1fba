#include "bauvox/core/DerivedLayers.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "bauvox/core/BrickedVolume.hpp"  // sampleTrilinear, the one dense sampler
#include "bauvox/core/Derivatives.hpp"
#include "bauvox/core/LayerResolution.hpp"
#include "bauvox/core/MessageText.hpp"

namespace bauvox {

namespace {

std::size_t layerIndex(const Scene& scene, const std::string& name) {
    for (std::size_t i = 0; i < scene.volumes.size(); ++i) {
        if (scene.volumes[i].name == name) return i;
    }
    throw Error("a derived layer names unknown layer \"" + name + "\"");
}

}  // namespace

Expression layerExpression(const VolumeLayer& layer) { return parseExpression(layer.expression); }

std::optional<DerivedLayerProblem> findDerivedLayerProblem(const Scene& scene) {
    using Field = DerivedLayerProblem::Field;
    const auto indexOf = [&](const std::string& name) -> std::optional<std::size_t> {
        for (std::size_t i = 0; i < scene.volumes.size(); ++i) {
            if (scene.volumes[i].name == name) return i;
        }
        return std::nullopt;
    };
    const auto at = [](std::size_t position) { return "at character " + std::to_string(position + 1) + ": "; };
    std::vector<std::optional<Expression>> parsed(scene.volumes.size());
    for (std::size_t i = 0; i < scene.volumes.size(); ++i) {
        const VolumeLayer& layer = scene.volumes[i];
        if (!layer.derived()) continue;
        try {
            parsed[i] = parseExpression(layer.expression);
        } catch (const ExpressionError& e) {
            return DerivedLayerProblem{i, Field::Expression, e.what()};
        }
        for (std::size_t k = 0; k < parsed[i]->layers.size(); ++k) {
            const std::string& name = parsed[i]->layers[k];
            if (name == layer.name) return DerivedLayerProblem{i, Field::Expression, at(parsed[i]->layerPositions[k]) + "a derived layer cannot read itself"};
            if (!indexOf(name)) return DerivedLayerProblem{i, Field::Expression, at(parsed[i]->layerPositions[k]) + "unknown layer " + quoteForMessage(name)};
        }
        // A derivative is taken on the operand's own grid, which a derived layer does not have.
        for (const ExpressionNode& n : parsed[i]->nodes) {
            if (n.op == ExpressionOp::Layer || !readsLayer(n.op)) continue;
            const std::string& name = parsed[i]->layers[n.layer];
            if (scene.volumes[*indexOf(name)].derived()) {
                return DerivedLayerProblem{i, Field::Expression,
                                           at(n.position) + std::string(functionName(n.op)) + " takes a layer read from a file, not derived layer " +
                                               quoteForMessage(name)};
            }
        }
        if (!layer.gridLayer.empty()) {
            const auto grid = indexOf(layer.gridLayer);
            if (!grid) return DerivedLayerProblem{i, Field::GridLayer, "unknown layer " + quoteForMessage(layer.gridLayer)};
            if (scene.volumes[*grid].derived()) {
                return DerivedLayerProblem{i, Field::GridLayer, "must name a layer read from a file, not derived layer " + quoteForMessage(layer.gridLayer)};
            }
        }
    }
    // Depth-first search over derived operands; a layer met again while on the path closes a cycle.
    enum class Mark : std::uint8_t { Unvisited, OnPath, Done };
    std::vector<Mark> marks(scene.volumes.size(), Mark::Unvisited);
    std::vector<std::size_t> path;
    const auto visit = [&](const auto& self, std::size_t i) -> std::optional<DerivedLayerProblem> {
        marks[i] = Mark::OnPath;
        path.push_back(i);
        for (std::size_t k = 0; k < parsed[i]->layers.size(); ++k) {
            const std::size_t j = *indexOf(parsed[i]->layers[k]);
            if (!parsed[j]) continue;
            if (marks[j] == Mark::OnPath) {
                std::string chain;
                for (auto it = std::find(path.begin(), path.end(), j); it != path.end(); ++it) chain += quoteForMessage(scene.volumes[*it].name) + " -> ";
                chain += quoteForMessage(scene.volumes[j].name);
                return DerivedLayerProblem{i, Field::Expression, at(parsed[i]->layerPositions[k]) + "derived layers read each other in a cycle: " + chain};
            }
            if (marks[j] == Mark::Unvisited) {
                if (auto problem = self(self, j)) return problem;
            }
        }
        path.pop_back();
        marks[i] = Mark::Done;
        return std::nullopt;
    };
    for (std::size_t i = 0; i < scene.volumes.size(); ++i) {
        if (parsed[i] && marks[i] == Mark::Unvisited) {
            if (auto problem = visit(visit, i)) return problem;
        }
    }
    return std::nullopt;
}

std::size_t derivedGridSource(const Scene& scene, std::size_t index) {
    // Bounded by the layer count: the scene's checks refuse cycles, this refuses them again.
    for (std::size_t hops = 0; hops <= scene.volumes.size(); ++hops) {
        const VolumeLayer& layer = scene.volumes[index];
        if (!layer.derived()) return index;
        index = layerIndex(scene, layer.gridLayer.empty() ? layerExpression(layer).layers.front() : layer.gridLayer);
    }
    throw Error("derived layer \"" + scene.volumes[index].name + "\" takes its grid from a cycle of derived layers");
}

DerivedLayerEvaluator::DerivedLayerEvaluator(const SceneData& data) {
    const Scene& scene = data.scene;
    layers_.resize(scene.volumes.size());
    for (std::size_t i = 0; i < scene.volumes.size(); ++i) {
        Layer& l = layers_[i];
        const std::size_t source = derivedGridSource(scene, i);
        if (layerBricks(data, i) && !scene.volumes[i].derived()) continue;  // no expression may read it (below)
        if (scene.volumes[i].derived()) {
            // Expressions sample their operands' dense volumes (their grids, earlier steps, derivatives):
            // a layer kept only as bricks is refused by name, not densified behind the user's back.
            for (const std::string& name : layerExpression(scene.volumes[i]).layers) {
                if (layerBricks(data, layerIndex(scene, name))) {
                    throw SceneError("volumes[" + std::to_string(i) + "].expression",
                                     "reads layer " + quoteForMessage(name) + ", which is kept only as bricks (a sparse OpenVDB grid too large to hold densely); derived layers read dense layers only");
                }
            }
            if (layerBricks(data, source)) {
                throw SceneError("volumes[" + std::to_string(i) + "].grid_layer", "layer " + quoteForMessage(scene.volumes[source].name) +
                                                                                    " is kept only as bricks; a derived layer's grid must be a dense layer");
            }
        }
        if (source >= data.volumes.size() || !data.volumes[source]) throw Error("layer \"" + scene.volumes[source].name + "\" is not loaded");
        l.volume = data.volumes[source].get();
        const ResolvedLayer r = resolveLayer(scene.volumes[source], *l.volume,
                                             source < data.placements.size() ? data.placements[source] : std::nullopt, scene.time);
        l.step = r.timeStep;
        l.blendStep = r.blendStep;
        l.blend = r.timeBlend;
        l.buildingToIndex = glm::inverse(r.localToBuilding * l.volume->indexToLocal());
        l.dims = glm::dvec3(static_cast<double>(l.volume->dims()[0]), static_cast<double>(l.volume->dims()[1]),
                            static_cast<double>(l.volume->dims()[2]));
        l.derived = scene.volumes[i].derived();
        if (l.derived) {
            l.expression = layerExpression(scene.volumes[i]);
            for (const std::string& name : l.expression.layers) l.operands.push_back(layerIndex(scene, name));
            for (const ExpressionNode& n : l.expression.nodes) {
                if (n.op != ExpressionOp::Layer && readsLayer(n.op) && scene.volumes[l.operands[n.layer]].derived()) {
                    throw Error("derived layer \"" + scene.volumes[i].name + "\": " + std::string(functionName(n.op)) + " takes a layer read from a file, not derived layer \"" +
                                l.expression.layers[n.layer] + "\"");
                }
            }
        }
    }
    // Earlier steps once every operand's current one is known.
    for (Layer& l : layers_) {
        if (!l.derived) continue;
        l.earlier.resize(l.expression.nodes.size());
        for (std::size_t k = 0; k < l.expression.nodes.size(); ++k) {
            const ExpressionNode& n = l.expression.nodes[k];
            if (!readsEarlierStep(n.op)) continue;
            const Layer& operand = layers_[l.operands[n.layer]];
            l.earlier[k] = earlierSample(*operand.volume, TimeSample{operand.step, operand.blendStep, operand.blend}, stepsBack(n));
        }
    }
}

double DerivedLayerEvaluator::operandAt(std::size_t index, const ExpressionNode& node, const std::optional<EarlierSample>& earlier,
                                        const glm::dvec3& p) const {
    const Layer& l = layers_[index];
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const glm::dvec3 q = glm::dvec3(l.buildingToIndex * glm::dvec4(p, 1.0));
    const double slack = kOperandBoxSlack;
    for (int a = 0; a < 3; ++a) {
        if (!(q[a] >= -slack && q[a] <= l.dims[a] - 1.0 + slack)) return nan;
    }
    if (l.derived) return valueAt(index, p);  // only as a value: the constructor refused the other nodes on derived layers
    const auto blended = [&](const glm::dvec3& at, std::size_t step, std::size_t blendStep, double blend) {
        const double first = sampleTrilinear(*l.volume, at, step);
        return blend > 0.0 && blendStep != step ? first * (1.0 - blend) + sampleTrilinear(*l.volume, at, blendStep) * blend : first;
    };
    const auto stored = [&](const glm::dvec3& at) { return blended(at, l.step, l.blendStep, l.blend); };
    const auto then = [&]() { return earlier ? blended(q, earlier->sample.step, earlier->sample.blendStep, earlier->sample.blend) : nan; };
    const glm::dmat3 toBuilding = glm::transpose(glm::dmat3(l.buildingToIndex));
    switch (node.op) {
        case ExpressionOp::Gradient: return gradientMagnitudeAt<double>(stored, q, l.dims, toBuilding);
        case ExpressionOp::Laplacian: return laplacianAt<double>(stored, q, l.dims, toBuilding);
        case ExpressionOp::Previous: return then();
        case ExpressionOp::Rate: return earlier && earlier->timeBack > 0.0 ? (stored(q) - then()) / earlier->timeBack : nan;
        case ExpressionOp::Layer:
        case ExpressionOp::Number:
        case ExpressionOp::Negate:
        case ExpressionOp::Add:
        case ExpressionOp::Subtract:
        case ExpressionOp::Multiply:
        case ExpressionOp::Divide:
        case ExpressionOp::Abs:
        case ExpressionOp::Min:
        case ExpressionOp::Max:
        case ExpressionOp::Mask: break;
    }
    return stored(q);
}

double DerivedLayerEvaluator::valueAt(std::size_t index, const glm::dvec3& p) const {
    const Layer& l = layers_[index];
    return evaluateExpression<double>(
        l.expression,
        [&](const ExpressionNode& n) {
            const auto k = static_cast<std::size_t>(&n - l.expression.nodes.data());
            return operandAt(l.operands[n.layer], n, l.earlier[k], p);
        },
        l.scratch);
}

namespace {

/// What one node's values are measured in: a plain number, a named unit, or nothing bauvox names.
struct NodeUnit {
    bool number = false;
    std::string unit;  // empty: none known (unless number)
};

std::string derivedLayerUnitAt(const SceneData& data, std::size_t index, std::size_t depth) {
    // findDerivedLayerProblem refuses cycles; the depth guard keeps a bad scene from recursing forever.
    if (depth > data.scene.volumes.size()) return {};
    const Expression e = layerExpression(data.scene.volumes[index]);
    const auto operandUnit = [&](std::size_t layer) -> std::pair<std::string, bool> {
        const std::size_t i = layerIndex(data.scene, e.layers[layer]);
        if (data.scene.volumes[i].derived()) return {derivedLayerUnitAt(data, i, depth + 1), false};
        if (i < data.volumes.size() && data.volumes[i]) return {data.volumes[i]->unit(), !data.volumes[i]->times().empty()};
        if (i < data.bricks.size() && data.bricks[i]) return {data.bricks[i]->unit(), false};
        return {std::string(), false};
    };
    const auto per = [](const std::string& unit, const char* denominator) { return unit.empty() ? std::string() : unit + "/" + denominator; };
    std::vector<NodeUnit> units(e.nodes.size());
    for (std::size_t k = 0; k < e.nodes.size(); ++k) {
        const ExpressionNode& n = e.nodes[k];
        const NodeUnit& a = units[n.operands[0]];
        const NodeUnit& b = units[n.operands[1]];
        NodeUnit& u = units[k];
        switch (n.op) {
            case ExpressionOp::Number: u.number = true; break;
            case ExpressionOp::Layer:
            case ExpressionOp::Previous: u.unit = operandUnit(n.layer).first; break;
            case ExpressionOp::Gradient: u.unit = per(operandUnit(n.layer).first, "m"); break;
            case ExpressionOp::Laplacian: u.unit = per(operandUnit(n.layer).first, "m^2"); break;
            case ExpressionOp::Rate: {
                const auto [unit, timed] = operandUnit(n.layer);
                u.unit = per(unit, timed ? "s" : "step");
                break;
            }
            case ExpressionOp::Negate:
            case ExpressionOp::Abs:
            case ExpressionOp::Mask: u = a; break;
            case ExpressionOp::Add:
            case ExpressionOp::Subtract:
            case ExpressionOp::Min:
            case ExpressionOp::Max:
                if (a.number && b.number) u.number = true;
                else if (a.number) u = b;
                else if (b.number || a.unit == b.unit) u = a;
                break;
            case ExpressionOp::Multiply:
                if (a.number) u = b;
                else if (b.number) u = a;
                break;
            case ExpressionOp::Divide:
                if (b.number) u = a;
                break;
        }
    }
    const NodeUnit& root = units[e.root()];
    return root.number ? std::string() : root.unit;
}

}  // namespace

std::string derivedLayerUnit(const SceneData& data, std::size_t index) { return derivedLayerUnitAt(data, index, 0); }

void evaluateDerivedLayers(SceneData& data) {
    const Scene& scene = data.scene;
    data.volumes.resize(scene.volumes.size());
    data.placements.resize(scene.volumes.size());
    const DerivedLayerEvaluator evaluator(data);
    for (std::size_t i = 0; i < scene.volumes.size(); ++i) {
        if (!scene.volumes[i].derived()) continue;
        const std::size_t source = derivedGridSource(scene, i);
        const Volume& grid = *data.volumes[source];
        const ResolvedLayer placed = resolveLayer(data, source);
        auto out = std::make_shared<Volume>(grid.dims(), ScalarType::Float32);
        out->setName(scene.volumes[i].name);
        out->setUnit(derivedLayerUnit(data, i));
        out->setSpacing(grid.spacing());
        out->setOrigin(grid.origin());
        out->setDirection(grid.direction());
        out->setLocalToBuilding(placed.localToBuilding);
        const glm::dmat4 indexToBuilding = out->indexToBuilding();
        const auto values = out->mutableValues<float>();
        const auto& d = grid.dims();
        for (std::uint64_t z = 0; z < d[2]; ++z) {
            for (std::uint64_t y = 0; y < d[1]; ++y) {
                for (std::uint64_t x = 0; x < d[0]; ++x) {
                    const glm::dvec3 p(indexToBuilding * glm::dvec4(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z), 1.0));
                    values[out->linearIndex(x, y, z)] = static_cast<float>(evaluator.valueAt(i, p));
                }
            }
        }
        data.volumes[i] = std::move(out);
        data.placements[i] = std::nullopt;
    }
}

}  // namespace bauvox
