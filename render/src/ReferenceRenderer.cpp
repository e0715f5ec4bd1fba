#include "bauvox/render/ReferenceRenderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <thread>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vector_relational.hpp>

#include "bauvox/core/Derivatives.hpp"
#include "bauvox/core/DerivedLayers.hpp"
#include "bauvox/render/Gradient.hpp"
#include "bauvox/render/RayMath.hpp"

namespace bauvox::render {

using Prepared = ReferenceRenderer::Prepared;

// ------------------------------------------------------------------ mesh: a bounding volume hierarchy

namespace {

struct Aabb {
    glm::vec3 lo{std::numeric_limits<float>::infinity()};
    glm::vec3 hi{-std::numeric_limits<float>::infinity()};
    void extend(const glm::vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void extend(const Aabb& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
};

/// raycast/masks.glsl: true if clip plane c (or the box, c == kMaxClipPlanes) removes pos.
bool clipRemoves(const ClipSetup& clip, int c, const glm::vec3& pos) {
    if (c < kMaxClipPlanes) {
        const glm::vec4& plane = clip.planes[static_cast<std::size_t>(c)];
        return glm::dot(glm::vec3(plane), pos) + plane.w > 0.0f;
    }
    const bool inside = glm::all(glm::greaterThanEqual(pos, clip.boxMin)) && glm::all(glm::lessThanEqual(pos, clip.boxMax));
    return clip.boxRemovesInside ? inside : !inside;
}

/// raycast/masks.glsl: true if the model is clipped away at pos.
bool modelClipped(const ClipSetup& clip, const glm::vec3& pos) {
    for (std::size_t c = 0; c < clip.planes.size(); ++c) {
        if (clip.planeClipsModel[c] && clipRemoves(clip, static_cast<int>(c), pos)) return true;
    }
    return clip.boxEnabled && clip.boxClipsModel && clipRemoves(clip, kMaxClipPlanes, pos);
}

bool hitsBox(const Aabb& box, const glm::vec3& o, const glm::vec3& inv, float tMax) {
    const glm::vec3 a = (box.lo - o) * inv, b = (box.hi - o) * inv;
    const glm::vec3 mn = glm::min(a, b), mx = glm::max(a, b);
    const float t0 = std::max(std::max(mn.x, mn.y), std::max(mn.z, 0.0f));
    const float t1 = std::min(std::min(mx.x, mx.y), std::min(mx.z, tMax));
    return t0 <= t1;
}

}  // namespace

namespace {

using Triangle = std::array<std::uint32_t, 3>;

/// Orders @p triangles (and their @p parts) into a bounding-volume hierarchy and returns its nodes.
std::vector<Prepared::Node> buildNodes(const Mesh& mesh, std::vector<Triangle>& triangles, std::vector<std::uint32_t>& parts) {
    std::vector<Prepared::Node> nodes;
    if (triangles.empty()) return nodes;
    std::vector<glm::vec3> centroid(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const auto& tri = triangles[t];
        centroid[t] = (mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) / 3.0f;
    }
    std::vector<std::uint32_t> order(triangles.size());
    std::iota(order.begin(), order.end(), 0u);

    // Median split on the longest centroid axis; leaves of up to 4 triangles.
    struct Task { std::uint32_t node, begin, end; };
    nodes.push_back({});
    std::vector<Task> stack{{0, 0, static_cast<std::uint32_t>(order.size())}};
    while (!stack.empty()) {
        const Task task = stack.back();
        stack.pop_back();
        Aabb bounds, centres;
        for (std::uint32_t i = task.begin; i < task.end; ++i) {
            const auto& tri = triangles[order[i]];
            for (int k = 0; k < 3; ++k) bounds.extend(mesh.positions[tri[static_cast<std::size_t>(k)]]);
            centres.extend(centroid[order[i]]);
        }
        nodes[task.node].lo = bounds.lo;
        nodes[task.node].hi = bounds.hi;
        if (task.end - task.begin <= 4) {
            nodes[task.node].first = task.begin;
            nodes[task.node].count = task.end - task.begin;
            continue;
        }
        const glm::vec3 extent = centres.hi - centres.lo;
        const int axis = extent.x > extent.y ? (extent.x > extent.z ? 0 : 2) : (extent.y > extent.z ? 1 : 2);
        const std::uint32_t mid = (task.begin + task.end) / 2;
        std::nth_element(order.begin() + task.begin, order.begin() + mid, order.begin() + task.end,
                         [&](std::uint32_t a, std::uint32_t b) { return centroid[a][axis] < centroid[b][axis]; });
        const auto left = static_cast<std::uint32_t>(nodes.size());
        nodes.push_back({});
        nodes.push_back({});
        nodes[task.node].first = left;
        nodes[task.node].count = 0;
        stack.push_back({left, task.begin, mid});
        stack.push_back({left + 1, mid, task.end});
    }
    std::vector<Triangle> sorted(triangles.size());
    std::vector<std::uint32_t> sortedParts(triangles.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
        sorted[i] = triangles[order[i]];
        sortedParts[i] = parts[order[i]];
    }
    triangles = std::move(sorted);
    parts = std::move(sortedParts);
    return nodes;
}

/// Calls visit(triangle, t, u, v) for every crossing of the unit ray o + t d with a triangle of the
/// hierarchy for tNear < t < tMax, not clipped away; tMax may shrink while visiting (nearest hit).
template <class Visit>
void forEachCrossing(const Prepared& p, const std::vector<Prepared::Node>& nodes, const std::vector<Triangle>& triangles,
                     const glm::vec3& o, const glm::vec3& d, float tNear, const float& tMax, Visit&& visit) {
    if (nodes.empty()) return;
    const glm::vec3 inv = 1.0f / safeDirection(d);
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Prepared::Node& node = nodes[stack[--top]];
        if (!hitsBox({node.lo, node.hi}, o, inv, tMax)) continue;
        if (node.count == 0) {
            stack[top++] = node.first;
            stack[top++] = node.first + 1;
            continue;
        }
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
            const auto& tri = triangles[i];
            const glm::vec3& a = p.mesh->positions[tri[0]];
            const glm::vec3 e1 = p.mesh->positions[tri[1]] - a, e2 = p.mesh->positions[tri[2]] - a;
            // Möller-Trumbore.
            const glm::vec3 q = glm::cross(d, e2);
            const float det = glm::dot(e1, q);
            if (std::abs(det) < 1e-20f) continue;
            const float invDet = 1.0f / det;
            const glm::vec3 s = o - a;
            // A ray through an edge two triangles share must meet one of them (GL's fill rule draws
            // exactly one): rounding may put it just outside both, so the edges get a slack.
            constexpr float kEdgeSlack = 1e-6f;
            const float u = glm::dot(s, q) * invDet;
            if (u < -kEdgeSlack || u > 1.0f + kEdgeSlack) continue;
            const glm::vec3 r = glm::cross(s, e1);
            const float v = glm::dot(d, r) * invDet;
            if (v < -kEdgeSlack || u + v > 1.0f + kEdgeSlack) continue;
            const float t = glm::dot(e2, r) * invDet;
            if (t > tNear && t < tMax && !modelClipped(p.frame.clipping, o + t * d)) visit(i, t, u, v);
        }
    }
}

/// GL clips geometry outside [near, far] in eye depth; eye depth = t * cos(angle to the view axis).
std::pair<float, float> clipRange(const Prepared& p, const glm::vec3& d) {
    const float cosine = glm::dot(d, p.frame.rays.forward);
    return {static_cast<float>(p.frame.camera.nearPlane) / cosine, static_cast<float>(p.frame.camera.farPlane) / cosine};
}

/// The shaded colour and interpolated material opacity of triangle @p tri at barycentric (u, v),
/// seen along @p d: shaders/mesh.frag's two-sided Blinn-Phong with the model's material.
glm::vec4 shadeMesh(const Prepared& p, const Triangle& tri, float u, float v, const glm::vec3& d) {
    const float w = 1.0f - u - v;
    glm::vec3 n = glm::normalize(w * p.mesh->normals[tri[0]] + u * p.mesh->normals[tri[1]] + v * p.mesh->normals[tri[2]]);
    const glm::vec4 vertexColour = w * p.mesh->colours[tri[0]] + u * p.mesh->colours[tri[1]] + v * p.mesh->colours[tri[2]];
    const MeshMaterial& m = p.frame.meshMaterial;
    const glm::vec3 albedo = m.overrideColour ? m.colour : glm::vec3(vertexColour);
    if (glm::dot(n, d) > 0.0f) n = -n;
    const MeshLighting& l = p.frame.lighting;
    const glm::vec3 towardsLight = l.headlight ? -d : l.towardsLight;
    const float diffuse = std::max(glm::dot(n, towardsLight), 0.0f);
    const float specular = m.terms.z > 0.0f ? std::pow(std::max(glm::dot(n, glm::normalize(towardsLight - d)), 0.0f), m.terms.w) : 0.0f;
    const glm::vec3 c = albedo * (l.ambient * m.terms.x + l.diffuse * m.terms.y * diffuse) + glm::vec3(l.diffuse * m.terms.z * specular);
    return {glm::clamp(c, 0.0f, 1.0f), vertexColour.a};
}

}  // namespace

void Prepared::buildHierarchy() {
    triangles.clear();
    triangleParts.clear();
    translucentTriangles.clear();
    translucentParts.clear();
    nodes.clear();
    translucentNodes.clear();
    if (!mesh) return;
    for (std::size_t partIndex = 0; partIndex < mesh->parts.size(); ++partIndex) {
        const MeshPart& part = mesh->parts[partIndex];
        if (partIndex >= frame.partVisible.size() || !frame.partVisible[partIndex]) continue;
        const bool xray = partIndex < frame.partXray.size() && frame.partXray[partIndex];
        for (std::uint32_t i = part.firstIndex; i < part.firstIndex + part.indexCount; i += 3) {
            const std::uint32_t a = mesh->indices[i], b = mesh->indices[i + 1], c = mesh->indices[i + 2];
            // Translucent surfaces (glazing, x-rayed parts) do not end rays; they are composited
            // over the volumes (translucentHits), as the GL mesh pass peels them.
            const float alpha = (mesh->colours[a].a + mesh->colours[b].a + mesh->colours[c].a) / 3.0f;
            const bool translucent = xray || Mesh::isTranslucent(alpha);
            (translucent ? translucentTriangles : triangles).push_back({a, b, c});
            (translucent ? translucentParts : triangleParts).push_back(static_cast<std::uint32_t>(partIndex));
        }
    }
    nodes = buildNodes(*mesh, triangles, triangleParts);
    translucentNodes = buildNodes(*mesh, translucentTriangles, translucentParts);
}

ReferenceRenderer::MeshHit ReferenceRenderer::traceMesh(const Prepared& p, const glm::vec3& d) {
    MeshHit result;
    result.colour = p.frame.background;
    const auto [tNear, tFar] = clipRange(p, d);
    float best = tFar;
    std::size_t bestTriangle = 0;
    float bestU = 0, bestV = 0;
    bool found = false;
    forEachCrossing(p, p.nodes, p.triangles, p.frame.rays.eye, d, tNear, best, [&](std::uint32_t i, float t, float u, float v) {
        best = t;
        bestTriangle = i;
        bestU = u;
        bestV = v;
        found = true;
    });
    if (!found) return result;
    result.hit = true;
    result.distance = best;
    result.part = p.triangleParts[bestTriangle];
    result.colour = glm::vec3(shadeMesh(p, p.triangles[bestTriangle], bestU, bestV, d));
    return result;
}

std::vector<ReferenceRenderer::TranslucentHit> ReferenceRenderer::translucentHits(const Prepared& p, const glm::vec3& d,
                                                                                   float tOpaque) {
    std::vector<TranslucentHit> hits;
    const auto [tNear, tFar] = clipRange(p, d);
    const float tMax = std::min(tFar, tOpaque);
    forEachCrossing(p, p.translucentNodes, p.translucentTriangles, p.frame.rays.eye, d, tNear, tMax,
                    [&](std::uint32_t i, float t, float u, float v) {
                        const glm::vec4 c = shadeMesh(p, p.translucentTriangles[i], u, v, d);
                        const std::uint32_t part = p.translucentParts[i];
                        const bool xray = part < p.frame.partXray.size() && p.frame.partXray[part];
                        hits.push_back({t, glm::vec3(c), xray ? std::min(c.a, Mesh::kXrayOpacity) : c.a, part});
                    });
    std::sort(hits.begin(), hits.end(), [](const TranslucentHit& a, const TranslucentHit& b) { return a.distance < b.distance; });
    // A ray through an edge meets both triangles at one distance; rasterisation draws one of them
    // (and peeling keeps one fragment per distance).
    std::vector<TranslucentHit> layers;
    for (const TranslucentHit& h : hits) {
        if (!layers.empty() && h.distance - layers.back().distance <= 1e-6f * std::max(1.0f, h.distance)) continue;
        layers.push_back(h);
        if (layers.size() == static_cast<std::size_t>(kMaxTranslucentLayers)) break;
    }
    return layers;
}

ReferenceRenderer::PickedPart ReferenceRenderer::pickPart(const Prepared& p, const glm::vec3& d, const MeshHit& opaque, float tEnd) {
    const std::vector<TranslucentHit> panes = translucentHits(p, d, std::min(tEnd, opaque.distance));
    if (!panes.empty()) return {true, panes.front().distance, panes.front().part, true};
    if (opaque.hit && opaque.distance <= tEnd) return {true, opaque.distance, opaque.part, false};
    return {};
}

// ------------------------------------------------------------------ volumes
//
// Each function below mirrors the GLSL function of the same name in shaders/ line by line; keep
// them in step.

Prepared ReferenceRenderer::prepare(const FrameSetup& frame) {
    Prepared p;
    p.frame = frame;
    p.mesh = frame.mesh;
    p.buildHierarchy();
    for (const LayerSetup& layer : frame.layers) {
        if (layer.bricks) {  // sampled through the bricks (sampleStored, sampleGradient)
            p.voxels.emplace_back();
            p.blendVoxels.emplace_back();
            p.gradients.emplace_back();
            p.brickedGradients.push_back(layer.needsGradient ? computeBrickedGradient(*layer.bricks) : BrickedGradient{});
            continue;
        }
        const Volume& v = *layer.volume;
        const auto floats = [&](std::size_t step) {
            std::vector<float> values(static_cast<std::size_t>(v.voxelCount()));
            visitScalarType(v.scalarType(), [&]<class T>(T) {
                const auto src = v.values<T>(step);
                for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(src[i]);
            });
            return values;
        };
        p.voxels.push_back(floats(layer.timeStep));
        p.blendVoxels.push_back(layer.blended() ? floats(layer.blendStep) : std::vector<float>{});
        p.gradients.push_back(layer.needsGradient ? computeGradient(v, layer.gradientStep) : std::vector<glm::vec3>{});
        p.brickedGradients.emplace_back();
    }
    return p;
}

namespace {

/// Trilinear interpolation at continuous index @p q (clamped to [0, dims - 1]); samples at integer
/// indices, as GL's linear filtering of texture coordinate (q + 0.5) / dims.
template <class T> T sampleTrilinear(const std::vector<T>& v, const glm::vec3& dims, glm::vec3 q) {
    const int nx = static_cast<int>(dims.x), ny = static_cast<int>(dims.y), nz = static_cast<int>(dims.z);
    q = glm::clamp(q, glm::vec3(0.0f), dims - 1.0f);
    const int x0 = std::min(static_cast<int>(q.x), std::max(nx - 2, 0));
    const int y0 = std::min(static_cast<int>(q.y), std::max(ny - 2, 0));
    const int z0 = std::min(static_cast<int>(q.z), std::max(nz - 2, 0));
    const int x1 = std::min(x0 + 1, nx - 1), y1 = std::min(y0 + 1, ny - 1), z1 = std::min(z0 + 1, nz - 1);
    const float fx = q.x - static_cast<float>(x0), fy = q.y - static_cast<float>(y0), fz = q.z - static_cast<float>(z0);
    const auto at = [&](int x, int y, int z) {
        return v[static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * (static_cast<std::size_t>(y) + static_cast<std::size_t>(ny) * static_cast<std::size_t>(z))];
    };
    const T c00 = at(x0, y0, z0) * (1 - fx) + at(x1, y0, z0) * fx;
    const T c10 = at(x0, y1, z0) * (1 - fx) + at(x1, y1, z0) * fx;
    const T c01 = at(x0, y0, z1) * (1 - fx) + at(x1, y0, z1) * fx;
    const T c11 = at(x0, y1, z1) * (1 - fx) + at(x1, y1, z1) * fx;
    return (c00 * (1 - fy) + c10 * fy) * (1 - fz) + (c01 * (1 - fy) + c11 * fy) * fz;
}

using LayerResult = ReferenceRenderer::LayerResult;
using BoundedHit = ReferenceRenderer::BoundedHit;

/// The state of one ray through one layer (the GLSL `Segment` plus what the functions share).
struct Segment {
    glm::vec3 origin{0.0f};     // eye in index space
    glm::vec3 direction{0.0f};  // ray direction in index space
    float t0 = 0.0f, t1 = 0.0f;
};

struct RayContext {
    const Prepared& p;
    const glm::vec3 eye;
    const glm::vec3 d;

