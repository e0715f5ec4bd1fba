// Decomposed OpenFOAM cases (processor*/ folders, no reconstructed mesh). No OpenFOAM here, so
// the test writes a small non-uniform hex block in OpenFOAM's ASCII format twice: as one mesh, and
// split along x over three processors the way decomposePar writes it (each processor's own points,
// faces in upper-triangular order, the boundary with its processor patches, the neighbour side's
// faces reversed), with the same fields. The decomposed read must equal the reconstructed one at
// every sample, by cell and by point interpolation, and the cell values must be the generator's.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "ImporterTestSupport.hpp"
#include "MeshTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/UnstructuredFile.hpp"
#include "bauvox/importers/UnstructuredResampler.hpp"
#include "bauvox/importers/VolumeImporter.hpp"

namespace bauvox::importers {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::writeFile;

/// The block's grid lines (non-uniform, so no sample of spacing 0.17 lies on a face).
const std::vector<double> kXs{0.0, 0.7, 1.5, 2.6, 3.2}, kYs{0.0, 0.8, 2.0}, kZs{0.0, 1.1, 1.9};
const std::vector<double> kTimes{0.0, 2.5};
const std::vector<const char*> kTimeNames{"0", "2.5"};
/// Processor p holds the cells with i in [kSplit[p], kSplit[p + 1]).
const std::vector<int> kSplit{0, 2, 3, 4};

int nx() { return static_cast<int>(kXs.size()) - 1; }
int ny() { return static_cast<int>(kYs.size()) - 1; }
int nz() { return static_cast<int>(kZs.size()) - 1; }

glm::dvec3 centre(int i, int j, int k) { return {0.5 * (kXs[i] + kXs[i + 1]), 0.5 * (kYs[j] + kYs[j + 1]), 0.5 * (kZs[k] + kZs[k + 1])}; }
double temperature(const glm::dvec3& c, double t) { return 300 + c.x * c.x + 2 * c.y - 0.5 * c.z + 3 * t; }
glm::dvec3 velocity(const glm::dvec3& c, double t) { return {c.x, c.y * c.z, t}; }

std::string number(double v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);
    return text;
}

std::string header(const char* cls, const char* location, const char* object) {
    return std::string("FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       ") + cls + ";\n    location    \"" + location +
           "\";\n    object      " + object + ";\n}\n\n";
}

using Face = std::vector<int>;

/// OpenFOAM's reverseFace: the first point kept, the others in reverse order.
Face reversed(const Face& f) { return {f[0], f[3], f[2], f[1]}; }

/// The mesh of the cells i0 <= i < i1 (all j, k), as one processor (or, for the whole range, the
/// reconstructed case) holds it.
struct LocalMesh {
    int i0 = 0, i1 = 0;
    int lx() const { return i1 - i0; }
    int point(int li, int j, int k) const { return li + (lx() + 1) * (j + (ny() + 1) * k); }
    int cell(int li, int j, int k) const { return li + lx() * (j + ny() * k); }
    /// The face on the + side of the cell along @p axis, its normal pointing +axis.
    Face plusFace(int li, int j, int k, int axis) const {
        switch (axis) {
        case 0: return {point(li + 1, j, k), point(li + 1, j + 1, k), point(li + 1, j + 1, k + 1), point(li + 1, j, k + 1)};
        case 1: return {point(li, j + 1, k), point(li, j + 1, k + 1), point(li + 1, j + 1, k + 1), point(li + 1, j + 1, k)};
        default: return {point(li, j, k + 1), point(li + 1, j, k + 1), point(li + 1, j + 1, k + 1), point(li, j + 1, k + 1)};
        }
    }
    /// The face on the - side, its normal pointing -axis (out of the cell).
    Face minusFace(int li, int j, int k, int axis) const {
        const int di = axis == 0, dj = axis == 1, dk = axis == 2;
        return reversed(plusFace(li - di, j - dj, k - dk, axis));
    }
};

struct Patch {
    std::string name, type;
    std::vector<Face> faces;
    std::vector<int> owners;
    int neighbourProc = -1;
};

