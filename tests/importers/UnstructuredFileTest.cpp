// Unstructured and curvilinear meshes read through VTK: the OpenFOAM hotRoom case against
// OpenFOAM's own probes and against its foamToVTK export, the VTK kitchen and office grids against
// bauvox's own rectilinear reader, hand-written legacy and XML files with linear fields, and
// hostile input (truncated, garbage) ending in clean errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <tuple>
#include <sstream>
#include <string>
#include <vector>

#include "ImporterTestSupport.hpp"
#include "MeshTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/importers/UnstructuredFile.hpp"
#include "bauvox/importers/UnstructuredResampler.hpp"
#include "bauvox/importers/VolumeImporter.hpp"
#include "bauvox/importers/VolumeReader.hpp"
#include "bauvox/importers/VtkFile.hpp"

namespace bauvox::importers {
namespace {

namespace fs = std::filesystem;
using test::sharedData;
using test::ThroughTheReaderProcess;
using test::TempDir;
using test::writeFile;

const fs::path kHotRoom = "cfd/openfoam_hotroom";

/// OpenFOAM's probe file: the probe positions from its "# Probe i (x y z)" lines and one row of
/// values per time (vectors as their components).
struct Probes {
    std::vector<glm::dvec3> positions;
    std::vector<double> times;
    std::vector<std::vector<double>> rows;  ///< rows[t][probe * components + c]
};

Probes readProbes(const fs::path& file) {
    std::ifstream in(file);
    Probes probes;
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("# Probe ", 0) == 0 && line.find('(') != std::string::npos) {
            std::istringstream s(line.substr(line.find('(') + 1));
            glm::dvec3 p;
            s >> p.x >> p.y >> p.z;
            probes.positions.push_back(p);
        } else if (!line.empty() && line[0] != '#') {
            for (char& c : line) {
                if (c == '(' || c == ')') c = ' ';
            }
            std::istringstream s(line);
            double t = 0.0, v = 0.0;
            s >> t;
            probes.times.push_back(t);
            probes.rows.emplace_back();
            while (s >> v) probes.rows.back().push_back(v);
        }
    }
    return probes;
}

/// The error message of @p f, which must throw FileError naming @p file.
template <class F> std::string fileErrorOf(const fs::path& file, F&& f) {
    try {
        f();
    } catch (const FileError& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind(file.string(), 0), 0u) << message;
        return message;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "not a FileError: " << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error for " << file;
    return {};
}

/// Whether @p message contains one of the '|'-separated @p fragments.
bool hasOneOf(const std::string& message, const std::string& fragments) {
    std::size_t from = 0;
    while (true) {
        const std::size_t bar = fragments.find('|', from);
        if (message.find(fragments.substr(from, bar - from)) != std::string::npos) return true;
        if (bar == std::string::npos) return false;
        from = bar + 1;
    }
}

/// Reads through the reader process (the bauvox this test was built with) while it lives: VTK's
/// readers crash on some damaged files, which in-process would end the test binary.

TEST(OpenFoamCase, readsTheHotRoomMeshTimesAndFields) {
    const UnstructuredMesh mesh = readUnstructuredMesh(sharedData(kHotRoom.string()));
    EXPECT_EQ(mesh.cellCount(), 4000u);  // 20 x 10 x 20 hexahedra (SOURCES.md)
    EXPECT_EQ(mesh.points.size(), 21u * 11u * 21u);
    EXPECT_EQ(mesh.times, (std::vector<double>{0.0, 500.0, 1000.0}));
    for (const CellShape s : mesh.shapes) ASSERT_EQ(s, CellShape::Hexahedron);
    const Box3 box = mesh.bounds();
    EXPECT_EQ(box.min, glm::dvec3(0.0));
    EXPECT_EQ(box.max, glm::dvec3(10.0, 5.0, 10.0));
    const UnstructuredField* t = mesh.field("T");
    const UnstructuredField* u = mesh.field("U");
    ASSERT_TRUE(t && u);
    EXPECT_EQ(t->location, FieldLocation::Cell);
    EXPECT_EQ(u->components, 3);
    // 0/T: 300 K everywhere, except what setFields put in (the heater's cells at 600 K).
    float lo = 1e9f, hi = -1e9f;
    for (const float v : t->steps[0]) lo = std::min(lo, v), hi = std::max(hi, v);
    EXPECT_EQ(lo, 300.0f);
    EXPECT_GE(hi, 300.0f);
}

