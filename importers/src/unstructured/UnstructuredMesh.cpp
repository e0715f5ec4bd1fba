#include "bauvox/importers/UnstructuredMesh.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace bauvox::importers {

std::string_view cellShapeName(CellShape shape) noexcept {
    switch (shape) {
    case CellShape::Tetra: return "tetra";
    case CellShape::Hexahedron: return "hexahedron";
    case CellShape::Wedge: return "wedge";
    case CellShape::Pyramid: return "pyramid";
    case CellShape::Polyhedron: return "polyhedron";
    }
    return "unknown";
}

namespace {
std::size_t cornerCount(CellShape shape) noexcept {
    switch (shape) {
    case CellShape::Tetra: return 4;
    case CellShape::Hexahedron: return 8;
    case CellShape::Wedge: return 6;
    case CellShape::Pyramid: return 5;
    case CellShape::Polyhedron: return 0;
    }
    return 0;
}
}  // namespace

void UnstructuredMesh::addCell(CellShape shape, std::initializer_list<std::uint64_t> corners) {
    addCell(shape, corners.begin(), corners.size());
}

void UnstructuredMesh::addCell(CellShape shape, const std::uint64_t* corners, std::size_t count) {
    assert(shape != CellShape::Polyhedron && count == cornerCount(shape));
    shapes.push_back(shape);
    cellPoints.insert(cellPoints.end(), corners, corners + count);
    cellOffsets.push_back(cellPoints.size());
    polyFaceOffsets.push_back(polyFaces.size());
}

void UnstructuredMesh::addPolyhedron(const std::vector<std::vector<std::uint64_t>>& faces) {
    shapes.push_back(CellShape::Polyhedron);
    std::vector<std::uint64_t> distinct;
    for (const auto& face : faces) {
        polyFaces.push_back(faceOffsets.size() - 1);
        facePoints.insert(facePoints.end(), face.begin(), face.end());
        faceOffsets.push_back(facePoints.size());
        for (const std::uint64_t id : face) {
            if (std::find(distinct.begin(), distinct.end(), id) == distinct.end()) distinct.push_back(id);
        }
    }
    cellPoints.insert(cellPoints.end(), distinct.begin(), distinct.end());
    cellOffsets.push_back(cellPoints.size());
    polyFaceOffsets.push_back(polyFaces.size());
}

const UnstructuredField* UnstructuredMesh::field(std::string_view name) const noexcept {
    for (const UnstructuredField& f : fields) {
        if (f.name == name) return &f;
    }
    return nullptr;
}

Box3 UnstructuredMesh::bounds() const noexcept {
    Box3 box;
    for (const glm::dvec3& p : points) box.extend(p);
    return box;
}

std::optional<std::string> UnstructuredMesh::validate() const {
    const std::uint64_t cells = shapes.size();
    if (cellOffsets.size() != cells + 1 || polyFaceOffsets.size() != cells + 1) return "cell offsets do not match the cell count";
    if (cellOffsets.back() != cellPoints.size()) return "cell offsets do not match the cell point list";
    if (polyFaceOffsets.back() != polyFaces.size() || faceOffsets.back() != facePoints.size()) return "face offsets do not match the face lists";
    if (times.empty()) return "no time step";
    for (std::size_t p = 0; p < points.size(); ++p) {
        const glm::dvec3& q = points[p];
        if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) return "point " + std::to_string(p) + " is not finite";
    }
    for (std::size_t f = 0; f + 1 < faceOffsets.size(); ++f) {
        if (faceOffsets[f] > faceOffsets[f + 1]) return "face " + std::to_string(f) + ": offsets decrease";
        if (faceOffsets[f + 1] - faceOffsets[f] < 3) return "face " + std::to_string(f) + " has fewer than 3 points";
        for (std::uint64_t i = faceOffsets[f]; i < faceOffsets[f + 1]; ++i) {
            if (facePoints[i] >= points.size()) {
                return "face " + std::to_string(f) + ": point id " + std::to_string(facePoints[i]) + " out of range (" +
                       std::to_string(points.size()) + " points)";
            }
        }
    }
    for (std::uint64_t c = 0; c < cells; ++c) {
        if (cellOffsets[c] > cellOffsets[c + 1] || polyFaceOffsets[c] > polyFaceOffsets[c + 1]) {
            return "cell " + std::to_string(c) + ": offsets decrease";
        }
        const std::uint64_t n = cellOffsets[c + 1] - cellOffsets[c];
        const CellShape shape = shapes[c];
        if (shape == CellShape::Polyhedron) {
            if (n < 4) return "cell " + std::to_string(c) + ": a polyhedron with fewer than 4 points";
            if (polyFaceOffsets[c + 1] - polyFaceOffsets[c] < 4) return "cell " + std::to_string(c) + ": a polyhedron with fewer than 4 faces";
            for (std::uint64_t i = polyFaceOffsets[c]; i < polyFaceOffsets[c + 1]; ++i) {
                if (polyFaces[i] + 1 >= faceOffsets.size()) return "cell " + std::to_string(c) + ": face id " + std::to_string(polyFaces[i]) + " out of range";
            }
        } else if (n != cornerCount(shape)) {
            return "cell " + std::to_string(c) + ": a " + std::string(cellShapeName(shape)) + " with " + std::to_string(n) + " points";
        }
        for (std::uint64_t i = cellOffsets[c]; i < cellOffsets[c + 1]; ++i) {
            if (cellPoints[i] >= points.size()) {
                return "cell " + std::to_string(c) + ": point id " + std::to_string(cellPoints[i]) + " out of range (" +
                       std::to_string(points.size()) + " points)";
            }
        }
    }
    for (const UnstructuredField& f : fields) {
        if (f.components < 1) return "field \"" + f.name + "\" has no components";
        if (f.steps.size() != times.size()) return "field \"" + f.name + "\" has " + std::to_string(f.steps.size()) + " time steps, the mesh " + std::to_string(times.size());
        const std::uint64_t tuples = f.location == FieldLocation::Point ? points.size() : cells;
        for (std::size_t s = 0; s < f.steps.size(); ++s) {
            if (!f.steps[s].empty() && f.steps[s].size() != tuples * static_cast<std::uint64_t>(f.components)) {
                return "field \"" + f.name + "\" has " + std::to_string(f.steps[s].size() / static_cast<std::size_t>(f.components)) + " values at step " +
                       std::to_string(s) + " for " + std::to_string(tuples) + (f.location == FieldLocation::Point ? " points" : " cells");
            }
        }
    }
    return std::nullopt;
}

}  // namespace bauvox::importers