/// Writes constant/polyMesh and the time directories of the cells [i0, i1) under @p dir; @p proc
/// is the processor number (-1: the reconstructed case).
void writeMesh(const fs::path& dir, int i0, int i1, int proc) {
    const LocalMesh m{i0, i1};
    fs::create_directories(dir / "constant" / "polyMesh");
    std::string points;
    int pointCount = 0;
    for (int k = 0; k <= nz(); ++k)
        for (int j = 0; j <= ny(); ++j)
            for (int li = 0; li <= m.lx(); ++li, ++pointCount) points += "(" + number(kXs[i0 + li]) + " " + number(kYs[j]) + " " + number(kZs[k]) + ")\n";
    std::vector<Face> faces;
    std::vector<int> owner, neighbour;
    // Internal faces, ordered by owner and then neighbour (upper-triangular), owner -> neighbour.
    for (int k = 0; k < nz(); ++k)
        for (int j = 0; j < ny(); ++j)
            for (int li = 0; li < m.lx(); ++li) {
                const int c = m.cell(li, j, k);
                if (li + 1 < m.lx()) faces.push_back(m.plusFace(li, j, k, 0)), owner.push_back(c), neighbour.push_back(m.cell(li + 1, j, k));
                if (j + 1 < ny()) faces.push_back(m.plusFace(li, j, k, 1)), owner.push_back(c), neighbour.push_back(m.cell(li, j + 1, k));
                if (k + 1 < nz()) faces.push_back(m.plusFace(li, j, k, 2)), owner.push_back(c), neighbour.push_back(m.cell(li, j, k + 1));
            }
    const int internalFaces = static_cast<int>(faces.size());
    std::vector<Patch> patches{{"walls", "wall", {}, {}, -1}};
    for (int k = 0; k < nz(); ++k)
        for (int j = 0; j < ny(); ++j)
            for (int li = 0; li < m.lx(); ++li) {
                const int i = i0 + li, c = m.cell(li, j, k);
                auto wall = [&](Face f) { patches[0].faces.push_back(std::move(f)), patches[0].owners.push_back(c); };
                if (i == 0) wall(m.minusFace(li, j, k, 0));
                if (i == nx() - 1) wall(m.plusFace(li, j, k, 0));
                if (j == 0) wall(m.minusFace(li, j, k, 1));
                if (j == ny() - 1) wall(m.plusFace(li, j, k, 1));
                if (k == 0) wall(m.minusFace(li, j, k, 2));
                if (k == nz() - 1) wall(m.plusFace(li, j, k, 2));
            }
    // Processor patches, lower neighbour first; the faces in the same (k, j) order on both sides,
    // as decomposePar writes them: the lower processor's with their original orientation (+x),
    // the higher one's reversed (pointing out of it, -x).
    if (proc >= 0) {
        for (const int q : {proc - 1, proc + 1}) {
            if (q < 0 || q + 1 >= static_cast<int>(kSplit.size())) continue;
            Patch p{"procBoundary" + std::to_string(proc) + "to" + std::to_string(q), "processor", {}, {}, q};
            for (int k = 0; k < nz(); ++k)
                for (int j = 0; j < ny(); ++j) {
                    const int li = q < proc ? 0 : m.lx() - 1;
                    p.faces.push_back(q < proc ? m.minusFace(li, j, k, 0) : m.plusFace(li, j, k, 0));
                    p.owners.push_back(m.cell(li, j, k));
                }
            patches.push_back(std::move(p));
        }
    }
    std::string boundary = std::to_string(patches.size()) + "\n(\n";
    int start = internalFaces;
    for (const Patch& p : patches) {
        boundary += "    " + p.name + "\n    {\n        type            " + p.type + ";\n";
        if (p.type == "processor") boundary += "        inGroups        List<word> 1(processor);\n";
        boundary += "        nFaces          " + std::to_string(p.faces.size()) + ";\n        startFace       " + std::to_string(start) + ";\n";
        if (p.type == "processor") {
            boundary += "        matchTolerance  0.0001;\n        myProcNo        " + std::to_string(proc) + ";\n        neighbProcNo    " +
                        std::to_string(p.neighbourProc) + ";\n";
        }
        boundary += "    }\n";
        start += static_cast<int>(p.faces.size());
        faces.insert(faces.end(), p.faces.begin(), p.faces.end());
        owner.insert(owner.end(), p.owners.begin(), p.owners.end());
    }
    boundary += ")\n";
    auto faceList = [&] {
        std::string s = std::to_string(faces.size()) + "\n(\n";
        for (const Face& f : faces) s += "4(" + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + " " + std::to_string(f[3]) + ")\n";
        return s + ")\n";
    };
    auto labels = [](const std::vector<int>& v) {
        std::string s = std::to_string(v.size()) + "\n(\n";
        for (const int x : v) s += std::to_string(x) + "\n";
        return s + ")\n";
    };
    const fs::path mesh = dir / "constant" / "polyMesh";
    writeFile(mesh / "points", header("vectorField", "constant/polyMesh", "points") + std::to_string(pointCount) + "\n(\n" + points + ")\n");
    writeFile(mesh / "faces", header("faceList", "constant/polyMesh", "faces") + faceList());
    writeFile(mesh / "owner", header("labelList", "constant/polyMesh", "owner") + labels(owner));
    writeFile(mesh / "neighbour", header("labelList", "constant/polyMesh", "neighbour") + labels(neighbour));
    writeFile(mesh / "boundary", header("polyBoundaryMesh", "constant/polyMesh", "boundary") + boundary);

    const int cells = m.lx() * ny() * nz();
    for (std::size_t t = 0; t < kTimes.size(); ++t) {
        std::string temperatures, velocities;
        for (int k = 0; k < nz(); ++k)
            for (int j = 0; j < ny(); ++j)
                for (int li = 0; li < m.lx(); ++li) {
                    const glm::dvec3 c = centre(i0 + li, j, k);
                    temperatures += number(temperature(c, kTimes[t])) + "\n";
                    const glm::dvec3 u = velocity(c, kTimes[t]);
                    // (Appended piecewise: GCC 12's -Wrestrict misfires on "literal" + std::string here.)
                    velocities.append("(").append(number(u.x)).append(" ").append(number(u.y)).append(" ").append(number(u.z)).append(")\n");
                }
        auto boundaryField = [&](const std::string& value) {
            std::string s = "boundaryField\n{\n";
            for (const Patch& p : patches) {
                s += "    " + p.name + "\n    {\n        type            " + (p.type == "processor" ? "processor" : "fixedValue") + ";\n        value           uniform " +
                     value + ";\n    }\n";
            }
            return s + "}\n";
        };
        const fs::path time = dir / kTimeNames[t];
        fs::create_directories(time);
        writeFile(time / "T", header("volScalarField", kTimeNames[t], "T") + "dimensions      [0 0 0 1 0 0 0];\n\ninternalField   nonuniform List<scalar> " +
                                  std::to_string(cells) + "\n(\n" + temperatures + ")\n;\n\n" + boundaryField("300"));
        writeFile(time / "U", header("volVectorField", kTimeNames[t], "U") + "dimensions      [0 1 -1 0 0 0 0];\n\ninternalField   nonuniform List<vector> " +
                                  std::to_string(cells) + "\n(\n" + velocities + ")\n;\n\n" + boundaryField("(0 0 0)"));
    }
}