TEST(OpenFoamCase, theReaderProcessGivesTheSameMeshAsAnInProcessRead) {
    const fs::path hotRoom = sharedData(kHotRoom.string());
    const UnstructuredMesh inProcess = readUnstructuredMesh(hotRoom);
    UnstructuredMesh viaReader;
    {
        const ThroughTheReaderProcess reader(true);  // trusted: only VTK's read goes to the child
        viaReader = readUnstructuredMesh(hotRoom);
    }
    test::expectSameMesh(viaReader, inProcess, "the reader process against in-process");
}

TEST(OpenFoamCase, contentsListCellsPointsFacesTimesAndFields) {
    // What `bauvox info CASE --json` prints as cells, points, faces, times, fields and bounds.
    const fs::path dir = sharedData(kHotRoom.string());
    const VolumeFileContents contents = volumeImporterFor(dir).contents(dir);
    ASSERT_TRUE(contents.mesh);
    const MeshContents& m = *contents.mesh;
    EXPECT_EQ(m.cells, 4000u);
    EXPECT_EQ(m.points, 4851u);
    ASSERT_TRUE(m.faces);
    EXPECT_EQ(*m.faces, 21u * 10 * 20 + 20 * 11 * 20 + 20 * 10 * 21);  // every face of the 20 x 10 x 20 block
    EXPECT_EQ(m.times, (std::vector<double>{0.0, 500.0, 1000.0}));
    EXPECT_EQ(m.bounds.max, glm::dvec3(10.0, 5.0, 10.0));
    const auto t = std::find_if(m.fields.begin(), m.fields.end(), [](const MeshFieldInfo& f) { return f.name == "T"; });
    const auto u = std::find_if(m.fields.begin(), m.fields.end(), [](const MeshFieldInfo& f) { return f.name == "U"; });
    ASSERT_NE(t, m.fields.end());
    ASSERT_NE(u, m.fields.end());
    EXPECT_EQ(t->fieldClass, "volScalarField");
    EXPECT_EQ(u->fieldClass, "volVectorField");
    EXPECT_EQ(u->components, 3);
    EXPECT_EQ(t->times, m.times);
}

TEST(OpenFoamCase, cellValuesAtTheProbesAgreeWithOpenFoamsProbes) {
    // OpenFOAM's probes with interpolationScheme cell are the value of the cell holding the point,
    // written with 6 significant digits: agreement within half a unit of the 6th digit (5e-4 K for
    // T, 5e-6 relative for U) is exact agreement. Probes 1, 2 and 7 lie on cell faces (a coordinate
    // a multiple of 0.5 m): there the lowest cell id wins, which is the cell OpenFOAM chose too.
    const fs::path dir = sharedData(kHotRoom.string());
    const UnstructuredMesh mesh = readUnstructuredMesh(dir);
    const Probes probes = readProbes(dir / "postProcessing/probes/0/T");
    const Probes velocity = readProbes(dir / "postProcessing/probes/0/U");
    ASSERT_EQ(probes.positions.size(), 12u);
    ASSERT_EQ(probes.times, (std::vector<double>{0.0, 500.0, 1000.0}));
    ASSERT_EQ(velocity.times, probes.times);
    for (std::size_t step = 0; step < 3; ++step) {
        UnstructuredResampleOptions options;
        options.field = "T";
        options.timeStep = step;
        options.interpolation = CellInterpolation::Cell;
        const std::vector<double> t = sampleUnstructured(mesh, probes.positions, options);
        for (std::size_t p = 0; p < t.size(); ++p) {
            EXPECT_NEAR(t[p], probes.rows[step][p], 5e-4) << "T at probe " << p << ", time " << probes.times[step];
        }
        for (int c = 0; c < 3; ++c) {
            options.field = "U[" + std::to_string(c) + "]";
            const std::vector<double> u = sampleUnstructured(mesh, velocity.positions, options);
            for (std::size_t p = 0; p < u.size(); ++p) {
                const double expected = velocity.rows[step][3 * p + static_cast<std::size_t>(c)];
                EXPECT_NEAR(u[p], expected, 5e-6 * std::abs(expected) + 1e-9) << options.field << " at probe " << p << ", time " << probes.times[step];
            }
        }
    }
}

