// The unstructured-mesh resampler on hand-built meshes with closed-form answers: a linear point
// field is reproduced exactly inside every cell shape, cell mode gives the containing cell's value
// (the lowest id on shared faces), samples outside every cell are NaN.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/UnstructuredResampler.hpp"

namespace bauvox::importers {
namespace {

double linear(const glm::dvec3& p) { return 1.5 + 2.0 * p.x - 3.0 * p.y + 0.5 * p.z; }

/// A point field `f` = linear(x), a cell field `id` = 10 * cell + 1, and a vector point field
/// `v` = (x, y, z) with two time steps (the second doubled).
void addFields(UnstructuredMesh& mesh) {
    mesh.times = {0.0};
    UnstructuredField f{"f", FieldLocation::Point, 1, {{}}};
    UnstructuredField v{"v", FieldLocation::Point, 3, {{}}};
    for (const glm::dvec3& p : mesh.points) {
        f.steps[0].push_back(static_cast<float>(linear(p)));
        for (int a = 0; a < 3; ++a) v.steps[0].push_back(static_cast<float>(p[a]));
    }
    UnstructuredField id{"id", FieldLocation::Cell, 1, {{}}};
    for (std::size_t c = 0; c < mesh.cellCount(); ++c) id.steps[0].push_back(static_cast<float>(10 * c + 1));
    mesh.fields = {f, id, v};
}

/// Grid points (n+1)^3 of the cube [0, n]^3, id = i + (n+1) (j + (n+1) k), moved by @p warp.
UnstructuredMesh gridPoints(int n, const std::function<glm::dvec3(glm::dvec3)>& warp = [](glm::dvec3 p) { return p; }) {
    UnstructuredMesh mesh;
    for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) mesh.points.push_back(warp(glm::dvec3(i, j, k)));
    return mesh;
}

std::uint64_t node(int n, int i, int j, int k) { return static_cast<std::uint64_t>(i + (n + 1) * (j + (n + 1) * k)); }

/// The eight corners of grid cube (i, j, k) in VTK hexahedron order.
std::array<std::uint64_t, 8> cube(int n, int i, int j, int k) {
    return {node(n, i, j, k),         node(n, i + 1, j, k),         node(n, i + 1, j + 1, k),     node(n, i, j + 1, k),
            node(n, i, j, k + 1),     node(n, i + 1, j, k + 1),     node(n, i + 1, j + 1, k + 1), node(n, i, j + 1, k + 1)};
}

using CubeSplitter = std::function<void(UnstructuredMesh&, const std::array<std::uint64_t, 8>&)>;

/// An n^3 grid of unit cubes, each split by @p split, with the fields added.
UnstructuredMesh cubeMesh(int n, const CubeSplitter& split, const std::function<glm::dvec3(glm::dvec3)>& warp = [](glm::dvec3 p) { return p; }) {
    UnstructuredMesh mesh = gridPoints(n, warp);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) split(mesh, cube(n, i, j, k));
    addFields(mesh);
    return mesh;
}

void asHexahedron(UnstructuredMesh& m, const std::array<std::uint64_t, 8>& c) { m.addCell(CellShape::Hexahedron, c.data(), 8); }

/// Six tetrahedra around the diagonal 0-6 (Kuhn), consistent between neighbouring cubes.
void asTetrahedra(UnstructuredMesh& m, const std::array<std::uint64_t, 8>& c) {
    const int paths[6][2] = {{1, 2}, {1, 5}, {3, 2}, {3, 7}, {4, 5}, {4, 7}};
    for (const auto& p : paths) m.addCell(CellShape::Tetra, {c[0], c[static_cast<std::size_t>(p[0])], c[static_cast<std::size_t>(p[1])], c[6]});
}

/// Two wedges split by the vertical diagonal plane through edges 0-4 and 2-6.
void asWedges(UnstructuredMesh& m, const std::array<std::uint64_t, 8>& c) {
    m.addCell(CellShape::Wedge, {c[0], c[1], c[2], c[4], c[5], c[6]});
    m.addCell(CellShape::Wedge, {c[0], c[2], c[3], c[4], c[6], c[7]});
}

