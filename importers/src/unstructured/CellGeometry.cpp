#include "CellGeometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "bauvox/core/Error.hpp"

namespace bauvox::importers::detail {

namespace {

/// Parametric tolerance: samples this far outside a cell (relative to its size) still count as in
/// it, so samples on shared and outer faces are never lost to rounding, including the rounding of
/// coordinates stored as float32 (most VTK files): 6e-8 relative to the coordinate, which is many
/// cell sizes from the origin.
constexpr double kTolerance = 1e-6;

double det(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) { return glm::dot(a, glm::cross(b, c)); }

/// Barycentric coordinates of @p p in the tetrahedron (a, b, c, d); false when it is degenerate.
bool barycentric(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d, const glm::dvec3& p,
                 std::array<double, 4>& out) {
    const glm::dvec3 e1 = b - a, e2 = c - a, e3 = d - a;
    const double volume = det(e1, e2, e3);
    const double scale = glm::length(e1) * glm::length(e2) * glm::length(e3);
    if (!(std::abs(volume) > 1e-12 * scale)) return false;
    const glm::dvec3 q = p - a;
    out[1] = det(q, e2, e3) / volume;
    out[2] = det(e1, q, e3) / volume;
    out[3] = det(e1, e2, q) / volume;
    out[0] = 1.0 - out[1] - out[2] - out[3];
    return true;
}

/// True if @p p lies on the planar (or nearly planar) polygon @p ids within @p tolerance (a
/// distance): near its plane, and on an edge or inside by the polygon's winding number there.
bool onFace(const glm::dvec3& p, const std::vector<glm::dvec3>& pts, const std::uint64_t* ids, std::size_t n, double tolerance) {
    glm::dvec3 normal(0.0), centre(0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3& a = pts[ids[i]];
        const glm::dvec3& b = pts[ids[(i + 1) % n]];
        normal += glm::cross(a, b);  // Newell's normal
        centre += a / static_cast<double>(n);
    }
    const double length = glm::length(normal);
    if (!(length > 0.0)) return false;
    normal /= length;
    if (std::abs(glm::dot(p - centre, normal)) > tolerance) return false;
    double angle = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3 a = pts[ids[i]] - p, b = pts[ids[(i + 1) % n]] - p;
        const glm::dvec3 edge = b - a;
        const double t = std::clamp(-glm::dot(a, edge) / std::max(glm::dot(edge, edge), 1e-300), 0.0, 1.0);
        if (glm::length(a + t * edge) <= tolerance) return true;
        angle += std::atan2(glm::dot(glm::cross(a, b), normal), glm::dot(a, b));
    }
    return std::abs(angle) > std::numbers::pi;
}

bool allInside(const std::array<double, 4>& b) {
    return b[0] >= -kTolerance && b[1] >= -kTolerance && b[2] >= -kTolerance && b[3] >= -kTolerance;
}

/// Shape functions (VTK's) and their derivatives at parametric (r, s, t).
struct Shape {
    int count = 0;
    std::array<double, 8> n{};
    std::array<glm::dvec3, 8> dn{};
};

void hexShape(const glm::dvec3& q, Shape& s) {
    const double r = q.x, t = q.y, u = q.z;  // (r, s, t) in VTK's naming
    const double rm = 1 - r, tm = 1 - t, um = 1 - u;
    s.count = 8;
    s.n = {rm * tm * um, r * tm * um, r * t * um, rm * t * um, rm * tm * u, r * tm * u, r * t * u, rm * t * u};
    s.dn = {glm::dvec3(-tm * um, -rm * um, -rm * tm), glm::dvec3(tm * um, -r * um, -r * tm), glm::dvec3(t * um, r * um, -r * t),
            glm::dvec3(-t * um, rm * um, -rm * t),    glm::dvec3(-tm * u, -rm * u, rm * tm), glm::dvec3(tm * u, -r * u, r * tm),
            glm::dvec3(t * u, r * u, r * t),          glm::dvec3(-t * u, rm * u, rm * t)};
}

void wedgeShape(const glm::dvec3& q, Shape& s) {
    const double r = q.x, t = q.y, u = q.z;
    const double w = 1 - r - t, um = 1 - u;
    s.count = 6;
    s.n = {w * um, r * um, t * um, w * u, r * u, t * u, 0, 0};
    s.dn = {glm::dvec3(-um, -um, -w), glm::dvec3(um, 0, -r), glm::dvec3(0, um, -t),
            glm::dvec3(-u, -u, w),    glm::dvec3(u, 0, r),   glm::dvec3(0, u, t), glm::dvec3(0), glm::dvec3(0)};
}

/// Signed solid angle of the triangle (a, b, c) seen from the origin (Van Oosterom and Strackee).
double solidAngle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double num = det(a, b, c);
    // In the triangle's plane the angle is 0 or +-2 pi with no defined sign: callers test surface
    // points separately, so count it as 0.
    if (std::abs(num) <= 1e-12 * la * lb * lc) return 0.0;
    const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
    return 2.0 * std::atan2(num, den);
}

}  // namespace