TEST(OpenFoamCase, resampledVolumeHoldsTheProbeValuesAtTheProbePoints) {
    // Through the registry as `bauvox import` does: spacing 0.1 puts grid points on the probes
    // (their coordinates are multiples of 0.1 except probe 11).
    const fs::path dir = sharedData(kHotRoom.string());
    EXPECT_EQ(volumeImporterFor(dir).format(), "openfoam");
    VolumeReadOptions options;
    options.grid = "T";
    options.timeStep = 2;
    options.spacing = 0.1;
    const auto volume = readVolume(dir, options);
    ASSERT_EQ(volume->dims(), (Dims3{101, 51, 101}));
    EXPECT_EQ(volume->times(), (std::vector<double>{1000.0}));
    EXPECT_EQ(volume->name(), "T");
    const Probes probes = readProbes(dir / "postProcessing/probes/0/T");
    const UnstructuredMesh mesh = readUnstructuredMesh(dir, {.timeStep = 2, .progress = {}});
    for (std::size_t p = 0; p + 1 < probes.positions.size(); ++p) {
        const glm::dvec3 index = probes.positions[p] / 0.1;
        const auto i = static_cast<std::uint64_t>(std::llround(index.x)), j = static_cast<std::uint64_t>(std::llround(index.y)),
                   k = static_cast<std::uint64_t>(std::llround(index.z));
        // The volume's grid point is the probe up to rounding: the same cell as sampleUnstructured.
        UnstructuredResampleOptions cell;
        cell.field = "T";
        const glm::dvec3 at = volume->origin() + 0.1 * glm::dvec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
        EXPECT_FLOAT_EQ(static_cast<float>(volume->valueAt(i, j, k)), static_cast<float>(sampleUnstructured(mesh, std::span(&at, 1), cell)[0])) << p;
        EXPECT_NEAR(volume->valueAt(i, j, k), probes.rows[2][p], 5e-4) << "probe " << p;
    }
    // Every sample is inside the room's mesh: no NaN.
    for (const float v : volume->values<float>()) ASSERT_FALSE(std::isnan(v));
}

TEST(OpenFoamCase, foamToVtkExportGivesTheSameCellField) {
    // OpenFOAM's own conversion (legacy binary UNSTRUCTURED_GRID, through VtkLegacyFile's routing)
    // holds the same cell values as the case; resampled on the same grid they agree exactly.
    const fs::path dir = sharedData(kHotRoom.string());
    const fs::path vtk = dir / "VTK/hotroom_1000.vtk";
    const UnstructuredMesh exported = readUnstructuredMesh(vtk);
    EXPECT_EQ(exported.cellCount(), 4000u);
    EXPECT_EQ(exported.times, (std::vector<double>{1000.0}));
    ASSERT_TRUE(exported.field("T"));
    VolumeReadOptions options;
    options.grid = "T";
    options.spacing = 0.25;
    options.interpolation = "cell";
    const auto fromVtk = readVolume(vtk, options);
    options.timeStep = 2;
    const auto fromCase = readVolume(dir, options);
    ASSERT_EQ(fromVtk->dims(), fromCase->dims());
    const auto a = fromVtk->values<float>(), b = fromCase->values<float>();
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-4) << i;
    // Point mode reads the export's own point data (OpenFOAM's interpolation): smooth, in range.
    options.interpolation = "point";
    options.timeStep.reset();
    const auto points = readVolume(vtk, options);
    // Interpolation is a convex combination: the volume stays within the point data's range
    // (which includes the 600 K heater patch, where OpenFOAM puts boundary values on the points).
    const UnstructuredField* pointT = nullptr;
    for (const UnstructuredField& f : exported.fields) {
        if (f.name == "T" && f.location == FieldLocation::Point) pointT = &f;
    }
    ASSERT_TRUE(pointT);
    const auto [lo, hi] = std::minmax_element(pointT->steps[0].begin(), pointT->steps[0].end());
    const ValueRange smooth = points->valueRange();
    EXPECT_GE(smooth.min, *lo - 1e-3);
    EXPECT_LE(smooth.max, *hi + 1e-3);
    EXPECT_GT(smooth.max, fromVtk->valueRange().max);  // the heater's boundary value shows
    // The registry lists the export's fields, cell data first.
    const VolumeFileContents contents = volumeImporterFor(vtk).contents(vtk);
    ASSERT_FALSE(contents.arrays.empty());
    EXPECT_EQ(contents.arrays.front().kind, "cell_data");
}