void writeControlDict(const fs::path& caseDir) {
    writeFile(caseDir / "system" / "controlDict", header("dictionary", "system", "controlDict") +
                                                      "application     icoFoam;\nstartFrom       startTime;\nstartTime       0;\nstopAt          endTime;\n"
                                                      "endTime         2.5;\ndeltaT          0.5;\nwriteControl    timeStep;\nwriteInterval   5;\n");
}

/// The block as one reconstructed case, and decomposed over the processors of kSplit.
struct Cases {
    TempDir dir;
    fs::path reconstructed = dir / "reconstructed", decomposed = dir / "decomposed";
    Cases() {
        fs::create_directories(reconstructed / "system");
        fs::create_directories(decomposed / "system");
        writeControlDict(reconstructed);
        writeControlDict(decomposed);
        writeMesh(reconstructed, 0, nx(), -1);
        for (std::size_t p = 0; p + 1 < kSplit.size(); ++p) {
            writeMesh(decomposed / ("processor" + std::to_string(p)), kSplit[p], kSplit[p + 1], static_cast<int>(p));
        }
    }
};

TEST(OpenFoamDecomposed, readsTheSameCellsTimesAndFieldsAsTheReconstructedCase) {
    const Cases cases;
    const UnstructuredMesh whole = readUnstructuredMesh(cases.reconstructed);
    const UnstructuredMesh split = readUnstructuredMesh(cases.decomposed);
    ASSERT_EQ(whole.cellCount(), static_cast<std::size_t>(nx() * ny() * nz()));
    EXPECT_EQ(split.cellCount(), whole.cellCount());
    // The processors' copies of the points on their boundaries are joined again.
    EXPECT_EQ(split.points.size(), whole.points.size());
    EXPECT_EQ(split.times, kTimes);
    EXPECT_EQ(whole.times, kTimes);
    ASSERT_NE(split.field("T"), nullptr);
    ASSERT_NE(split.field("U"), nullptr);
    EXPECT_EQ(split.field("U")->components, 3);
    EXPECT_EQ(volumeImporterFor(cases.decomposed).format(), "openfoam");
    // Only VTK's part in the reader process: the same mesh.
    {
        const test::ThroughTheReaderProcess reader(true);
        test::expectSameMesh(readUnstructuredMesh(cases.decomposed), split, "decomposed, through the reader process");
    }
}