CellGeometry::CellGeometry(const UnstructuredMesh& mesh)
    : mesh_(mesh), bounds_(mesh.cellCount()), flip_(mesh.polyFaces.size(), 0), star_(mesh.cellCount(), 0) {
    for (std::uint64_t c = 0; c < mesh.cellCount(); ++c) {
        Box3 box;
        for (std::uint64_t i = mesh.cellOffsets[c]; i < mesh.cellOffsets[c + 1]; ++i) box.extend(mesh.points[mesh.cellPoints[i]]);
        const glm::dvec3 pad(1e-5 * std::max({box.size().x, box.size().y, box.size().z}) + 1e-12);
        bounds_[c] = {box.min - pad, box.max + pad};
        if (mesh.shapes[c] == CellShape::Polyhedron) orientPolyhedron(c);
    }
}

void CellGeometry::orientPolyhedron(std::uint64_t cell) {
    const UnstructuredMesh& m = mesh_;
    const std::uint64_t f0 = m.polyFaceOffsets[cell], f1 = m.polyFaceOffsets[cell + 1];
    const std::size_t faces = static_cast<std::size_t>(f1 - f0);
    auto facePoints = [&](std::size_t f) {
        const std::uint64_t face = m.polyFaces[f0 + f];
        return std::pair{m.facePoints.data() + m.faceOffsets[face], static_cast<std::size_t>(m.faceOffsets[face + 1] - m.faceOffsets[face])};
    };
    // Edges with the face that uses them and its direction; every edge must be used exactly twice.
    struct Edge {
        std::uint64_t lo, hi;
        std::size_t face;
        bool forward;
    };
    std::vector<Edge> edges;
    for (std::size_t f = 0; f < faces; ++f) {
        const auto [ids, n] = facePoints(f);
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint64_t a = ids[i], b = ids[(i + 1) % n];
            edges.push_back({std::min(a, b), std::max(a, b), f, a < b});
        }
    }
    std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return std::tie(x.lo, x.hi) < std::tie(y.lo, y.hi); });
    for (std::size_t e = 0; e < edges.size(); e += 2) {
        if (e + 1 >= edges.size() || edges[e].lo != edges[e + 1].lo || edges[e].hi != edges[e + 1].hi ||
            (e + 2 < edges.size() && edges[e + 2].lo == edges[e].lo && edges[e + 2].hi == edges[e].hi)) {
            throw Error("cell " + std::to_string(cell) + ": the polyhedron is not closed (edge " + std::to_string(edges[e].lo) + "-" +
                        std::to_string(edges[e].hi) + " is not shared by exactly two faces)");
        }
    }
    // Flood the orientation across shared edges: neighbours must run the edge in opposite directions.
    std::vector<int> flip(faces, -1);
    std::vector<std::size_t> stack;
    for (std::size_t start = 0; start < faces; ++start) {
        if (flip[start] >= 0) continue;
        flip[start] = 0;
        stack.push_back(start);
        while (!stack.empty()) {
            const std::size_t f = stack.back();
            stack.pop_back();
            for (std::size_t e = 0; e < edges.size(); e += 2) {
                const Edge* mine = edges[e].face == f ? &edges[e] : edges[e + 1].face == f ? &edges[e + 1] : nullptr;
                if (!mine) continue;
                const Edge& other = mine == &edges[e] ? edges[e + 1] : edges[e];
                const bool mineForward = mine->forward != (flip[f] == 1);
                const int wanted = (other.forward == mineForward) ? 1 : 0;
                if (flip[other.face] < 0) {
                    flip[other.face] = wanted;
                    stack.push_back(other.face);
                }
            }
        }
    }
    // Outward: the signed volume of the fan from the point mean is positive; star-shaped when every
    // tetrahedron of the fan has non-negative volume.
    glm::dvec3 centre(0.0);
    for (std::uint64_t i = m.cellOffsets[cell]; i < m.cellOffsets[cell + 1]; ++i) centre += m.points[m.cellPoints[i]];
    centre /= static_cast<double>(m.cellOffsets[cell + 1] - m.cellOffsets[cell]);
    double volume = 0.0, scale = 0.0;
    std::vector<double> tetVolumes;
    for (std::size_t f = 0; f < faces; ++f) {
        const auto [ids, n] = facePoints(f);
        glm::dvec3 fc(0.0);
        for (std::size_t i = 0; i < n; ++i) fc += m.points[ids[i]];
        fc /= static_cast<double>(n);
        for (std::size_t i = 0; i < n; ++i) {
            glm::dvec3 a = m.points[ids[i]], b = m.points[ids[(i + 1) % n]];
            if (flip[f]) std::swap(a, b);
            const double v = det(fc - centre, a - fc, b - fc);
            tetVolumes.push_back(v);
            volume += v;
            scale = std::max(scale, glm::length(a - centre));
        }
    }
    if (!(std::abs(volume) > 1e-12 * scale * scale * scale)) throw Error("cell " + std::to_string(cell) + ": degenerate polyhedron (no volume)");
    const bool inward = volume < 0.0;
    bool star = true;
    for (const double v : tetVolumes) star = star && (inward ? -v : v) >= -1e-12 * scale * scale * scale;
    for (std::size_t f = 0; f < faces; ++f) flip_[f0 + f] = static_cast<std::uint8_t>((flip[f] == 1) != inward);
    star_[cell] = star;
}