/// kitchen.vtk / office.binary.vtk are axis-aligned STRUCTURED_GRIDs that bauvox's own reader
/// resamples trilinearly; the same file as a mesh of hexahedra with point interpolation is
/// trilinear in each cell too, so both must agree wherever the regular grid samples.
void expectMeshPathMatchesRectilinearPath(const fs::path& file, const std::string& array) {
    const auto rectilinear = readVtkLegacy(file, {.array = array, .maxUpsampling = 4, .progress = {}});
    const UnstructuredMesh mesh = readUnstructuredMesh(file);
    EXPECT_GT(mesh.cellCount(), 1000u);
    const Volume& v = *rectilinear;
    std::mt19937 random(12);
    std::vector<glm::dvec3> positions;
    std::vector<double> expected;
    for (int n = 0; n < 400; ++n) {
        const std::uint64_t i = random() % v.dims()[0], j = random() % v.dims()[1], k = random() % v.dims()[2];
        positions.push_back(v.origin() + v.spacing() * glm::dvec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)));
        expected.push_back(v.valueAt(i, j, k));
    }
    UnstructuredResampleOptions options;
    options.field = array;
    options.interpolation = CellInterpolation::Point;
    const std::vector<double> got = sampleUnstructured(mesh, positions, options);
    for (std::size_t n = 0; n < positions.size(); ++n) {
        ASSERT_NEAR(got[n], expected[n], 1e-4 * (std::abs(expected[n]) + 1.0)) << file << " at " << positions[n].x << " " << positions[n].y << " " << positions[n].z;
    }
}

TEST(VtkMesh, kitchenAsAMeshMatchesTheRectilinearReader) { expectMeshPathMatchesRectilinearPath(sharedData("cfd/kitchen.vtk"), "h1"); }

TEST(VtkMesh, officeAsAMeshMatchesTheRectilinearReader) {
    expectMeshPathMatchesRectilinearPath(sharedData("cfd/office.binary.vtk"), "scalars");
}

double linear(const glm::dvec3& p) { return 1.0 + 2.0 * p.x - 0.5 * p.y + 3.0 * p.z; }

/// The points of the hand-written meshes: a unit cube (0-7), a pyramid apex above it (8) and two
/// points beside it (9, 10).
const std::vector<glm::dvec3> kPoints{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
                                      {0.5, 0.5, 2}, {2, 0, 0}, {2, 1, 0}};

std::string pointList(const char* separator = "\n") {
    std::string s;
    for (const glm::dvec3& p : kPoints) s += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + separator;
    return s;
}

std::string linearValues() {
    std::string s;
    for (const glm::dvec3& p : kPoints) s += std::to_string(linear(p)) + " ";
    return s;
}

/// Resamples @p file's field f by point interpolation and checks it against linear() wherever a
/// sample is set; returns the number of samples set.
std::uint64_t expectLinear(const fs::path& file) {
    const UnstructuredMesh mesh = readUnstructuredMesh(file);
    UnstructuredResampleOptions options;
    options.field = "f";
    options.spacing = 0.125;
    options.interpolation = CellInterpolation::Point;
    const auto result = resampleUnstructured(mesh, options);
    const Volume& v = *result.volume;
    for (std::uint64_t k = 0; k < v.dims()[2]; ++k)
        for (std::uint64_t j = 0; j < v.dims()[1]; ++j)
            for (std::uint64_t i = 0; i < v.dims()[0]; ++i) {
                const double value = v.valueAt(i, j, k);
                if (std::isnan(value)) continue;
                const glm::dvec3 p = v.origin() + v.spacing() * glm::dvec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
                EXPECT_NEAR(value, linear(p), 1e-4) << file << " " << p.x << " " << p.y << " " << p.z;
            }
    return result.filledVoxels;
}

