#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "bauvox/core/Box3.hpp"

namespace bauvox::importers {

/// The linear cell shapes the resampler understands. Corner orders are VTK's (vtkCellType.h):
/// a hexahedron's bottom face 0-1-2-3 then the top 4-5-6-7 above it, a wedge's triangles 0-1-2
/// and 3-4-5, a pyramid's base 0-1-2-3 and apex 4.
enum class CellShape : std::uint8_t { Tetra, Hexahedron, Wedge, Pyramid, Polyhedron };

/// "tetra", "hexahedron", "wedge", "pyramid", "polyhedron".
std::string_view cellShapeName(CellShape shape) noexcept;

/// Where a field's values sit.
enum class FieldLocation : std::uint8_t { Point, Cell };

/// One field of a mesh: a value tuple per point or per cell, for every time step.
struct UnstructuredField {
    /// The name as the file gives it ("T", "U").
    std::string name;
    /// Whether there is a tuple per point or per cell.
    FieldLocation location = FieldLocation::Cell;
    /// Values per tuple: 1 (scalar), 3 (vector), ...
    int components = 1;
    /// steps[s] holds tuples * components values, tuple-major. One entry per time step of the mesh
    /// (a field present at only some times has empty entries for the others).
    std::vector<std::vector<float>> steps;
};

/// A simulation result on an unstructured mesh: points, cells as point ids (polyhedra as faces of
/// point ids), fields per point or per cell and per time step. bauvox's own model between the
/// file readers (VTK, OpenFOAM) and the resampler, so no library type leaks out.
struct UnstructuredMesh {
    /// Point positions in the source's own coordinates.
    std::vector<glm::dvec3> points;
    /// The shape of each cell; cellCount() entries.
    std::vector<CellShape> shapes;
    /// Cell c's corner ids are cellPoints[cellOffsets[c] .. cellOffsets[c + 1]) (cells + 1 entries).
    /// For a polyhedron: its distinct points, in any order.
    std::vector<std::uint64_t> cellOffsets{0};
    std::vector<std::uint64_t> cellPoints;
    /// Polyhedron faces: cell c's faces are polyFaces[polyFaceOffsets[c] .. polyFaceOffsets[c + 1])
    /// (cells + 1 entries; empty ranges for the other shapes), each face an index into faceOffsets.
    std::vector<std::uint64_t> polyFaceOffsets{0};
    std::vector<std::uint64_t> polyFaces;
    /// Face f's point ids are facePoints[faceOffsets[f] .. faceOffsets[f + 1]).
    std::vector<std::uint64_t> faceOffsets{0};
    std::vector<std::uint64_t> facePoints;
    std::vector<UnstructuredField> fields;
    /// Time of each step (seconds or, for steady solvers, iterations); at least one entry.
    std::vector<double> times{0.0};
    /// Cells of other kinds (triangles, quads, lines, vertices) that the reader skipped.
    std::uint64_t skippedCells = 0;

    /// The number of cells kept.
    std::size_t cellCount() const noexcept { return shapes.size(); }

    /// Appends a tetra, hexahedron, wedge or pyramid with @p corners in VTK order.
    /// Precondition: @p shape is not Polyhedron and the corner count fits it.
    void addCell(CellShape shape, std::initializer_list<std::uint64_t> corners);
    void addCell(CellShape shape, const std::uint64_t* corners, std::size_t count);
    /// Appends a polyhedron from its faces (point ids per face, any consistent or inconsistent
    /// orientation).
    void addPolyhedron(const std::vector<std::vector<std::uint64_t>>& faces);

    /// The field named @p name, or nullptr.
    const UnstructuredField* field(std::string_view name) const noexcept;

    /// The box around every point (empty when there are none).
    Box3 bounds() const noexcept;

    /// Checks ids, counts and field lengths; @return a description of the first problem ("cell 12:
    /// point id 99 out of range (40 points)"), or nullopt when the mesh is consistent.
    std::optional<std::string> validate() const;
};

}  // namespace bauvox::importers