bool CellGeometry::locate(std::uint64_t cell, const glm::dvec3& p, PointWeights& weights) const {
    weights.clear();
    const std::uint64_t* ids = mesh_.cellPoints.data() + mesh_.cellOffsets[cell];
    switch (mesh_.shapes[cell]) {
    case CellShape::Tetra: return locateTetra(p, ids, weights);
    case CellShape::Pyramid: {
        // Two tetrahedra split along the base diagonal 0-2: exact for a planar base.
        const std::array<std::uint64_t, 4> first{ids[0], ids[1], ids[2], ids[4]}, second{ids[0], ids[2], ids[3], ids[4]};
        return locateTetra(p, first.data(), weights) || locateTetra(p, second.data(), weights);
    }
    case CellShape::Hexahedron:
    case CellShape::Wedge: return locateIsoparametric(cell, p, weights);
    case CellShape::Polyhedron: return locatePolyhedron(cell, p, weights);
    }
    return false;
}

bool CellGeometry::locateTetra(const glm::dvec3& p, const std::uint64_t* ids, PointWeights& weights) const {
    const auto& pts = mesh_.points;
    std::array<double, 4> b{};
    if (!barycentric(pts[ids[0]], pts[ids[1]], pts[ids[2]], pts[ids[3]], p, b) || !allInside(b)) return false;
    weights.clear();
    for (int i = 0; i < 4; ++i) weights.add(ids[i], b[static_cast<std::size_t>(i)]);
    return true;
}

bool CellGeometry::locateIsoparametric(std::uint64_t cell, const glm::dvec3& p, PointWeights& weights) const {
    const bool hex = mesh_.shapes[cell] == CellShape::Hexahedron;
    const std::uint64_t* ids = mesh_.cellPoints.data() + mesh_.cellOffsets[cell];
    glm::dvec3 q = hex ? glm::dvec3(0.5) : glm::dvec3(1.0 / 3.0, 1.0 / 3.0, 0.5);
    Shape s;
    bool converged = false;
    for (int iteration = 0; iteration < 30; ++iteration) {
        if (hex) hexShape(q, s);
        else wedgeShape(q, s);
        glm::dvec3 x(0.0);
        glm::dmat3 jacobian(0.0);  // columns: dx/dr, dx/ds, dx/dt
        for (int i = 0; i < s.count; ++i) {
            const glm::dvec3& xi = mesh_.points[ids[i]];
            x += s.n[static_cast<std::size_t>(i)] * xi;
            for (int k = 0; k < 3; ++k) jacobian[k] += s.dn[static_cast<std::size_t>(i)][k] * xi;
        }
        const double d = glm::determinant(jacobian);
        if (!(std::abs(d) > 0.0) || !std::isfinite(d)) return false;
        const glm::dvec3 step = glm::inverse(jacobian) * (x - p);
        q -= step;
        if (!(std::abs(q.x) < 10 && std::abs(q.y) < 10 && std::abs(q.z) < 10)) return false;  // diverging: far outside
        if (std::max({std::abs(step.x), std::abs(step.y), std::abs(step.z)}) < 1e-13) {
            converged = true;
            break;
        }
    }
    if (!converged) return false;
    const double lo = -kTolerance, hi = 1.0 + kTolerance;
    if (q.x < lo || q.y < lo || q.z < lo || q.x > hi || q.y > hi || q.z > hi) return false;
    if (!hex && q.x + q.y > hi) return false;
    if (hex) hexShape(q, s);
    else wedgeShape(q, s);
    for (int i = 0; i < s.count; ++i) weights.add(ids[i], s.n[static_cast<std::size_t>(i)]);
    return true;
}