TEST(VtkMesh, legacyUnstructuredGridWithEveryCellTypeAndBothLayouts) {
    // A unit-cube hexahedron, a pyramid on top of it and beside it the tetrahedron 1-9-10-5:
    // version 4.2 (CELLS with sizes) with the tetrahedron written as a VTK_POLYHEDRON of four
    // triangles and a triangle that is skipped; version 5.1 (OFFSETS / CONNECTIVITY) with it as a
    // VTK_TETRA. Both cover the same region with the same linear field.
    TempDir dir;
    const std::string header = "# vtk DataFile Version 4.2\nhand made\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 11 double\n" + pointList();
    const std::string cells42 = "CELLS 4 37\n8 0 1 2 3 4 5 6 7\n5 4 5 6 7 8\n17 4 3 1 9 10 3 1 5 9 3 9 5 10 3 10 5 1\n3 0 1 4\n";
    const std::string types = "CELL_TYPES 4\n12\n14\n42\n5\n";
    const std::string data = "POINT_DATA 11\nSCALARS f double 1\nLOOKUP_TABLE default\n" + linearValues() + "\n";
    const fs::path v42 = writeFile(dir / "mixed42.vtk", header + cells42 + types + data);
    const UnstructuredMesh mesh = readUnstructuredMesh(v42);
    ASSERT_EQ(mesh.cellCount(), 3u);
    EXPECT_EQ(mesh.shapes[0], CellShape::Hexahedron);
    EXPECT_EQ(mesh.shapes[1], CellShape::Pyramid);
    EXPECT_EQ(mesh.shapes[2], CellShape::Polyhedron);
    EXPECT_EQ(mesh.skippedCells, 1u);
    const std::uint64_t filled42 = expectLinear(v42);
    EXPECT_GT(filled42, 9u * 9u * 9u);  // more than the cube's samples

    const std::string v51text = "# vtk DataFile Version 5.1\nhand made\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 11 double\n" + pointList() +
                                "CELLS 4 17\nOFFSETS vtktypeint64\n0 8 13 17\nCONNECTIVITY vtktypeint64\n0 1 2 3 4 5 6 7 4 5 6 7 8 1 9 10 5\n"
                                "CELL_TYPES 3\n12\n14\n10\n" + data;
    const fs::path v51 = writeFile(dir / "mixed51.vtk", v51text);
    const UnstructuredMesh mesh51 = readUnstructuredMesh(v51);
    ASSERT_EQ(mesh51.cellCount(), 3u);
    EXPECT_EQ(mesh51.shapes[2], CellShape::Tetra);
    EXPECT_EQ(expectLinear(v51), filled42);
}

