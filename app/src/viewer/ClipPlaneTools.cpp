#include "viewer/ClipPlaneTools.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace bauvox::app::clip_tools {

namespace {

glm::dvec3 unit(const glm::dvec3& v) {
    const double n = glm::length(v);
    return n > 0.0 ? v / n : glm::dvec3(1.0, 0.0, 0.0);
}

glm::dvec3 rotate(const glm::dvec3& v, double angle, const glm::dvec3& axis) {
    return glm::dvec3(glm::rotate(glm::dmat4(1.0), angle, axis) * glm::dvec4(v, 0.0));
}

glm::dvec3 centreOf(const Box3& bounds) { return bounds.empty() ? glm::dvec3(0.0) : bounds.center(); }

}  // namespace

ClipPlane facingCamera(const Box3& bounds, const Camera& camera) {
    ClipPlane p;
    p.point = centreOf(bounds);
    p.normal = unit(camera.position - camera.target);
    p.clipsModel = true;
    return p;
}

ClipPlane turn(const ClipPlane& plane, double yawRadians, double pitchRadians, const Camera& camera, const Box3& bounds) {
    ClipPlane out = plane;
    const glm::dvec3 n = unit(plane.normal);
    // Pivot: the point of the plane nearest the scene's centre.
    const glm::dvec3 c = centreOf(bounds);
    const glm::dvec3 pivot = c - glm::dot(c - plane.point, n) * n;
    glm::dvec3 turned = rotate(n, yawRadians, glm::dvec3(0.0, 0.0, 1.0));
    const glm::dvec3 forward = unit(camera.target - camera.position);
    glm::dvec3 right = glm::cross(forward, camera.up);
    if (glm::length(right) > 1e-9) turned = rotate(turned, pitchRadians, glm::normalize(right));
    out.normal = unit(turned);
    out.point = pivot;
    return out;
}

ClipPlane slide(const ClipPlane& plane, double distance) {
    ClipPlane out = plane;
    out.point += unit(plane.normal) * distance;
    return out;
}

ClipPlane alignWithAxis(const ClipPlane& plane, int axis) {
    ClipPlane out = plane;
    glm::dvec3 n(0.0);
    n[axis] = 1.0;
    if (glm::dot(unit(plane.normal), n) > 0.999) n = -n;
    out.normal = n;
    return out;
}

double offset(const ClipPlane& plane) { return glm::dot(unit(plane.normal), plane.point); }

std::pair<double, double> offsetRange(const glm::dvec3& normal, const Box3& bounds) {
    if (bounds.empty()) return {-1.0, 1.0};
    const glm::dvec3 n = unit(normal);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int c = 0; c < 8; ++c) {
        const glm::dvec3 corner{(c & 1) ? bounds.max.x : bounds.min.x, (c & 2) ? bounds.max.y : bounds.min.y,
                                (c & 4) ? bounds.max.z : bounds.min.z};
        lo = std::min(lo, glm::dot(n, corner));
        hi = std::max(hi, glm::dot(n, corner));
    }
    return {lo, hi};
}

ClipPlane withOffset(const ClipPlane& plane, const glm::dvec3& normal, double d) {
    ClipPlane out = plane;
    out.normal = unit(normal);
    // Keep the point as close to where it was as the new plane allows.
    out.point = plane.point + (d - glm::dot(out.normal, plane.point)) * out.normal;
    return out;
}

std::vector<glm::dvec3> sectionPolygon(const ClipPlane& plane, const Box3& bounds) {
    std::vector<glm::dvec3> points;
    if (bounds.empty()) return points;
    const glm::dvec3 n = unit(plane.normal);
    const double d = glm::dot(n, plane.point);
    const auto corner = [&](int c) {
        return glm::dvec3{(c & 1) ? bounds.max.x : bounds.min.x, (c & 2) ? bounds.max.y : bounds.min.y,
                          (c & 4) ? bounds.max.z : bounds.min.z};
    };
    // The 12 edges of the box join corners that differ in one bit.
    for (int a = 0; a < 8; ++a) {
        for (int bit : {1, 2, 4}) {
            const int b = a | bit;
            if (b == a) continue;
            const glm::dvec3 p = corner(a), q = corner(b);
            const double fp = glm::dot(n, p) - d, fq = glm::dot(n, q) - d;
            if ((fp < 0.0) == (fq < 0.0) || fp == fq) continue;
            points.push_back(p + (q - p) * (fp / (fp - fq)));
        }
    }
    if (points.size() < 3) return {};
    glm::dvec3 centre(0.0);
    for (const auto& p : points) centre += p;
    centre /= static_cast<double>(points.size());
    const glm::dvec3 u = unit(points[0] - centre);
    const glm::dvec3 v = glm::cross(n, u);
    std::sort(points.begin(), points.end(), [&](const glm::dvec3& a, const glm::dvec3& b) {
        return std::atan2(glm::dot(a - centre, v), glm::dot(a - centre, u)) < std::atan2(glm::dot(b - centre, v), glm::dot(b - centre, u));
    });
    return points;
}

}  // namespace bauvox::app::clip_tools