/// The cube as a polyhedron of its six quads (the point order of some faces reversed on purpose:
/// the resampler must orient them itself).
void asPolyhedron(UnstructuredMesh& m, const std::array<std::uint64_t, 8>& c) {
    m.addPolyhedron({{c[0], c[3], c[2], c[1]}, {c[4], c[5], c[6], c[7]}, {c[0], c[1], c[5], c[4]},
                     {c[2], c[3], c[7], c[6]}, {c[1], c[2], c[6], c[5]}, {c[3], c[7], c[4], c[0]} /* reversed */});
}

/// Six pyramids from the faces to an added centre point.
void asPyramids(UnstructuredMesh& m, const std::array<std::uint64_t, 8>& c) {
    glm::dvec3 centre(0.0);
    for (const std::uint64_t id : c) centre += m.points[id] / 8.0;
    m.points.push_back(centre);
    const std::uint64_t apex = m.points.size() - 1;
    const int faces[6][4] = {{0, 1, 2, 3}, {4, 7, 6, 5}, {0, 4, 5, 1}, {2, 6, 7, 3}, {1, 5, 6, 2}, {0, 3, 7, 4}};
    for (const auto& f : faces) m.addCell(CellShape::Pyramid, {c[static_cast<std::size_t>(f[0])], c[static_cast<std::size_t>(f[1])], c[static_cast<std::size_t>(f[2])], c[static_cast<std::size_t>(f[3])], apex});
}

UnstructuredResampleResult resample(const UnstructuredMesh& mesh, const std::string& field, CellInterpolation interpolation, double spacing,
                                    unsigned threads = 2) {
    UnstructuredResampleOptions options;
    options.field = field;
    options.interpolation = interpolation;
    options.spacing = spacing;
    options.threads = threads;
    return resampleUnstructured(mesh, options);
}

glm::dvec3 samplePosition(const Volume& v, std::uint64_t i, std::uint64_t j, std::uint64_t k) {
    return v.origin() + v.spacing() * glm::dvec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
}

/// Every sample of the volume equals linear() at its position (within float rounding).
void expectLinearEverywhere(const Volume& v) {
    std::uint64_t checked = 0;
    for (std::uint64_t k = 0; k < v.dims()[2]; ++k)
        for (std::uint64_t j = 0; j < v.dims()[1]; ++j)
            for (std::uint64_t i = 0; i < v.dims()[0]; ++i) {
                const glm::dvec3 p = samplePosition(v, i, j, k);
                ASSERT_NEAR(v.valueAt(i, j, k), linear(p), 2e-5) << "sample " << i << " " << j << " " << k;
                ++checked;
            }
    EXPECT_EQ(checked, v.voxelCount());
}

struct ShapeCase {
    const char* name;
    CubeSplitter split;
};

class EveryShape : public ::testing::TestWithParam<ShapeCase> {};

TEST_P(EveryShape, pointInterpolationReproducesALinearFieldExactly) {
    // A warped grid (interior nodes moved): cells are no longer boxes, the field is still linear.
    const auto warp = [](glm::dvec3 p) {
        if (p.x > 0 && p.x < 2 && p.y > 0 && p.y < 2 && p.z > 0 && p.z < 2) p += glm::dvec3(0.13, -0.08, 0.11);
        return p;
    };
    const UnstructuredMesh mesh = cubeMesh(2, GetParam().split, warp);
    const auto result = resample(mesh, "f", CellInterpolation::Point, 0.125);
    ASSERT_EQ(result.volume->dims(), (Dims3{17, 17, 17}));
    EXPECT_EQ(result.filledVoxels, result.volume->voxelCount());  // the cubes tile the box: no holes
    expectLinearEverywhere(*result.volume);
}