TEST(VtkMesh, xmlUnstructuredStructuredAndParallelFiles) {
    TempDir dir;
    const std::string pointsXml = "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" + pointList(" ") + "</DataArray></Points>";
    const std::string fieldXml = "<PointData Scalars=\"f\"><DataArray type=\"Float64\" Name=\"f\" format=\"ascii\">" + linearValues() + "</DataArray></PointData>";
    const std::string vtu = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
                            "<UnstructuredGrid><Piece NumberOfPoints=\"11\" NumberOfCells=\"3\">" + fieldXml + pointsXml +
                            "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3 4 5 6 7 4 5 6 7 8 1 9 10 5</DataArray>"
                            "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">8 13 17</DataArray>"
                            "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">12 14 10</DataArray></Cells></Piece></UnstructuredGrid></VTKFile>\n";
    const fs::path vtuFile = writeFile(dir / "cells.vtu", vtu);
    EXPECT_EQ(volumeImporterFor(vtuFile).format(), "vtu");
    const std::uint64_t filled = expectLinear(vtuFile);
    EXPECT_GT(filled, 9u * 9u * 9u);

    // Two pieces of the same mesh in a .pvtu: the same samples.
    const std::string pvtu = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
                             "<PUnstructuredGrid GhostLevel=\"0\"><PPointData Scalars=\"f\"><PDataArray type=\"Float64\" Name=\"f\"/></PPointData>"
                             "<PPoints><PDataArray type=\"Float64\" NumberOfComponents=\"3\"/></PPoints>"
                             "<Piece Source=\"cells.vtu\"/></PUnstructuredGrid></VTKFile>\n";
    const fs::path pvtuFile = writeFile(dir / "cells.pvtu", pvtu);
    EXPECT_EQ(volumeImporterFor(pvtuFile).format(), "pvtu");
    EXPECT_EQ(expectLinear(pvtuFile), filled);

    // A curvilinear (sheared) 3 x 2 x 2 structured grid.
    std::string pts, values;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 3; ++i) {
                const glm::dvec3 p(i + 0.3 * j, j + 0.2 * k, k + 0.1 * i);
                pts += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + " ";
                values += std::to_string(linear(p)) + " ";
            }
    const std::string vts = "<?xml version=\"1.0\"?>\n<VTKFile type=\"StructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">"
                            "<StructuredGrid WholeExtent=\"0 2 0 1 0 1\"><Piece Extent=\"0 2 0 1 0 1\"><PointData>"
                            "<DataArray type=\"Float64\" Name=\"f\" format=\"ascii\">" + values + "</DataArray></PointData>"
                            "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" + pts +
                            "</DataArray></Points></Piece></StructuredGrid></VTKFile>\n";
    const fs::path vtsFile = writeFile(dir / "sheared.vts", vts);
    EXPECT_EQ(volumeImporterFor(vtsFile).format(), "vts");
    EXPECT_EQ(readUnstructuredMesh(vtsFile).cellCount(), 2u);
    EXPECT_GT(expectLinear(vtsFile), 100u);
}

TEST(VtkMesh, voxelsAndQuadraticCellsAreReadByTheirCorners) {
    // A VTK_VOXEL (corners x fastest: 2-3 and 6-7 swapped against a hexahedron) over the unit
    // cube and a VTK_QUADRATIC_TETRA (4 corners, then 6 edge midpoints) beside it: with a linear
    // field both reproduce it exactly, which a wrong corner order would not (a twisted cell).
    TempDir dir;
    std::vector<glm::dvec3> pts{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1},
                                {2, 0, 0}, {1, 1, 0.5}, {1, 0, 1.5}};
    const glm::dvec3 a(1, 0, 0), b(2, 0, 0), c(1, 1, 0.5), d(1, 0, 1.5);  // the tetra's corners 1, 8, 9, 10
    for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}, std::pair{a, d}, std::pair{b, d}, std::pair{c, d}}) {
        pts.push_back(0.5 * (p + q));
    }
    std::string coords, values;
    for (const glm::dvec3& p : pts) {
        coords += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + " ";
        values += std::to_string(linear(p)) + " ";
    }
    const std::string vtu = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
                            "<UnstructuredGrid><Piece NumberOfPoints=\"" + std::to_string(pts.size()) + "\" NumberOfCells=\"2\">"
                            "<PointData><DataArray type=\"Float64\" Name=\"f\" format=\"ascii\">" + values + "</DataArray></PointData>"
                            "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" + coords + "</DataArray></Points>"
                            "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3 4 5 6 7 1 8 9 10 11 12 13 14 15 16</DataArray>"
                            "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">8 18</DataArray>"
                            "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">11 24</DataArray></Cells></Piece></UnstructuredGrid></VTKFile>\n";
    const fs::path file = writeFile(dir / "voxel.vtu", vtu);
    const UnstructuredMesh mesh = readUnstructuredMesh(file);
    ASSERT_EQ(mesh.cellCount(), 2u);
    EXPECT_EQ(mesh.shapes[0], CellShape::Hexahedron);
    EXPECT_EQ(mesh.shapes[1], CellShape::Tetra);
    EXPECT_EQ(std::vector<std::uint64_t>(mesh.cellPoints.begin(), mesh.cellPoints.begin() + 8), (std::vector<std::uint64_t>{0, 1, 3, 2, 4, 5, 7, 6}));
    EXPECT_GT(expectLinear(file), 9u * 9u * 9u);  // the whole cube and some of the tetra, all exact
}