TEST(OpenFoamDecomposed, equalsTheReconstructedCaseAtEverySample) {
    const Cases cases;
    const UnstructuredMesh whole = readUnstructuredMesh(cases.reconstructed);
    const UnstructuredMesh split = readUnstructuredMesh(cases.decomposed);
    for (const std::string field : {"T", "U[1]", "U"}) {
        for (const CellInterpolation interpolation : {CellInterpolation::Cell, CellInterpolation::Point}) {
            UnstructuredResampleOptions options;
            options.field = field;
            options.spacing = 0.17;
            options.interpolation = interpolation;
            const auto a = resampleUnstructured(whole, options).volume;
            const auto b = resampleUnstructured(split, options).volume;
            ASSERT_EQ(a->dims(), b->dims());
            ASSERT_EQ(a->timeStepCount(), kTimes.size());
            ASSERT_EQ(b->timeStepCount(), kTimes.size());
            EXPECT_EQ(b->times(), kTimes);
            const Dims3 d = a->dims();
            std::uint64_t compared = 0;
            for (std::size_t s = 0; s < kTimes.size(); ++s)
                for (std::uint64_t k = 0; k < d[2]; ++k)
                    for (std::uint64_t j = 0; j < d[1]; ++j)
                        for (std::uint64_t i = 0; i < d[0]; ++i) {
                            const double va = a->valueAt(i, j, k, s), vb = b->valueAt(i, j, k, s);
                            ASSERT_FALSE(std::isnan(va)) << "every sample lies in the block";
                            if (interpolation == CellInterpolation::Cell) {
                                // The same cell holds the sample in both: the very same value.
                                ASSERT_EQ(va, vb) << field << " at " << i << " " << j << " " << k << " step " << s;
                            } else {
                                // Points averaged from the same cells, in another order.
                                ASSERT_NEAR(va, vb, 1e-5 * std::max(1.0, std::abs(va))) << field << " at " << i << " " << j << " " << k << " step " << s;
                            }
                            ++compared;
                        }
            EXPECT_EQ(compared, kTimes.size() * d[0] * d[1] * d[2]);
        }
    }
}

TEST(OpenFoamDecomposed, cellValuesAreTheGeneratorsAtEverySample) {
    // The generated case itself checked: each sample has its cell's temperature.
    const Cases cases;
    const UnstructuredMesh split = readUnstructuredMesh(cases.decomposed);
    UnstructuredResampleOptions options;
    options.field = "T";
    options.spacing = 0.17;
    options.interpolation = CellInterpolation::Cell;
    const auto v = resampleUnstructured(split, options).volume;
    auto cellOf = [](const std::vector<double>& lines, double x) {
        int c = 0;
        while (c + 2 < static_cast<int>(lines.size()) && x > lines[static_cast<std::size_t>(c) + 1]) ++c;
        return c;
    };
    for (std::size_t s = 0; s < kTimes.size(); ++s)
        for (std::uint64_t k = 0; k < v->dims()[2]; ++k)
            for (std::uint64_t j = 0; j < v->dims()[1]; ++j)
                for (std::uint64_t i = 0; i < v->dims()[0]; ++i) {
                    const glm::dvec3 p = v->origin() + v->spacing() * glm::dvec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
                    const glm::dvec3 c = centre(cellOf(kXs, p.x), cellOf(kYs, p.y), cellOf(kZs, p.z));
                    ASSERT_EQ(v->valueAt(i, j, k, s), static_cast<double>(static_cast<float>(temperature(c, kTimes[s])))) << p.x << " " << p.y << " " << p.z;
                }
}

TEST(OpenFoamDecomposed, infoThroughTheExecutableAndADamagedProcessor) {
    const Cases cases;
    const auto info = test::runBauvox({"info", cases.decomposed.string(), "--json"});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find("\"format\":\"openfoam\""), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("\"cells\":16"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("\"times\":[0.0,2.5]"), std::string::npos) << info.out;
    // A processor whose owner list claims more labels than its file holds.
    const fs::path owner = cases.decomposed / "processor1" / "constant" / "polyMesh" / "owner";
    writeFile(owner, header("labelList", "constant/polyMesh", "owner") + "99999999\n(\n0\n1\n)\n");
    test::expectFileError([&] { (void)readUnstructuredMesh(cases.decomposed); }, owner, "declares 99999999 values");
    const auto bad = test::runBauvox({"info", cases.decomposed.string()});
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.err.find("bauvox: error: "), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace bauvox::importers
