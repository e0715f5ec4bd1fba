#include "bauvox/render/ReferenceRenderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <thread>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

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

bool hitsBox(const Aabb& box, const glm::vec3& o, const glm::vec3& inv, float tMax) {
    const glm::vec3 a = (box.lo - o) * inv, b = (box.hi - o) * inv;
    const glm::vec3 mn = glm::min(a, b), mx = glm::max(a, b);
    const float t0 = std::max(std::max(mn.x, mn.y), std::max(mn.z, 0.0f));
    const float t1 = std::min(std::min(mx.x, mx.y), std::min(mx.z, tMax));
    return t0 <= t1;
}

}  // namespace

void Prepared::buildHierarchy() {
    triangles.clear();
    if (!mesh) return;
    for (std::size_t partIndex = 0; partIndex < mesh->parts.size(); ++partIndex) {
        const MeshPart& part = mesh->parts[partIndex];
        if (partIndex >= frame.partVisible.size() || !frame.partVisible[partIndex]) continue;
        for (std::uint32_t i = part.firstIndex; i < part.firstIndex + part.indexCount; i += 3) {
            const std::uint32_t a = mesh->indices[i], b = mesh->indices[i + 1], c = mesh->indices[i + 2];
            // See-through surfaces (glazing) are not drawn and do not end rays, as in the GL mesh pass.
            const float alpha = (mesh->colours[a].a + mesh->colours[b].a + mesh->colours[c].a) / 3.0f;
            if (alpha < Mesh::kSeeThroughOpacity) continue;
            triangles.push_back({a, b, c});
        }
    }
    nodes.clear();
    if (triangles.empty()) return;
    std::vector<glm::vec3> centroid(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const auto& tri = triangles[t];
        centroid[t] = (mesh->positions[tri[0]] + mesh->positions[tri[1]] + mesh->positions[tri[2]]) / 3.0f;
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
            for (int k = 0; k < 3; ++k) bounds.extend(mesh->positions[tri[static_cast<std::size_t>(k)]]);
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
    std::vector<std::array<std::uint32_t, 3>> sorted(triangles.size());
    for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = triangles[order[i]];
    triangles = std::move(sorted);
}

ReferenceRenderer::MeshHit ReferenceRenderer::traceMesh(const Prepared& p, const glm::vec3& d) {
    MeshHit result;
    result.colour = p.frame.background;
    if (p.nodes.empty()) return result;
    const glm::vec3 o = p.frame.rays.eye;
    const glm::vec3 inv = 1.0f / safeDirection(d);
    // GL clips geometry outside [near, far] in eye depth; eye depth = t * cos(angle to the view axis).
    const float cosine = glm::dot(d, p.frame.rays.forward);
    const float tNear = static_cast<float>(p.frame.camera.nearPlane) / cosine;
    float best = static_cast<float>(p.frame.camera.farPlane) / cosine;
    std::size_t bestTriangle = 0;
    float bestU = 0, bestV = 0;
    bool found = false;

    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Prepared::Node& node = p.nodes[stack[--top]];
        if (!hitsBox({node.lo, node.hi}, o, inv, best)) continue;
        if (node.count == 0) {
            stack[top++] = node.first;
            stack[top++] = node.first + 1;
            continue;
        }
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
            const auto& tri = p.triangles[i];
            const glm::vec3& a = p.mesh->positions[tri[0]];
            const glm::vec3 e1 = p.mesh->positions[tri[1]] - a, e2 = p.mesh->positions[tri[2]] - a;
            // Möller-Trumbore.
            const glm::vec3 q = glm::cross(d, e2);
            const float det = glm::dot(e1, q);
            if (std::abs(det) < 1e-20f) continue;
            const float invDet = 1.0f / det;
            const glm::vec3 s = o - a;
            const float u = glm::dot(s, q) * invDet;
            if (u < 0.0f || u > 1.0f) continue;
            const glm::vec3 r = glm::cross(s, e1);
            const float v = glm::dot(d, r) * invDet;
            if (v < 0.0f || u + v > 1.0f) continue;
            const float t = glm::dot(e2, r) * invDet;
            if (t > tNear && t < best) {
                best = t;
                bestTriangle = i;
                bestU = u;
                bestV = v;
                found = true;
            }
        }
    }
    if (!found) return result;

    const auto& tri = p.triangles[bestTriangle];
    const float w = 1.0f - bestU - bestV;
    glm::vec3 n = glm::normalize(w * p.mesh->normals[tri[0]] + bestU * p.mesh->normals[tri[1]] + bestV * p.mesh->normals[tri[2]]);
    const glm::vec3 albedo = glm::vec3(w * p.mesh->colours[tri[0]] + bestU * p.mesh->colours[tri[1]] + bestV * p.mesh->colours[tri[2]]);
    // Same lighting as shaders/mesh.frag: two-sided Lambert plus ambient.
    if (glm::dot(n, d) > 0.0f) n = -n;
    const MeshLighting& l = p.frame.lighting;
    const glm::vec3 towardsLight = l.headlight ? -d : l.towardsLight;
    const float lambert = std::max(glm::dot(n, towardsLight), 0.0f);
    result.hit = true;
    result.distance = best;
    result.colour = glm::clamp(albedo * (l.ambient + l.diffuse * lambert), 0.0f, 1.0f);
    return result;
}