TEST(VtkMesh, curvilinearLegacyStructuredGridGoesThroughTheMeshPath) {
    // Before, bauvox refused a STRUCTURED_GRID that is not axis-aligned; now it is a mesh.
    TempDir dir;
    std::string text = "# vtk DataFile Version 3.0\nsheared\nASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS 2 2 2\nPOINTS 8 double\n";
    std::string values;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) {
                const glm::dvec3 p(i + 0.5 * j, j, k + 0.25 * i);
                text += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
                values += std::to_string(linear(p)) + "\n";
            }
    text += "POINT_DATA 8\nSCALARS f double\nLOOKUP_TABLE default\n" + values;
    const fs::path file = writeFile(dir / "sheared.vtk", text);
    VolumeReadOptions options;
    options.spacing = 0.1;
    const auto volume = readVolume(file, options);
    EXPECT_EQ(volume->name(), "f");
    std::uint64_t set = 0;
    for (std::uint64_t k = 0; k < volume->dims()[2]; ++k)
        for (std::uint64_t j = 0; j < volume->dims()[1]; ++j)
            for (std::uint64_t i = 0; i < volume->dims()[0]; ++i) {
                const double v = volume->valueAt(i, j, k);
                if (std::isnan(v)) continue;
                ++set;
                const glm::dvec3 p = volume->origin() + 0.1 * glm::dvec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
                ASSERT_NEAR(v, linear(p), 1e-4);
            }
    EXPECT_GT(set, 500u);
}