TEST_P(EveryShape, cellModeGivesTheContainingCellsValue) {
    // Samples strictly inside the cubes (offset by a quarter of the spacing): each lies in exactly
    // one cell; sampleUnstructured finds it by brute force, the resampler by rasterising.
    const UnstructuredMesh mesh = cubeMesh(2, GetParam().split);
    UnstructuredResampleOptions options;
    options.field = "id";
    options.spacing = 0.25;
    options.box = Box3{glm::dvec3(0.0625), glm::dvec3(1.9375)};
    const auto result = resampleUnstructured(mesh, options);
    std::vector<glm::dvec3> positions;
    const Volume& v = *result.volume;
    for (std::uint64_t k = 0; k < v.dims()[2]; ++k)
        for (std::uint64_t j = 0; j < v.dims()[1]; ++j)
            for (std::uint64_t i = 0; i < v.dims()[0]; ++i) positions.push_back(samplePosition(v, i, j, k));
    const std::vector<double> expected = sampleUnstructured(mesh, positions, options);
    const auto values = v.values<float>();
    std::vector<bool> seen(mesh.cellCount(), false);
    for (std::size_t s = 0; s < positions.size(); ++s) {
        ASSERT_EQ(values[s], expected[s]) << "sample " << s;
        const double cell = (values[s] - 1.0) / 10.0;
        ASSERT_EQ(cell, std::floor(cell));  // a cell value, not a blend
        seen[static_cast<std::size_t>(cell)] = true;
    }
    // Every cell was hit by some sample (the grid is fine enough for each piece of each cube).
    for (std::size_t c = 0; c < seen.size(); ++c) EXPECT_TRUE(seen[c]) << "cell " << c << " got no sample";
}

INSTANTIATE_TEST_SUITE_P(Shapes, EveryShape,
                         ::testing::Values(ShapeCase{"hexahedra", asHexahedron}, ShapeCase{"tetrahedra", asTetrahedra},
                                           ShapeCase{"wedges", asWedges}, ShapeCase{"pyramids", asPyramids},
                                           ShapeCase{"polyhedra", asPolyhedron}),
                         [](const auto& shapeCase) { return std::string(shapeCase.param.name); });

TEST(UnstructuredResampler, cellModeOnSharedFacesTakesTheLowestCellId) {
    // 2 x 2 x 2 unit hexahedra, cell id = i + 2 j + 4 k; samples every 0.25 also lie on the faces
    // x, y or z = 1, which belong to the lower cell: index max(0, ceil(x) - 1) per axis.
    const UnstructuredMesh mesh = cubeMesh(2, asHexahedron);
    const auto result = resample(mesh, "id", CellInterpolation::Cell, 0.25);
    const Volume& v = *result.volume;
    for (std::uint64_t k = 0; k < 9; ++k)
        for (std::uint64_t j = 0; j < 9; ++j)
            for (std::uint64_t i = 0; i < 9; ++i) {
                const glm::dvec3 p = samplePosition(v, i, j, k);
                auto axisCell = [](double x) { return std::max(0.0, std::ceil(x) - 1.0); };
                const double cell = axisCell(p.x) + 2 * axisCell(p.y) + 4 * axisCell(p.z);
                ASSERT_EQ(v.valueAt(i, j, k), 10 * cell + 1) << i << " " << j << " " << k;
            }
}

TEST(UnstructuredResampler, samplesOutsideEveryCellAreNaN) {
    const UnstructuredMesh mesh = cubeMesh(2, asTetrahedra);
    UnstructuredResampleOptions options;
    options.field = "f";
    options.interpolation = CellInterpolation::Point;
    options.spacing = 0.25;
    options.box = Box3{glm::dvec3(-1.0), glm::dvec3(3.0)};
    const auto result = resampleUnstructured(mesh, options);
    const Volume& v = *result.volume;
    std::uint64_t inside = 0;
    for (std::uint64_t k = 0; k < v.dims()[2]; ++k)
        for (std::uint64_t j = 0; j < v.dims()[1]; ++j)
            for (std::uint64_t i = 0; i < v.dims()[0]; ++i) {
                const glm::dvec3 p = samplePosition(v, i, j, k);
                const bool in = p.x >= 0 && p.y >= 0 && p.z >= 0 && p.x <= 2 && p.y <= 2 && p.z <= 2;
                if (in) {
                    ++inside;
                    ASSERT_NEAR(v.valueAt(i, j, k), linear(p), 2e-5);
                } else {
                    ASSERT_TRUE(std::isnan(v.valueAt(i, j, k))) << i << " " << j << " " << k;
                }
            }
    EXPECT_EQ(inside, 9u * 9u * 9u);
    EXPECT_EQ(result.filledVoxels, inside);
}