// ------------------------------------------------------------------ volumes

Prepared ReferenceRenderer::prepare(const FrameSetup& frame) {
    Prepared p;
    p.frame = frame;
    p.mesh = frame.mesh;
    p.buildHierarchy();
    for (const LayerSetup& layer : frame.layers) {
        const Volume& v = *layer.volume;
        std::vector<float> values(static_cast<std::size_t>(v.voxelCount()));
        visitScalarType(v.scalarType(), [&]<class T>(T) {
            const auto src = v.values<T>(layer.timeStep);
            for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(src[i]);
        });
        p.voxels.push_back(std::move(values));
    }
    return p;
}

namespace {

/// Trilinear interpolation at continuous index @p q (inside [0, dims - 1]); samples at integer indices.
float sampleTrilinear(const std::vector<float>& v, const glm::vec3& dims, glm::vec3 q) {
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
    const float c00 = at(x0, y0, z0) * (1 - fx) + at(x1, y0, z0) * fx;
    const float c10 = at(x0, y1, z0) * (1 - fx) + at(x1, y1, z0) * fx;
    const float c01 = at(x0, y0, z1) * (1 - fx) + at(x1, y0, z1) * fx;
    const float c11 = at(x0, y1, z1) * (1 - fx) + at(x1, y1, z1) * fx;
    const float c0 = c00 * (1 - fy) + c10 * fy;
    const float c1 = c01 * (1 - fy) + c11 * fy;
    return c0 * (1 - fz) + c1 * fz;
}

}  // namespace

ReferenceRenderer::LayerResult ReferenceRenderer::integrateLayer(const Prepared& p, std::size_t index,
                                                                  const glm::vec3& d, float tEnd) {
    // Mirrors shaders/raycast/layers.glsl (layerSegment) and shaders/modes/*.glsl.
    LayerResult result;
    const LayerSetup& layer = p.frame.layers[index];
    const glm::vec3 o = glm::vec3(layer.buildingToIndex * glm::vec4(p.frame.rays.eye, 1.0f));
    const glm::vec3 di = glm::mat3(layer.buildingToIndex) * d;
    float t0 = 0, t1 = 0;
    intersectBox(o, di, glm::vec3(0.0f), layer.dims - 1.0f, t0, t1);
    t0 = std::max(t0, 0.0f);
    t1 = std::min(t1, tEnd);
    if (!(t1 > t0)) return result;

    const float step = p.frame.stepSize;
    const float length = t1 - t0;
    const int n = std::min(sampleCount(length, step), kMaxSamplesPerRay);
    float sum = 0.0f, weightSum = 0.0f;
    float extreme = layer.mode == RenderMode::Minimum ? std::numeric_limits<float>::infinity()
                                                      : -std::numeric_limits<float>::infinity();
    for (int k = 0; k < n; ++k) {
        const bool last = k == n - 1;
        const float w = last ? length - static_cast<float>(n - 1) * step : step;
        const float t = t0 + static_cast<float>(k) * step + 0.5f * w;
        const float value = sampleTrilinear(p.voxels[index], layer.dims, o + t * di);
        if (std::isnan(value)) continue;  // NaN: no data here
        sum += value * w;
        weightSum += w;
        extreme = layer.mode == RenderMode::Minimum ? std::min(extreme, value) : std::max(extreme, value);
    }
    if (!(weightSum > 0.0f)) return result;
    switch (layer.mode) {
        case RenderMode::Accumulation: result.value = sum * layer.accumulationScale; break;
        case RenderMode::Average: result.value = sum / weightSum; break;
        default: result.value = extreme; break;
    }
    const float x = (result.value - layer.rangeMin) / (layer.rangeMax - layer.rangeMin);
    result.rgba = lookupTransfer(layer.transferTable, x);
    result.contributes = true;
    return result;
}

glm::vec3 ReferenceRenderer::shadePixel(const Prepared& p, float fragX, float fragY) {
    const glm::vec3 d = p.frame.rays.direction(fragX, fragY);
    const MeshHit mesh = traceMesh(p, d);
    // Unbounded layers, each integrated up to the mesh, combined by VoluViz's merge operator:
    // A = 1 - prod(1 - a_i), C = sum(c_i a_i) / sum(a_i), then C over what lies behind.
    glm::vec3 weighted(0.0f);
    float alphaSum = 0.0f, transmittance = 1.0f;
    for (std::size_t i = 0; i < p.frame.layers.size(); ++i) {
        const LayerResult r = integrateLayer(p, i, d, mesh.distance);
        if (!r.contributes) continue;
        weighted += glm::vec3(r.rgba) * r.rgba.a;
        alphaSum += r.rgba.a;
        transmittance *= 1.0f - r.rgba.a;
    }
    const float alpha = 1.0f - transmittance;
    const glm::vec3 colour = alphaSum > 0.0f ? weighted / alphaSum : glm::vec3(0.0f);
    return colour * alpha + mesh.colour * (1.0f - alpha);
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
                    const glm::vec3 c = shadePixel(p, static_cast<float>(x) + 0.5f, static_cast<float>(yGl) + 0.5f);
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