TEST(VtkMesh, hostileFilesEndInCleanErrorsAndPrintNothing) {
    const ThroughTheReaderProcess reader;
    TempDir dir;
    const std::string full = test::readFile(sharedData((kHotRoom / "VTK/hotroom_1000.vtk").string()));
    ASSERT_GT(full.size(), 100000u);
    const std::vector<std::pair<fs::path, std::string>> cases{
        {dir / "truncated.vtk", full.substr(0, 100000)},
        {dir / "header-only.vtk", full.substr(0, 200)},
        {dir / "garbage.vtu", "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\"><UnstructuredGrid><Piece NumberOfPoints=\"9999999\" NumberOfCells=\"3\">"
                              "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">1 2 3</DataArray></Points></Piece>"},
        {dir / "binary-garbage.vtu", "<VTKFile type=\"UnstructuredGrid\"" + std::string(3000, '\x01')},
        {dir / "wrongtype.vtu", "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\"></VTKFile>"},
        {dir / "missing-piece.pvtu", "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\"><PUnstructuredGrid><Piece Source=\"nowhere.vtu\"/></PUnstructuredGrid></VTKFile>"},
    };
    for (const auto& [caseFile, bytes] : cases) {
        const fs::path file = caseFile;  // a named copy: clang 14 cannot capture structured bindings
        writeFile(file, bytes);
        testing::internal::CaptureStderr();
        testing::internal::CaptureStdout();
        const std::string message = fileErrorOf(file, [&] { readVolume(file, {}); });
        const std::string printed = testing::internal::GetCapturedStderr() + testing::internal::GetCapturedStdout();
        EXPECT_EQ(printed, "") << file;
        EXPECT_GT(message.size(), file.string().size() + 10) << message;
    }

    // Corrupt binary CELLS lists: one byte inserted 49,403 bytes into them makes VTK's legacy
    // reader segfault (found by mutating the file; the read runs in the reader process, so this is
    // an error, not a crash); a cell size of 0x10000 or 137 would shift every later cell. With
    // 0x10000 VTK reads far past its buffer: whether that crashes depends on the heap (in bauvox's
    // reader process it does, in a test binary's fork it did not), so either clean error counts.
    const std::size_t cells = full.find("\nCELLS 4000 36000\n") + 18;
    ASSERT_EQ(full.substr(cells, 4), std::string("\0\0\0\x08", 4));
    for (const auto& [name, at, length, bytesThere, fragment] :
         {std::tuple{"crashing.vtk", cells + 49403, std::size_t{0}, std::string("G"), "the VTK library crashed while reading it (SIGSEGV)"},
          std::tuple{"huge-cell.vtk", cells, std::size_t{4}, std::string("\0\x01\0\0", 4), "cell 0: a hexahedron with 65536 points|the VTK library crashed while reading it (SIGSEGV)"},
          std::tuple{"shifted.vtk", cells, std::size_t{4}, std::string("\0\0\0\x89", 4), "cell 0: a hexahedron with 137 points"}}) {
        std::string bytes = full;
        bytes.replace(at, length, bytesThere);
        const fs::path file = writeFile(dir / name, bytes);
        testing::internal::CaptureStderr();
        EXPECT_TRUE(hasOneOf(fileErrorOf(file, [&] { readVolume(file, {}); }), fragment)) << name;
        EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << name;
        // A trusted read runs in-process, but VTK's part of it still in the reader process (its
        // job "unstructured-mesh"): the same error.
        const ThroughTheReaderProcess trusted(true);
        testing::internal::CaptureStderr();
        EXPECT_TRUE(hasOneOf(fileErrorOf(file, [&] { readVolume(file, {}); }), fragment)) << name << " (trusted)";
        EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << name << " (trusted)";
    }

    // Counts no file of this size can back are refused before VTK allocates for them.
    const std::vector<std::pair<fs::path, std::string>> huge{
        {dir / "huge-points.vtk", "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 4000000000000 float\n\x01\x02"},
        {dir / "huge-cells.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 1 float\n0 0 0\nCELLS 1 99999999999\n1 0\n"},
        {dir / "huge.vtu", "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\"><UnstructuredGrid><Piece NumberOfPoints=\"123456789012\" NumberOfCells=\"1\"></Piece></UnstructuredGrid></VTKFile>"},
    };
    for (const auto& [caseFile, bytes] : huge) {
        const fs::path file = caseFile;  // a named copy: clang 14 cannot capture structured bindings
        writeFile(file, bytes);
        EXPECT_NE(fileErrorOf(file, [&] { readVolume(file, {}); }).find("more than the file's"), std::string::npos) << file;
    }

    // An OpenFOAM case whose points file is cut short.
    const fs::path source = sharedData(kHotRoom.string());
    const fs::path broken = dir / "case";
    fs::create_directories(broken / "constant/polyMesh");
    fs::create_directories(broken / "system");
    fs::create_directories(broken / "0");
    for (const char* f : {"system/controlDict", "constant/polyMesh/faces", "constant/polyMesh/owner", "constant/polyMesh/neighbour",
                          "constant/polyMesh/boundary", "0/T"}) {
        fs::copy_file(source / f, broken / f);
    }
    const std::string points = test::readFile(source / "constant/polyMesh/points");
    writeFile(broken / "constant/polyMesh/points", points.substr(0, points.size() / 2));
    testing::internal::CaptureStderr();
    const std::string message = fileErrorOf(broken, [&] { readVolume(broken, {}); });
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    EXPECT_GT(message.size(), broken.string().size() + 10) << message;
    // ... and one whose points list claims more points than its bytes hold.
    writeFile(broken / "constant/polyMesh/points", "FoamFile\n{\n    class vectorField;\n}\n\n99999999999\n(\n(0 0 0)\n)\n");
    EXPECT_NE(fileErrorOf(broken, [&] { readVolume(broken, {}); }).find("the list declares 99999999999 values"), std::string::npos);
    // A missing time step and a bad interpolation name.
    VolumeReadOptions options;
    options.timeStep = 7;
    EXPECT_NE(fileErrorOf(source, [&] { readVolume(source, options); }).find("time step 7 does not exist (the case has 3 times)"), std::string::npos);
    options.timeStep.reset();
    options.interpolation = "nearest";
    EXPECT_NE(fileErrorOf(source, [&] { readVolume(source, options); }).find("interpolation is cell or point"), std::string::npos);
}

}  // namespace
}  // namespace bauvox::importers
