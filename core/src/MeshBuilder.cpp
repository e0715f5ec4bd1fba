#include "bauvox/core/MeshBuilder.hpp"

#include <cassert>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace bauvox {

void MeshBuilder::beginPart(std::string name, const glm::vec4& colour, std::string type, std::string predefinedType) {
    MeshPart part;
    part.id = name;
    part.name = std::move(name);
    part.type = std::move(type);
    part.predefinedType = std::move(predefinedType);
    part.colour = colour;
    part.firstIndex = static_cast<std::uint32_t>(mesh_.indices.size());
    mesh_.parts.push_back(std::move(part));
}

std::uint32_t MeshBuilder::vertex(const glm::vec3& p, const glm::vec3& n) {
    assert(!mesh_.parts.empty() && "call beginPart() before adding shapes");
    mesh_.positions.push_back(p);
    mesh_.normals.push_back(n);
    mesh_.colours.push_back(mesh_.parts.back().colour);
    return static_cast<std::uint32_t>(mesh_.positions.size() - 1);
}

void MeshBuilder::triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    mesh_.indices.insert(mesh_.indices.end(), {a, b, c});
    mesh_.parts.back().indexCount += 3;
}

void MeshBuilder::addQuad(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d) {
    const glm::vec3 n = glm::normalize(glm::cross(b - a, d - a));
    const std::uint32_t ia = vertex(a, n), ib = vertex(b, n), ic = vertex(c, n), id = vertex(d, n);
    triangle(ia, ib, ic);
    triangle(ia, ic, id);
}

void MeshBuilder::addTriangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    triangle(vertex(a, n), vertex(b, n), vertex(c, n));
}

void MeshBuilder::addBox(const glm::vec3& lo, const glm::vec3& hi) {
    const glm::vec3 p[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                            {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    addQuad(p[0], p[3], p[2], p[1]);  // bottom (-z)
    addQuad(p[4], p[5], p[6], p[7]);  // top (+z)
    addQuad(p[0], p[1], p[5], p[4]);  // front (-y)
    addQuad(p[2], p[3], p[7], p[6]);  // back (+y)
    addQuad(p[1], p[2], p[6], p[5]);  // right (+x)
    addQuad(p[3], p[0], p[4], p[7]);  // left (-x)
}

void MeshBuilder::addCylinder(const glm::vec3& a, const glm::vec3& b, float radius, int segments) {
    assert(segments >= 3);
    const glm::vec3 axis = glm::normalize(b - a);
    const glm::vec3 helper = std::abs(axis.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0);
    const glm::vec3 u = glm::normalize(glm::cross(axis, helper));
    const glm::vec3 v = glm::cross(axis, u);
    const float step = 2.0f * std::numbers::pi_v<float> / static_cast<float>(segments);
    const std::uint32_t capA = vertex(a, -axis), capB = vertex(b, axis);
    for (int s = 0; s < segments; ++s) {
        const float t0 = step * static_cast<float>(s), t1 = step * static_cast<float>(s + 1);
        const glm::vec3 n0 = std::cos(t0) * u + std::sin(t0) * v;
        const glm::vec3 n1 = std::cos(t1) * u + std::sin(t1) * v;
        const std::uint32_t a0 = vertex(a + radius * n0, n0), a1 = vertex(a + radius * n1, n1);
        const std::uint32_t b0 = vertex(b + radius * n0, n0), b1 = vertex(b + radius * n1, n1);
        triangle(a0, a1, b1);
        triangle(a0, b1, b0);
        const std::uint32_t ca0 = vertex(a + radius * n0, -axis), ca1 = vertex(a + radius * n1, -axis);
        const std::uint32_t cb0 = vertex(b + radius * n0, axis), cb1 = vertex(b + radius * n1, axis);
        triangle(capA, ca1, ca0);
        triangle(capB, cb0, cb1);
    }
}

void MeshBuilder::addSphere(const glm::vec3& centre, float radius, int segments, int rings) {
    addEllipsoid(centre, glm::vec3(radius), segments, rings);
}

void MeshBuilder::addEllipsoid(const glm::vec3& centre, const glm::vec3& radii, int segments, int rings) {
    assert(segments >= 3 && rings >= 2);
    const float pi = std::numbers::pi_v<float>;
    const std::uint32_t first = static_cast<std::uint32_t>(mesh_.positions.size());
    for (int r = 0; r <= rings; ++r) {
        const float theta = pi * static_cast<float>(r) / static_cast<float>(rings);
        for (int s = 0; s <= segments; ++s) {
            const float phi = 2.0f * pi * static_cast<float>(s) / static_cast<float>(segments);
            const glm::vec3 unit{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
            // The normal of an ellipsoid at p is proportional to p / radii^2.
            vertex(centre + unit * radii, glm::normalize(unit / radii));
        }
    }
    const auto at = [&](int r, int s) { return first + static_cast<std::uint32_t>(r * (segments + 1) + s); };
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            if (r != 0) triangle(at(r, s), at(r + 1, s), at(r, s + 1));
            if (r != rings - 1) triangle(at(r, s + 1), at(r + 1, s), at(r + 1, s + 1));
        }
    }
}

Mesh MeshBuilder::build() const {
    mesh_.validate();
    return mesh_;
}

}  // namespace bauvox