/// A U-shaped prism (not star-shaped around its point mean), one polyhedron with two 8-sided
/// non-convex faces: inside it linear, in the notch NaN.
TEST(UnstructuredResampler, nonConvexPolyhedronKeepsItsNotchEmpty) {
    const std::vector<glm::dvec2> outline{{0, 0}, {3, 0}, {3, 2}, {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    UnstructuredMesh mesh;
    for (double z : {0.0, 1.0})
        for (const glm::dvec2& q : outline) mesh.points.push_back({q.x, q.y, z});
    std::vector<std::vector<std::uint64_t>> faces;
    faces.push_back({0, 1, 2, 3, 4, 5, 6, 7});
    faces.push_back({8, 9, 10, 11, 12, 13, 14, 15});
    for (std::uint64_t i = 0; i < 8; ++i) faces.push_back({i, (i + 1) % 8, (i + 1) % 8 + 8, i + 8});
    mesh.addPolyhedron(faces);
    addFields(mesh);
    const auto result = resample(mesh, "f", CellInterpolation::Point, 0.25);
    const Volume& v = *result.volume;
    std::uint64_t inside = 0;
    for (std::uint64_t k = 0; k < v.dims()[2]; ++k)
        for (std::uint64_t j = 0; j < v.dims()[1]; ++j)
            for (std::uint64_t i = 0; i < v.dims()[0]; ++i) {
                const glm::dvec3 p = samplePosition(v, i, j, k);
                const bool notch = p.x > 1 && p.x < 2 && p.y > 1;
                if (notch) {
                    ASSERT_TRUE(std::isnan(v.valueAt(i, j, k))) << p.x << " " << p.y << " " << p.z;
                } else {
                    ++inside;
                    ASSERT_NEAR(v.valueAt(i, j, k), linear(p), 2e-5) << p.x << " " << p.y << " " << p.z;
                }
            }
    EXPECT_EQ(result.filledVoxels, inside);
}

TEST(UnstructuredResampler, cellDataInPointModeIsAveragedToThePoints) {
    // Two hexahedra side by side with cell values 1 and 11: the shared face's points get 6, the
    // outer points their cell's value, so along x the field runs 1 -> 6 -> 11 linearly.
    const UnstructuredMesh grid = gridPoints(2);
    UnstructuredMesh mesh;
    mesh.points = grid.points;
    mesh.addCell(CellShape::Hexahedron, cube(2, 0, 0, 0).data(), 8);
    mesh.addCell(CellShape::Hexahedron, cube(2, 1, 0, 0).data(), 8);
    addFields(mesh);
    const auto result = resample(mesh, "id", CellInterpolation::Point, 0.25);
    const Volume& v = *result.volume;
    for (std::uint64_t i = 0; i < v.dims()[0]; ++i) {
        const double x = samplePosition(v, i, 0, 0).x;
        EXPECT_NEAR(v.valueAt(i, 2, 3), 1.0 + 5.0 * x, 1e-5) << x;
    }
    // Beyond the two cells (y > 1 or z > 1): no cell, NaN.
    EXPECT_TRUE(std::isnan(v.valueAt(0, 8, 8)));
}

TEST(UnstructuredResampler, vectorsGiveMagnitudeOrOneComponentAndTimeStepsKeepTheirTimes) {
    UnstructuredMesh mesh = cubeMesh(1, asTetrahedra);
    // A second time step: v doubled.
    mesh.times = {100.0, 200.0};
    for (UnstructuredField& f : mesh.fields) {
        std::vector<float> next = f.steps[0];
        for (float& x : next) x *= 2.0f;
        f.steps.push_back(next);
    }
    UnstructuredResampleOptions options;
    options.field = "v[1]";
    options.interpolation = CellInterpolation::Point;
    options.spacing = 0.5;
    auto result = resampleUnstructured(mesh, options);
    ASSERT_EQ(result.volume->timeStepCount(), 2u);
    EXPECT_EQ(result.volume->times(), (std::vector<double>{100.0, 200.0}));
    EXPECT_EQ(result.volume->name(), "v[1]");
    EXPECT_NEAR(result.volume->valueAt(1, 2, 0, 0), 1.0, 1e-6);
    EXPECT_NEAR(result.volume->valueAt(1, 2, 0, 1), 2.0, 1e-6);
    options.field = "v";
    options.timeStep = 1;
    result = resampleUnstructured(mesh, options);
    ASSERT_EQ(result.volume->timeStepCount(), 1u);
    EXPECT_EQ(result.volume->times(), (std::vector<double>{200.0}));
    // At (1, 1, 1) the magnitude of 2 (x, y, z) is 2 sqrt 3 (a corner: exact).
    EXPECT_NEAR(result.volume->valueAt(2, 2, 2), 2.0 * std::sqrt(3.0), 1e-5);
}

TEST(UnstructuredResampler, resultDoesNotDependOnTheThreadCount) {
    const UnstructuredMesh mesh = cubeMesh(3, asWedges);
    const auto one = resample(mesh, "id", CellInterpolation::Cell, 0.1, 1);
    const auto four = resample(mesh, "id", CellInterpolation::Cell, 0.1, 4);
    const auto a = one.volume->values<float>(), b = four.volume->values<float>();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

TEST(UnstructuredResampler, spacingIsChosenFromTheMedianCellSizeOrTheSampleCount) {
    const UnstructuredMesh mesh = cubeMesh(2, asHexahedron);
    EXPECT_DOUBLE_EQ(medianCellSize(mesh), 1.0);
    UnstructuredResampleOptions options;
    options.field = "f";
    auto result = resampleUnstructured(mesh, options);
    EXPECT_DOUBLE_EQ(result.spacing, 0.5);  // half the median cell size
    EXPECT_EQ(result.volume->dims(), (Dims3{5, 5, 5}));
    options.samplesAlongLongestAxis = 11;
    result = resampleUnstructured(mesh, options);
    EXPECT_DOUBLE_EQ(result.spacing, 0.2);
    EXPECT_EQ(result.volume->dims(), (Dims3{11, 11, 11}));
}

TEST(UnstructuredResampler, anOutlyingPointIsRefusedWhenTheSpacingIsAutomatic) {
    // One corner of a 2^3 grid of unit cubes moved 1e12 away (what a damaged coordinate looks like):
    // a grid over those bounds under the automatic cap would be one sample thick and miss the cells.
    UnstructuredMesh mesh = cubeMesh(2, asHexahedron);
    mesh.points[node(2, 2, 2, 2)] = glm::dvec3(1e12, 2.0, 2.0);
    UnstructuredResampleOptions options;
    options.field = "id";
    options.interpolation = CellInterpolation::Cell;
    try {
        resampleUnstructured(mesh, options);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("median cell sizes (1) across"), std::string::npos) << message;
        EXPECT_NE(message.find("give the spacing and the box"), std::string::npos) << message;
    }
    // Given the box (and so the spacing's reference), the cubes are sampled as usual.
    options.box = Box3{glm::dvec3(0.0), glm::dvec3(2.0)};
    const auto result = resampleUnstructured(mesh, options);
    EXPECT_DOUBLE_EQ(result.spacing, 0.5);
    EXPECT_EQ(result.volume->valueAt(1, 1, 1), 1.0f);  // (0.5, 0.5, 0.5): cube 0, id 10 * 0 + 1
}

TEST(UnstructuredResampler, aGridWithNoSampleInsideACellIsAnError) {
    // Two slabs 0.01 thick at x = 0 and x = 0.99, sampled from x = 0.02 at 0.3: every sample lies between them.
    UnstructuredMesh mesh;
    for (const double x0 : {0.0, 0.99}) {
        const std::uint64_t first = mesh.points.size();
        for (int k = 0; k <= 1; ++k)
            for (int j = 0; j <= 1; ++j)
                for (int i = 0; i <= 1; ++i) mesh.points.emplace_back(x0 + 0.01 * i, j, k);
        auto id = [&](int i, int j, int k) { return first + static_cast<std::uint64_t>(i + 2 * (j + 2 * k)); };
        mesh.addCell(CellShape::Hexahedron, {id(0, 0, 0), id(1, 0, 0), id(1, 1, 0), id(0, 1, 0), id(0, 0, 1), id(1, 0, 1), id(1, 1, 1), id(0, 1, 1)});
    }
    addFields(mesh);
    UnstructuredResampleOptions options;
    options.field = "f";
    options.spacing = 0.3;
    options.box = Box3{glm::dvec3(0.02, 0.0, 0.0), glm::dvec3(1.0, 1.0, 1.0)};
    try {
        resampleUnstructured(mesh, options);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("no sample of the 4 x 4 x 4 grid (spacing 0.3 over"), std::string::npos) << e.what();
    }
    options.box = Box3{glm::dvec3(0.0), glm::dvec3(1.0)};  // from x = 0: the first slab holds samples
    EXPECT_GT(resampleUnstructured(mesh, options).filledVoxels, 0u);
}

TEST(UnstructuredResampler, progressIsReportedAndCanCancel) {
    const UnstructuredMesh mesh = cubeMesh(4, asTetrahedra);
    UnstructuredResampleOptions options;
    options.field = "f";
    options.spacing = 0.02;
    int calls = 0;
    options.progress = [&](double, std::string_view stage) {
        EXPECT_EQ(stage, "resampling");
        return ++calls < 2;
    };
    EXPECT_THROW(resampleUnstructured(mesh, options), Cancelled);
    EXPECT_EQ(calls, 2);
}

TEST(UnstructuredResampler, gridsOverTheMemoryCapAreRefusedBeforeAllocating) {
    const UnstructuredMesh mesh = cubeMesh(1, asHexahedron);
    setVolumeMemoryLimit(std::uint64_t{64} << 20);
    UnstructuredResampleOptions options;
    options.field = "f";
    options.spacing = 1e-3;  // 1001^3 float32 = 4 GB
    EXPECT_THROW(resampleUnstructured(mesh, options), LimitError);
    options.spacing = 1e-300;  // a sample count that does not fit 64 bits
    EXPECT_THROW(resampleUnstructured(mesh, options), LimitError);
    setVolumeMemoryLimit(0);
}

TEST(UnstructuredResampler, inconsistentMeshesAndSelectionsAreErrorsNamingTheProblem) {
    auto message = [](const UnstructuredMesh& mesh, const std::string& field) {
        try {
            UnstructuredResampleOptions options;
            options.field = field;
            options.spacing = 0.5;
            resampleUnstructured(mesh, options);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    UnstructuredMesh mesh = cubeMesh(1, asHexahedron);
    EXPECT_NE(message(mesh, "nope").find("no field \"nope\" (fields: f, id, v)"), std::string::npos);
    EXPECT_NE(message(mesh, "v[3]").find("has 3 components"), std::string::npos);
    UnstructuredMesh badId = mesh;
    badId.cellPoints[3] = 99;
    EXPECT_NE(message(badId, "f").find("cell 0: point id 99 out of range (8 points)"), std::string::npos);
    UnstructuredMesh shortField = mesh;
    shortField.fields[0].steps[0].pop_back();
    EXPECT_NE(message(shortField, "f").find("field \"f\" has 7 values at step 0 for 8 points"), std::string::npos);
    // A polyhedron missing a face is not closed.
    UnstructuredMesh open = gridPoints(1);
    const auto c = cube(1, 0, 0, 0);
    open.addPolyhedron({{c[0], c[3], c[2], c[1]}, {c[4], c[5], c[6], c[7]}, {c[0], c[1], c[5], c[4]}, {c[2], c[3], c[7], c[6]}, {c[1], c[2], c[6], c[5]}});
    addFields(open);
    EXPECT_NE(message(open, "f").find("cell 0: the polyhedron is not closed"), std::string::npos);
    // A flat polyhedron (all points in one plane) has no volume.
    UnstructuredMesh flat = gridPoints(1, [](glm::dvec3 p) { return glm::dvec3(p.x, p.y, 0.0); });
    flat.addPolyhedron({{c[0], c[3], c[2], c[1]}, {c[4], c[5], c[6], c[7]}, {c[0], c[1], c[5], c[4]},
                        {c[2], c[3], c[7], c[6]}, {c[1], c[2], c[6], c[5]}, {c[0], c[4], c[7], c[3]}});
    addFields(flat);
    EXPECT_NE(message(flat, "f").find("degenerate polyhedron"), std::string::npos);
}

}  // namespace
}  // namespace bauvox::importers