bool CellGeometry::locatePolyhedron(std::uint64_t cell, const glm::dvec3& p, PointWeights& weights) const {
    const UnstructuredMesh& m = mesh_;
    const std::uint64_t c0 = m.cellOffsets[cell], c1 = m.cellOffsets[cell + 1];
    glm::dvec3 centre(0.0);
    for (std::uint64_t i = c0; i < c1; ++i) centre += m.points[m.cellPoints[i]];
    centre /= static_cast<double>(c1 - c0);
    // The fan tetrahedra (point mean, face mean, edge): with value means at the two centres they
    // reproduce linear fields exactly. In a star-shaped cell they tile it, so containment in one of
    // them is containment in the cell; otherwise the winding number decides and the best tetrahedron
    // (largest smallest coordinate) gives the weights.
    bool found = false;
    double best = -std::numeric_limits<double>::infinity();
    std::array<double, 4> bestB{};
    std::uint64_t bestFace = 0, bestA = 0, bestB2 = 0;
    double winding = 0.0;
    // On a convex edge or corner the winding number is below 1/2: surface points count as inside.
    bool onSurface = false;
    const Box3& box = bounds_[cell];
    const double surfaceTolerance = kTolerance * std::max({box.size().x, box.size().y, box.size().z});
    for (std::uint64_t fi = m.polyFaceOffsets[cell]; fi < m.polyFaceOffsets[cell + 1]; ++fi) {
        const std::uint64_t face = m.polyFaces[fi];
        const std::uint64_t* ids = m.facePoints.data() + m.faceOffsets[face];
        const std::size_t n = static_cast<std::size_t>(m.faceOffsets[face + 1] - m.faceOffsets[face]);
        glm::dvec3 fc(0.0);
        for (std::size_t i = 0; i < n; ++i) fc += m.points[ids[i]];
        fc /= static_cast<double>(n);
        if (!star_[cell] && !onSurface) onSurface = onFace(p, m.points, ids, n, surfaceTolerance);
        for (std::size_t i = 0; i < n; ++i) {
            std::uint64_t a = ids[i], b = ids[(i + 1) % n];
            if (flip_[fi]) std::swap(a, b);
            std::array<double, 4> bc{};
            if (!star_[cell]) winding += solidAngle(fc - p, m.points[a] - p, m.points[b] - p);
            if (!barycentric(centre, fc, m.points[a], m.points[b], p, bc)) continue;
            const double smallest = std::min({bc[0], bc[1], bc[2], bc[3]});
            if (smallest > best) {
                best = smallest;
                bestB = bc;
                bestFace = face;
                bestA = a;
                bestB2 = b;
            }
            if (star_[cell] && smallest >= -kTolerance) {
                found = true;
                break;
            }
        }
        if (found) break;
    }
    if (!star_[cell]) found = (onSurface || winding / (4.0 * std::numbers::pi) >= 0.5) && best > -std::numeric_limits<double>::infinity();
    if (!found) return false;
    weights.clear();
    const double cellShare = bestB[0] / static_cast<double>(c1 - c0);
    for (std::uint64_t i = c0; i < c1; ++i) weights.add(m.cellPoints[i], cellShare);
    const std::uint64_t f0 = m.faceOffsets[bestFace], f1 = m.faceOffsets[bestFace + 1];
    const double faceShare = bestB[1] / static_cast<double>(f1 - f0);
    for (std::uint64_t i = f0; i < f1; ++i) weights.add(m.facePoints[i], faceShare);
    weights.add(bestA, bestB[2]);
    weights.add(bestB2, bestB[3]);
    return true;
}

}  // namespace bauvox::importers::detail