    const LayerSetup& layer(std::size_t i) const { return p.frame.layers[i]; }
    float step() const { return p.frame.stepSize; }

    /// Mirrors sampleLayer in raycast/layers.glsl: a file layer's texel, a derived layer's expression.
    float sampleLayer(std::size_t i, const glm::vec3& q) const {
        if (layer(i).derived()) return derivedAt(i, glm::vec3(layer(i).indexToBuilding * glm::vec4(q, 1.0f)));
        return sampleStored(i, q);
    }

    /// Mirrors the generated derivedAt<i>: the expression with each operand at building point @p pos.
    float derivedAt(std::size_t i, const glm::vec3& pos) const {
        const LayerSetup& l = layer(i);
        std::vector<float> scratch;
        return evaluateExpression<float>(
            *l.expression,
            [&](const ExpressionNode& n) {
                const auto j = static_cast<std::size_t>(l.operands[n.layer]);
                const auto earlier = [&] { return static_cast<std::size_t>(l.earlierOperand(n.layer, stepsBack(n))); };
                switch (n.op) {
                    case ExpressionOp::Gradient:
                    case ExpressionOp::Laplacian: return operandDerivative(j, n.op, pos);
                    case ExpressionOp::Previous: return earlierValue(earlier(), pos);
                    case ExpressionOp::Rate: return rateOfChange(j, earlier(), pos);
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
                return operandValue(j, pos);
            },
            scratch);
    }

    /// Mirrors earlierValue in raycast/layers.glsl.
    float earlierValue(std::size_t s, const glm::vec3& pos) const {
        return std::isnan(layer(s).timeBack) ? std::numeric_limits<float>::quiet_NaN() : operandValue(s, pos);
    }

    /// Mirrors rateOfChange in raycast/layers.glsl.
    float rateOfChange(std::size_t j, std::size_t s, const glm::vec3& pos) const {
        const float dt = layer(s).timeBack;
        return dt > 0.0f ? (operandValue(j, pos) - operandValue(s, pos)) / dt : std::numeric_limits<float>::quiet_NaN();
    }

    /// Mirrors operandGradient and operandLaplacian in raycast/layers.glsl: grad or laplacian (@p op)
    /// of file layer j at building point pos (Derivatives.hpp), NaN outside its box.
    float operandDerivative(std::size_t j, ExpressionOp op, const glm::vec3& pos) const {
        const glm::vec3 q = glm::vec3(layer(j).buildingToIndex * glm::vec4(pos, 1.0f));
        const bool outside = glm::any(glm::lessThan(q, glm::vec3(-kOperandBoxSlack))) ||
                             glm::any(glm::greaterThan(q, layer(j).dims - 1.0f + kOperandBoxSlack));
        if (outside) return std::numeric_limits<float>::quiet_NaN();
        const auto stored = [&](const glm::vec3& at) { return sampleStored(j, at); };
        return op == ExpressionOp::Gradient ? gradientMagnitudeAt<float>(stored, q, layer(j).dims, layer(j).normalMatrix)
                                            : laplacianAt<float>(stored, q, layer(j).dims, layer(j).normalMatrix);
    }

    /// Mirrors operandValue in raycast/layers.glsl: layer j at building point pos, NaN outside its box.
    float operandValue(std::size_t j, const glm::vec3& pos) const {
        const glm::vec3 q = glm::vec3(layer(j).buildingToIndex * glm::vec4(pos, 1.0f));
        const bool outside = glm::any(glm::lessThan(q, glm::vec3(-kOperandBoxSlack))) ||
                             glm::any(glm::greaterThan(q, layer(j).dims - 1.0f + kOperandBoxSlack));
        if (outside) return std::numeric_limits<float>::quiet_NaN();
        return layer(j).derived() ? derivedAt(j, pos) : sampleStored(j, q);
    }

    /// Mirrors blendedTexel: each step filtered, then blended by the layer's weight.
    float sampleStored(std::size_t i, const glm::vec3& q) const {
        if (layer(i).bricks) return static_cast<float>(layer(i).bricks->sampleIndex(glm::dvec3(q)));
        const float first = sampleTrilinear(p.voxels[i], layer(i).dims, q);
        if (p.blendVoxels[i].empty()) return first;
        const float w = layer(i).timeBlend;
        return first * (1.0f - w) + sampleTrilinear(p.blendVoxels[i], layer(i).dims, q) * w;
    }
    /// Zero for a layer prepared without its gradient (needsGradient false, as the viewer's value
    /// probe prepares lit layers: values and hits do not need the normals): unlit there.
    glm::vec3 sampleGradient(std::size_t i, const glm::vec3& q) const {
        if (layer(i).bricks) {
            const BrickedGradient& g = p.brickedGradients[i];
            return g.stored.empty() ? glm::vec3(0.0f) : g.sampleIndex(q);
        }
        if (p.gradients[i].empty()) return glm::vec3(0.0f);
        return sampleTrilinear(p.gradients[i], layer(i).dims, q);
    }
    glm::vec4 transfer(std::size_t i, float v) const {
        const LayerSetup& l = layer(i);
        return lookupTransfer(l.transferTable, (v - l.rangeMin) / (l.rangeMax - l.rangeMin));
    }

    bool layerSegment(std::size_t i, float tEnd, Segment& s) const {
        return render::layerSegment(layer(i), eye, d, tEnd, s.t0, s.t1, s.origin, s.direction);
    }
    /// raycast.frag's layerSegmentFrom: the segment from a translucent surface (or 0) on.
    bool layerSegmentFrom(std::size_t i, float tStart, float tEnd, Segment& s) const {
        if (!layerSegment(i, tEnd, s)) return false;
        s.t0 = std::max(s.t0, tStart);
        return s.t1 > s.t0;
    }

    // raycast/masks.glsl
    bool sampleKept(std::size_t i, const glm::vec3& pos) const {
        const LayerSetup& l = layer(i);
        if (l.clipMask != 0) {
            for (int c = 0; c <= kMaxClipPlanes; ++c) {
                if ((l.clipMask & (1u << c)) != 0 && clipRemoves(p.frame.clipping, c, pos)) return false;
            }
        }
        for (const ConditionSetup& c : l.conditions) {
            const auto j = static_cast<std::size_t>(c.source);
            const glm::vec3 q = glm::vec3(layer(j).buildingToIndex * glm::vec4(pos, 1.0f));
            const bool outside = glm::any(glm::lessThan(q, glm::vec3(0.0f))) || glm::any(glm::greaterThan(q, layer(j).dims - 1.0f));
            const float v = outside ? 0.0f : sampleLayer(j, q);
            const bool pass = (outside || std::isnan(v)) ? c.passOutside : (v >= c.min && v <= c.max);
            if (!pass) return false;
        }
        return true;
    }

    bool keptValue(std::size_t i, const Segment& s, float t, float& v) const {
        v = 0.0f;
        if (!sampleKept(i, eye + t * d)) return false;
        v = sampleLayer(i, s.origin + t * s.direction);
        return !std::isnan(v);
    }

    // raycast/shading.glsl
    glm::vec3 towardsLight() const {
        return p.frame.lighting.headlight ? -d : p.frame.lighting.towardsLight;
    }

    glm::vec3 shadeSurface(const glm::vec3& colour, const glm::vec4& terms, const glm::vec3& normal) const {
        glm::vec3 n = normal;
        if (glm::dot(n, d) > 0.0f) n = -n;
        const glm::vec3 l = towardsLight();
        const glm::vec3 h = glm::normalize(l - d);
        const float diffuse = std::max(glm::dot(n, l), 0.0f);
        const float specular = terms.z > 0.0f ? std::pow(std::max(glm::dot(n, h), 0.0f), terms.w) : 0.0f;
        const MeshLighting& light = p.frame.lighting;
        return glm::clamp(colour * (light.ambient * terms.x + light.diffuse * terms.y * diffuse) +
                              glm::vec3(light.diffuse * terms.z * specular),
                          0.0f, 1.0f);
    }

    glm::vec3 layerNormal(std::size_t i, const glm::vec3& q) const {
        const glm::vec3 g = layer(i).normalMatrix * sampleGradient(i, q);
        const float len = glm::length(g);
        return len > 1e-20f ? -g / len : -d;
    }

    // modes/contours.glsl
    float pixelFootprint(float t) const {
        return t * glm::dot(d, p.frame.rays.forward) * 2.0f * p.frame.rays.tanHalfFovY / static_cast<float>(p.frame.rays.height);
    }

    /// The generated contourValue: layer i's contour source at building point pos (NaN outside its box).
    float contourValue(std::size_t i, const glm::vec3& pos) const {
        return operandValue(static_cast<std::size_t>(layer(i).contours.source), pos);
    }

    glm::vec3 contourOver(std::size_t i, const glm::vec3& colour, const glm::vec3& pos, float t, const glm::vec3& n) const {
        const ContourSetup& c = layer(i).contours;
        if (!layer(i).drawn || !c.enabled()) return colour;
        const float v = contourValue(i, pos);
        if (std::isnan(v)) return colour;
        const float h = c.spacing;
        glm::vec3 g(0.0f);
        for (int a = 0; a < 3; ++a) {
            glm::vec3 e(0.0f);
            e[a] = h;
            const float up = contourValue(i, pos + e), down = contourValue(i, pos - e);
            if (std::isnan(up) && std::isnan(down)) return colour;
            g[a] = std::isnan(up) ? (v - down) / h : std::isnan(down) ? (up - v) / h : (up - down) / (2.0f * h);
        }
        const float slope = glm::length(g - glm::dot(g, n) * n);
        if (!(slope > 0.0f)) return colour;
        const float k = std::floor((v - c.base) / c.step + 0.5f);
        const float distancePx = std::abs(v - (c.base + k * c.step)) / slope / pixelFootprint(t);
        const float cover = std::clamp(0.5f * c.widthPx + 0.5f - distancePx, 0.0f, 1.0f) * c.colour.a;
        return colour + (glm::vec3(c.colour) - colour) * cover;
    }

    // modes/along_ray.glsl
    LayerResult integrateAlongRay(std::size_t i, const Segment& s) const {
        LayerResult result;
        const LayerSetup& l = layer(i);
        const AlongRayReduction reduction = traits(l.mode).reduction;
        const bool minimum = reduction == AlongRayReduction::Minimum;
        const float len = s.t1 - s.t0;
        const int n = std::min(sampleCount(len, step()), kMaxSamplesPerRay);
        float sum = 0.0f, weightSum = 0.0f;
        const float largest = std::numeric_limits<float>::max();
        float extreme = minimum ? largest : -largest;
        for (int k = 0; k < n; ++k) {
            const float w = k == n - 1 ? len - static_cast<float>(n - 1) * step() : step();
            const float t = s.t0 + static_cast<float>(k) * step() + 0.5f * w;
            float v = 0.0f;
            if (!keptValue(i, s, t, v)) continue;
            sum += v * w;
            weightSum += w;
            extreme = minimum ? std::min(extreme, v) : std::max(extreme, v);
        }
        if (!(weightSum > 0.0f)) return result;
        switch (reduction) {
            case AlongRayReduction::None:
            case AlongRayReduction::Maximum:
            case AlongRayReduction::Minimum: result.value = extreme; break;
            case AlongRayReduction::Integral: result.value = sum * l.accumulationScale; break;
            case AlongRayReduction::Mean: result.value = sum / weightSum; break;
        }
        result.rgba = transfer(i, result.value);
        result.contributes = true;
        return result;
    }

    // modes/boundary.glsl
    float boundaryT(const Segment& s, int k, int n) const {
        return k == n ? s.t1 : s.t0 + static_cast<float>(k) * step();
    }

    bool firstRisingCrossing(std::size_t i, const Segment& s, float threshold, bool refine, float& tHit) const {
        const int n = std::min(sampleCount(s.t1 - s.t0, step()), kMaxSamplesPerRay);
        bool previous = false;
        float prevV = 0.0f, prevT = 0.0f;
        for (int k = 0; k <= n; ++k) {
            const float t = boundaryT(s, k, n);
            float v = 0.0f;
            if (!keptValue(i, s, t, v)) {
                previous = false;
                continue;
            }
            if (v >= threshold) {
                tHit = previous && refine ? prevT + (t - prevT) * ((threshold - prevV) / (v - prevV)) : t;
                return true;
            }
            previous = true;
            prevV = v;
            prevT = t;
        }
        return false;
    }

    LayerResult transparentSurfaces(std::size_t i, const Segment& s, const SurfaceSetup& surface) const {
        LayerResult result;
        const int n = std::min(sampleCount(s.t1 - s.t0, step()), kMaxSamplesPerRay);
        glm::vec3 sum(0.0f);
        float transmittance = 1.0f;
        bool previous = false;
        float prevV = 0.0f, prevT = 0.0f;
        for (int k = 0; k <= n && result.hits < layer(i).maxHits; ++k) {
            const float t = boundaryT(s, k, n);
            float v = 0.0f;
            if (!keptValue(i, s, t, v)) {
                previous = false;
                continue;
            }
            if (previous && ((prevV < surface.threshold) != (v < surface.threshold))) {
                const float tc = prevT + (t - prevT) * ((surface.threshold - prevV) / (v - prevV));
                const glm::vec3 normal = layerNormal(i, s.origin + tc * s.direction);
                const glm::vec3 c = contourOver(i, shadeSurface(surface.colour, surface.terms, normal), eye + tc * d, tc, normal);
                sum += transmittance * surface.opacity * c;
                transmittance *= 1.0f - surface.opacity;
                ++result.hits;
            }
            previous = true;
            prevV = v;
            prevT = t;
        }
        const float alpha = 1.0f - transmittance;
        if (alpha > 0.0f) {
            result.contributes = true;
            result.rgba = glm::vec4(sum / alpha, alpha);
        }
        return result;
    }

    // modes/cross_section.glsl
    BoundedHit crossSectionHit(std::size_t i, const Segment& s) const {
        BoundedHit hit;
        const LayerSetup& l = layer(i);
        const glm::vec3 o = glm::vec3(l.buildingToLocal * glm::vec4(eye, 1.0f));
        const glm::vec3 dl = glm::mat3(l.buildingToLocal) * d;
        float tHit = s.t1;
        int axis = 0;
        for (int a = 0; a < 3; ++a) {
            if (!l.cutEnabled[static_cast<std::size_t>(a)] || std::abs(dl[a]) < 1e-12f) continue;
            const float t = (l.cutPosition[a] - o[a]) / dl[a];
            if (t < s.t0 || t > s.t1 || (hit.hit && t >= tHit)) continue;
            float v = 0.0f;
            if (!keptValue(i, s, t, v)) continue;
            tHit = t;
            hit.hit = true;
            hit.distance = t;
            hit.value = v;
            hit.colour = glm::vec3(transfer(i, v));
            axis = a;
        }
        if (hit.hit && l.contours.enabled()) {
            // The plane's normal in the building frame: row `axis` of the building -> local map.
            const glm::mat3 toLocal(l.buildingToLocal);
            const glm::vec3 n = glm::normalize(glm::vec3(toLocal[0][axis], toLocal[1][axis], toLocal[2][axis]));
            hit.colour = contourOver(i, hit.colour, eye + tHit * d, tHit, n);
        }
        return hit;
    }

    // modes/cloud.glsl
    static constexpr float kCloudOpaque = 0.995f;

    glm::vec4 cloudSample(std::size_t i, const Segment& s, float t, float w) const {
        float v = 0.0f;
        if (!keptValue(i, s, t, v)) return glm::vec4(0.0f);
        const glm::vec3 q = s.origin + t * s.direction;
        const glm::vec4 tf = transfer(i, v);
        if (tf.a <= 0.0f) return glm::vec4(0.0f);
        // The table's opacity is per full step already (prepareFrame); correct the shorter last sample.
        const float a = w == step() ? tf.a : 1.0f - std::pow(1.0f - std::min(tf.a, 1.0f), w / step());
        glm::vec3 c(tf);
        if (layer(i).cloudLighting) {
            const float weight = std::clamp(glm::length(sampleGradient(i, q)) * 50.0f, 0.0f, 1.0f);
            const glm::vec3 lit = shadeSurface(c, layer(i).surface.terms, layerNormal(i, q));
            c = c + (lit - c) * weight;
        }
        return glm::vec4(c * a, a);
    }

    LayerResult integrateCloud(std::size_t i, const Segment& s) const {
        LayerResult result;
        const float len = s.t1 - s.t0;
        const int n = std::min(sampleCount(len, step()), kMaxSamplesPerRay);
        glm::vec3 sum(0.0f);
        float transmittance = 1.0f;
        for (int k = 0; k < n && transmittance > 1.0f - kCloudOpaque; ++k) {
            const float w = k == n - 1 ? len - static_cast<float>(n - 1) * step() : step();
            const float t = s.t0 + static_cast<float>(k) * step() + 0.5f * w;
            const glm::vec4 c = cloudSample(i, s, t, w);
            sum += transmittance * glm::vec3(c);
            transmittance *= 1.0f - c.a;
        }
        const float alpha = 1.0f - transmittance;
        if (alpha > 0.0f) {
            result.contributes = true;
            result.rgba = glm::vec4(sum / alpha, alpha);
        }
        return result;
    }

    LayerResult integrateInterleavedClouds(float tStart, float tEnd) const {
        LayerResult result;
        std::vector<Segment> segments(p.frame.layers.size());
        std::vector<char> present(p.frame.layers.size(), 0);
        float t0 = std::numeric_limits<float>::max(), t1 = -std::numeric_limits<float>::max();
        for (std::size_t i = 0; i < p.frame.layers.size(); ++i) {
            present[i] = layer(i).drawn && traits(layer(i).mode).unbounded == UnboundedKernel::Cloud &&
                         layerSegmentFrom(i, tStart, tEnd, segments[i]);
            if (present[i]) {
                t0 = std::min(t0, segments[i].t0);
                t1 = std::max(t1, segments[i].t1);
            }
        }
        if (!(t1 > t0)) return result;
        const float len = t1 - t0;
        const int n = std::min(sampleCount(len, step()), kMaxSamplesPerRay);
        // The clouds, in the scene's order, combined at every sample by their operators.
        std::vector<std::size_t> clouds;
        std::vector<RgbaOperator> ops;
        for (std::size_t i = 0; i < segments.size(); ++i) {
            if (!layer(i).drawn || traits(layer(i).mode).unbounded != UnboundedKernel::Cloud) continue;
            clouds.push_back(i);
            ops.push_back(layer(i).rgbaOperator);
        }
        const std::vector<std::size_t> order = compositionOrder(ops);
        glm::vec3 sum(0.0f);
        float transmittance = 1.0f;
        for (int k = 0; k < n && transmittance > 1.0f - kCloudOpaque; ++k) {
            const float w = k == n - 1 ? len - static_cast<float>(n - 1) * step() : step();
            const float t = t0 + static_cast<float>(k) * step() + 0.5f * w;
            RgbaStack stack;
            for (std::size_t c : order) {
                const std::size_t i = clouds[c];
                // A cloud absent here is transparent here: a Porter-Duff operator still applies.
                const bool inside = present[i] && t >= segments[i].t0 && t <= segments[i].t1;
                const glm::vec4 sample = inside ? cloudSample(i, segments[i], t, w) : glm::vec4(0.0f);
                stack.add(ops[c], glm::vec3(sample), sample.a);
            }
            const float a = stack.alpha();
            if (a <= 0.0f) continue;
            sum += transmittance * (stack.weighted / stack.alphaSum) * a;
            transmittance *= stack.keep;
        }
        const float alpha = 1.0f - transmittance;
        if (alpha > 0.0f) {
            result.contributes = true;
            result.rgba = glm::vec4(sum / alpha, alpha);
        }
        return result;
    }
};

/// True if layer @p l is composited with the other clouds sample by sample (interleaved compositing).
bool interleavedCloud(const FrameSetup& frame, const LayerSetup& l) {
    return frame.compositing == Compositing::Interleaved && traits(l.mode).unbounded == UnboundedKernel::Cloud;
}

}  // namespace

ReferenceRenderer::LayerResult ReferenceRenderer::integrateLayer(const Prepared& p, std::size_t index,
                                                                  const glm::vec3& d, float tEnd, float tStart) {
    const RayContext ray{p, p.frame.rays.eye, d};
    const LayerSetup& l = ray.layer(index);
    const UnboundedKernel kernel = traits(l.mode).unbounded;
    Segment s;
    if (kernel == UnboundedKernel::None || !ray.layerSegmentFrom(index, tStart, tEnd, s)) return {};
    switch (kernel) {
        case UnboundedKernel::None: return {};
        case UnboundedKernel::AlongRay: return ray.integrateAlongRay(index, s);
        case UnboundedKernel::TransparentSurfaces: return ray.transparentSurfaces(index, s, l.surface);
        case UnboundedKernel::Cloud: return ray.integrateCloud(index, s);
    }
    return {};
}

ReferenceRenderer::BoundedHit ReferenceRenderer::boundedHit(const Prepared& p, std::size_t index,
                                                             const glm::vec3& d, float tEnd, bool refine) {
    const RayContext ray{p, p.frame.rays.eye, d};
    const LayerSetup& l = ray.layer(index);
    const BoundedKernel kernel = traits(l.mode).bounded;
    Segment s;
    if (kernel == BoundedKernel::None || !ray.layerSegment(index, tEnd, s)) return {};
    const SurfaceSetup* surfaceOf = nullptr;
    switch (kernel) {
        case BoundedKernel::None: return {};
        case BoundedKernel::CutPlanes: return ray.crossSectionHit(index, s);
        case BoundedKernel::SurfaceCrossing: surfaceOf = &l.surface; break;
        case BoundedKernel::OpaqueSurfaceCrossing: surfaceOf = &l.opaqueSurface; break;
    }
    const SurfaceSetup& surface = *surfaceOf;
    BoundedHit hit;
    float t = 0.0f;
    if (!ray.firstRisingCrossing(index, s, surface.threshold, refine, t)) return hit;
    const glm::vec3 q = s.origin + t * s.direction;
    hit.hit = true;
    hit.distance = t;
    hit.value = ray.sampleLayer(index, q);
    hit.normal = ray.layerNormal(index, q);
    hit.colour = ray.contourOver(index, ray.shadeSurface(surface.colour, surface.terms, hit.normal), p.frame.rays.eye + t * d, t, hit.normal);
    return hit;
}

ReferenceRenderer::LayerResult ReferenceRenderer::interleavedClouds(const Prepared& p, const glm::vec3& d, float tEnd, float tStart) {
    return RayContext{p, p.frame.rays.eye, d}.integrateInterleavedClouds(tStart, tEnd);
}

ReferenceRenderer::PixelResult ReferenceRenderer::tracePixel(const Prepared& p, float fragX, float fragY) {
    // Mirrors main() in shaders/raycast.frag.
    const glm::vec3 d = p.frame.rays.direction(fragX, fragY);
    const MeshHit mesh = traceMesh(p, d);
    float tEnd = mesh.distance;
    glm::vec3 behind = mesh.colour;
    for (std::size_t i = 0; i < p.frame.layers.size(); ++i) {
        if (!p.frame.layers[i].drawn || !isBounded(p.frame.layers[i].mode)) continue;
        const BoundedHit hit = boundedHit(p, i, d, tEnd);
        if (hit.hit && hit.distance < tEnd) {
            tEnd = hit.distance;
            behind = hit.colour;
        }
    }
    const std::vector<TranslucentHit> surfaces = translucentHits(p, d, mesh.distance);
    // Front to back: segment k ends at translucent surface k; along-ray projections have no depth
    // and merge into the first segment over the whole ray.
    glm::vec3 colour(0.0f);
    float transmittance = 1.0f, tStart = 0.0f;
    for (std::size_t k = 0; k <= surfaces.size(); ++k) {
        const bool surface = k < surfaces.size() && surfaces[k].distance < tEnd;
        const float tStop = surface ? surfaces[k].distance : tEnd;
        // Each contribution, in the scene's order, with its operator (the interleaved clouds: one,
        // merged where the first of them is); combined bottom to top (compositionOrder).
        std::vector<LayerResult> contributions;
        std::vector<RgbaOperator> ops;
        bool interleavedAdded = false;
        for (std::size_t i = 0; i < p.frame.layers.size(); ++i) {
            const LayerSetup& l = p.frame.layers[i];
            const UnboundedKernel kernel = traits(l.mode).unbounded;
            if (!l.drawn || kernel == UnboundedKernel::None) continue;
            if (interleavedCloud(p.frame, l)) {
                if (interleavedAdded) continue;
                interleavedAdded = true;
                contributions.push_back(interleavedClouds(p, d, tStop, tStart));
                ops.push_back(RgbaOperator::Merge);
                continue;
            }
            if (kernel == UnboundedKernel::AlongRay) {
                contributions.push_back(k == 0 ? integrateLayer(p, i, d, tEnd) : LayerResult{});
            } else {
                contributions.push_back(integrateLayer(p, i, d, tStop, tStart));
            }
            ops.push_back(l.rgbaOperator);
        }
        RgbaStack stack;
        for (std::size_t c : compositionOrder(ops)) {
            // A layer that misses the segment is transparent there: a Porter-Duff operator still applies.
            const glm::vec4 rgba = contributions[c].contributes ? contributions[c].rgba : glm::vec4(0.0f);
            stack.add(ops[c], glm::vec3(rgba) * rgba.a, rgba.a);
        }
        if (stack.alphaSum > 0.0f) colour += transmittance * stack.alpha() * stack.colour();
        transmittance *= stack.keep;
        if (!surface) break;
        colour += transmittance * surfaces[k].opacity * surfaces[k].colour;
        transmittance *= 1.0f - surfaces[k].opacity;
        tStart = tStop;
    }
    return {colour + transmittance * behind, tEnd};
}

Image ReferenceRenderer::render(const FrameSetup& frame) const {
    const Prepared p = prepare(frame);
    Image image(frame.width, frame.height);
    const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) {
        pool.emplace_back([&, t] {
            for (int row = static_cast<int>(t); row < frame.height; row += static_cast<int>(threads)) {
                const int yGl = frame.height - 1 - row;  // image rows run top to bottom, GL's bottom to top
                for (int x = 0; x < frame.width; ++x) {
                    const glm::vec3 c = tracePixel(p, static_cast<float>(x) + 0.5f, static_cast<float>(yGl) + 0.5f).colour;
                    std::uint8_t* px = image.pixel(x, row);
                    for (int k = 0; k < 3; ++k) {
                        px[k] = static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255.0f));
                    }
                    px[3] = 255;
                }
            }
        });
    }
    for (auto& th : pool) th.join();
    return image;
}

}  // namespace bauvox::render
