#pragma once

// Exact point-in-cell tests and interpolation weights for the resampler. Private to importers.

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/Box3.hpp"
#include "bauvox/importers/UnstructuredMesh.hpp"

namespace bauvox::importers::detail {

/// The point weights of a sample inside a cell: value = sum(weight[i] * pointValue[point[i]]).
/// A point may appear more than once (a polyhedron's face and cell means spread over points).
struct PointWeights {
    std::vector<std::uint64_t> point;
    std::vector<double> weight;
    std::size_t count = 0;

    void clear() noexcept { count = 0; }
    void add(std::uint64_t id, double w) {
        if (count == point.size()) {
            point.push_back(id);
            weight.push_back(w);
        } else {
            point[count] = id;
            weight[count] = w;
        }
        ++count;
    }
};

/// Per-cell data the tests need (bounding boxes; polyhedra: consistently outward faces and
/// whether the cell is star-shaped around its point mean), built once per mesh.
class CellGeometry {
public:
    /// Precondition: @p mesh passed validate(). @throws Error for a polyhedron that is not closed
    /// (an edge not shared by exactly two faces) or has no volume.
    explicit CellGeometry(const UnstructuredMesh& mesh);

    /// The cell's bounding box, padded by a relative 1e-5 so samples on its faces are tested.
    const Box3& bounds(std::uint64_t cell) const noexcept { return bounds_[cell]; }

    /// True if @p p lies in @p cell (faces included, within a relative tolerance of 1e-6), with
    /// the point weights for interpolation in @p weights.
    bool locate(std::uint64_t cell, const glm::dvec3& p, PointWeights& weights) const;

private:
    bool locateTetra(const glm::dvec3& p, const std::uint64_t* ids, PointWeights& weights) const;
    bool locateIsoparametric(std::uint64_t cell, const glm::dvec3& p, PointWeights& weights) const;
    bool locatePolyhedron(std::uint64_t cell, const glm::dvec3& p, PointWeights& weights) const;
    void orientPolyhedron(std::uint64_t cell);

    const UnstructuredMesh& mesh_;
    std::vector<Box3> bounds_;
    /// Per entry of mesh.polyFaces: 1 when the face's point order must be reversed to face out.
    std::vector<std::uint8_t> flip_;
    /// Per cell: 1 for a polyhedron star-shaped around its point mean.
    std::vector<std::uint8_t> star_;
};

}  // namespace bauvox::importers::detail
