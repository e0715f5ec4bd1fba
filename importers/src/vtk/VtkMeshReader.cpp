// The only file that includes VTK: its readers turn files into vtkDataSets, this file turns those
// into bauvox's UnstructuredMesh and VTK's complaints into FileErrors.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include <vtkCallbackCommand.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkCompositeDataIterator.h>
#include <vtkDataArray.h>
#include <vtkDataReader.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkDummyController.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkInformation.h>
#include <vtkLogger.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOpenFOAMReader.h>
#include <vtkPOpenFOAMReader.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkStructuredGridReader.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridReader.h>
#include <vtkXMLPStructuredGridReader.h>
#include <vtkXMLPUnstructuredGridReader.h>
#include <vtkXMLStructuredGridReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include "VtkMeshReader.hpp"
#include "../reader/ReaderJobs.hpp"
#include "../unstructured/MeshSeries.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/ReaderProcess.hpp"

namespace bauvox::importers::detail {

namespace fs = std::filesystem;

namespace {

/// A time as OpenFOAM names its directory ("1000", "0.25").
std::string timeName(double t) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", t);
    return text;
}

/// A VTK message without its "ERROR: In /path/file.cxx, line 123\nvtkReader (0x...): " prefix,
/// on one line.
std::string cleanMessage(std::string message) {
    if (const std::size_t colon = message.find("): "); colon != std::string::npos) message = message.substr(colon + 3);
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
    std::replace(message.begin(), message.end(), '\n', ' ');
    // VTK quotes what it read ("Unrecognized keyword: ..."), raw.
    return escapeForMessage(message, 300);
}

/// VTK's global output window, replaced so that nothing reaches the terminal: messages are kept
/// for the FileError of the read that caused them.
class CapturingOutputWindow : public vtkOutputWindow {
public:
    static CapturingOutputWindow* New();
    vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow)

    void DisplayText(const char* text) override { keep(text, false); }
    void DisplayErrorText(const char* text) override { keep(text, true); }
    void DisplayWarningText(const char* text) override { keep(text, false); }
    void DisplayGenericWarningText(const char* text) override { keep(text, false); }
    void DisplayDebugText(const char*) override {}

    /// The first error message since the last take (without VTK's "ERROR: In file, line" prefix).
    std::string takeError() {
        std::string e = std::move(error_);
        error_.clear();
        return e;
    }

private:
    void keep(const char* text, bool isError) {
        if (!isError || !text || !error_.empty()) return;
        error_ = cleanMessage(text);
    }

    std::string error_;
};
vtkStandardNewMacro(CapturingOutputWindow)

/// VTK's output window and logger are process-wide: reads through VTK take this lock.
std::mutex& vtkMutex() {
    static std::mutex m;
    return m;
}

CapturingOutputWindow& outputWindow() {
    static vtkSmartPointer<CapturingOutputWindow> window = [] {
        vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
        auto w = vtkSmartPointer<CapturingOutputWindow>::New();
        vtkOutputWindow::SetInstance(w);
        return w;
    }();
    return *window;
}

/// Runs a reader's update and turns every failure it signals (error events, its error code, a
/// captured message) into a FileError.
class ReaderGuard {
public:
    ReaderGuard(const fs::path& file, vtkAlgorithm* reader) : file_(file), reader_(reader) {
        outputWindow().takeError();
        observer_->SetCallback(&ReaderGuard::onError);
        observer_->SetClientData(this);
        reader_->AddObserver(vtkCommand::ErrorEvent, observer_);
    }
    ~ReaderGuard() { reader_->RemoveObserver(observer_); }
    ReaderGuard(const ReaderGuard&) = delete;
    ReaderGuard& operator=(const ReaderGuard&) = delete;

    /// Throws when the reader reported a problem since the guard was made (or the last check).
    void check(const std::string& what) {
        std::string message = outputWindow().takeError();
        if (message.empty() && !event_.empty()) message = event_;
        const unsigned long code = reader_->GetErrorCode();
        if (message.empty() && code != 0) message = "VTK error code " + std::to_string(code);
        if (failed_ || code != 0 || !message.empty()) {
            throw FileError(file_, what + (message.empty() ? std::string() : ": " + message));
        }
    }

private:
    static void onError(vtkObject*, unsigned long, void* self, void* data) {
        auto* guard = static_cast<ReaderGuard*>(self);
        guard->failed_ = true;
        // An object with an ErrorEvent observer sends its message here instead of the output window.
        if (data && guard->event_.empty()) guard->event_ = cleanMessage(static_cast<const char*>(data));
    }

    fs::path file_;
    vtkAlgorithm* reader_;
    vtkNew<vtkCallbackCommand> observer_;
    bool failed_ = false;
    std::string event_;
};

/// The corner count and bauvox shape of a VTK 3-D cell type, or nullopt for the ones skipped.
struct CellMapping {
    CellShape shape;
    /// The corners bauvox keeps (the first ones) and the point count the VTK type has.
    int corners;
    int points;
};

std::optional<CellMapping> mapCellType(int type) {
    switch (type) {
    case VTK_TETRA: return CellMapping{CellShape::Tetra, 4, 4};
    case VTK_QUADRATIC_TETRA: return CellMapping{CellShape::Tetra, 4, 10};
    case VTK_HEXAHEDRON:
    case VTK_VOXEL: return CellMapping{CellShape::Hexahedron, 8, 8};
    case VTK_QUADRATIC_HEXAHEDRON: return CellMapping{CellShape::Hexahedron, 8, 20};
    case VTK_TRIQUADRATIC_HEXAHEDRON: return CellMapping{CellShape::Hexahedron, 8, 27};
    case VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON: return CellMapping{CellShape::Hexahedron, 8, 24};
    case VTK_WEDGE: return CellMapping{CellShape::Wedge, 6, 6};
    case VTK_QUADRATIC_WEDGE: return CellMapping{CellShape::Wedge, 6, 15};
    case VTK_QUADRATIC_LINEAR_WEDGE: return CellMapping{CellShape::Wedge, 6, 12};
    case VTK_BIQUADRATIC_QUADRATIC_WEDGE: return CellMapping{CellShape::Wedge, 6, 18};
    case VTK_PYRAMID: return CellMapping{CellShape::Pyramid, 5, 5};
    case VTK_QUADRATIC_PYRAMID: return CellMapping{CellShape::Pyramid, 5, 13};
    case VTK_POLYHEDRON: return CellMapping{CellShape::Polyhedron, 0, 0};
    default: return std::nullopt;
    }
}

bool isThreeDimensional(int type) {
    return type == VTK_HEXAGONAL_PRISM || type == VTK_PENTAGONAL_PRISM || type == VTK_LAGRANGE_TETRAHEDRON ||
           type == VTK_LAGRANGE_HEXAHEDRON || type == VTK_LAGRANGE_WEDGE || type == VTK_LAGRANGE_PYRAMID ||
           type == VTK_BEZIER_TETRAHEDRON || type == VTK_BEZIER_HEXAHEDRON || type == VTK_BEZIER_WEDGE || type == VTK_BEZIER_PYRAMID ||
           type == VTK_TRIQUADRATIC_PYRAMID || type == VTK_CONVEX_POINT_SET;
}

/// The cells of @p data that bauvox keeps, as ids into it; fills the mesh's points and cells.
std::vector<vtkIdType> copyGeometry(const fs::path& file, vtkDataSet& data, UnstructuredMesh& mesh) {
    const vtkIdType points = data.GetNumberOfPoints();
    const vtkIdType cells = data.GetNumberOfCells();
    if (points <= 0 || cells <= 0) throw FileError(file, "the mesh has no " + std::string(points <= 0 ? "points" : "cells"));
    checkAllocation(checkedMultiply(static_cast<std::uint64_t>(points), sizeof(glm::dvec3), "points"), "mesh points");
    checkAllocation(checkedMultiply(static_cast<std::uint64_t>(cells), 8 * sizeof(std::uint64_t) + 32, "cells"), "mesh cells");
    mesh.points.resize(static_cast<std::size_t>(points));
    for (vtkIdType p = 0; p < points; ++p) {
        std::array<double, 3> x{};
        data.GetPoint(p, x.data());
        mesh.points[static_cast<std::size_t>(p)] = {x[0], x[1], x[2]};
    }
    auto* grid = vtkUnstructuredGrid::SafeDownCast(&data);
    auto* structured = vtkStructuredGrid::SafeDownCast(&data);
    std::vector<vtkIdType> kept;
    vtkNew<vtkIdList> ids;
    std::vector<std::vector<std::uint64_t>> faces;
    for (vtkIdType c = 0; c < cells; ++c) {
        if (structured && !structured->IsCellVisible(c)) {
            ++mesh.skippedCells;
            continue;
        }
        const int type = data.GetCellType(c);
        const auto mapping = mapCellType(type);
        if (!mapping) {
            if (isThreeDimensional(type)) {
                throw FileError(file, "cell " + std::to_string(c) + ": VTK cell type " + std::to_string(type) + " is not supported");
            }
            ++mesh.skippedCells;
            continue;
        }
        if (mapping->shape == CellShape::Polyhedron) {
            if (!grid) throw FileError(file, "cell " + std::to_string(c) + ": a polyhedron outside an unstructured grid");
            vtkIdType faceCount = 0;
            const vtkIdType* stream = nullptr;
            grid->GetFaceStream(c, faceCount, stream);
            if (faceCount < 4 || !stream) throw FileError(file, "cell " + std::to_string(c) + ": a polyhedron with " + std::to_string(faceCount) + " faces");
            faces.assign(static_cast<std::size_t>(faceCount), {});
            for (vtkIdType f = 0; f < faceCount; ++f) {
                const vtkIdType n = *stream++;
                if (n < 3) throw FileError(file, "cell " + std::to_string(c) + ": polyhedron face " + std::to_string(f) + " has " + std::to_string(n) + " points");
                for (vtkIdType i = 0; i < n; ++i) {
                    const vtkIdType id = *stream++;
                    if (id < 0 || id >= points) throw FileError(file, "cell " + std::to_string(c) + ": point id " + std::to_string(id) + " out of range");
                    faces[static_cast<std::size_t>(f)].push_back(static_cast<std::uint64_t>(id));
                }
            }
            mesh.addPolyhedron(faces);
        } else {
            data.GetCellPoints(c, ids);
            // Exactly the type's count: a corrupt size would otherwise shift every later cell.
            if (ids->GetNumberOfIds() != mapping->points) {
                throw FileError(file, "cell " + std::to_string(c) + ": a " + std::string(cellShapeName(mapping->shape)) + " with " +
                                          std::to_string(ids->GetNumberOfIds()) + " points");
            }
            std::array<std::uint64_t, 8> corner{};
            for (int i = 0; i < mapping->corners; ++i) {
                const vtkIdType id = ids->GetId(i);
                if (id < 0 || id >= points) throw FileError(file, "cell " + std::to_string(c) + ": point id " + std::to_string(id) + " out of range");
                corner[static_cast<std::size_t>(i)] = static_cast<std::uint64_t>(id);
            }
            // A voxel's corners run x fastest: 2 and 3, 6 and 7 swap places against a hexahedron's.
            if (type == VTK_VOXEL) {
                std::swap(corner[2], corner[3]);
                std::swap(corner[6], corner[7]);
            }
            mesh.addCell(mapping->shape, corner.data(), static_cast<std::size_t>(mapping->corners));
        }
        kept.push_back(c);
    }
    if (kept.empty()) throw FileError(file, "no 3-D cells (" + std::to_string(mesh.skippedCells) + " lower-dimensional cells skipped)");
    return kept;
}

/// Copies every numeric array of @p attributes (point or cell data) as step @p step of the mesh's
/// fields, adding fields seen for the first time; @p kept maps cells (empty for point data).
void copyArrays(vtkFieldData* attributes, FieldLocation location, const std::vector<vtkIdType>& kept, std::size_t step,
                std::size_t stepCount, vtkIdType expectedTuples, UnstructuredMesh& mesh) {
    if (!attributes) return;
    for (int a = 0; a < attributes->GetNumberOfArrays(); ++a) {
        vtkDataArray* array = attributes->GetArray(a);
        if (!array) continue;  // string or other non-numeric arrays
        const std::string name = array->GetName() ? array->GetName() : "array" + std::to_string(a);
        const int components = array->GetNumberOfComponents();
        if (components < 1 || array->GetNumberOfTuples() != expectedTuples) continue;
        UnstructuredField* field = nullptr;
        for (UnstructuredField& f : mesh.fields) {
            if (f.name == name && f.location == location) field = &f;
        }
        if (!field) {
            mesh.fields.push_back({name, location, components, std::vector<std::vector<float>>(stepCount)});
            field = &mesh.fields.back();
        }
        if (field->components != components) continue;
        const std::uint64_t tuples = location == FieldLocation::Cell ? kept.size() : static_cast<std::uint64_t>(expectedTuples);
        checkAllocation(checkedMultiply(checkedMultiply(tuples, static_cast<std::uint64_t>(components), name), sizeof(float), name),
                        "field \"" + name + "\"");
        std::vector<float>& out = field->steps[step];
        out.resize(static_cast<std::size_t>(tuples * static_cast<std::uint64_t>(components)));
        for (std::uint64_t t = 0; t < tuples; ++t) {
            const vtkIdType source = location == FieldLocation::Cell ? kept[static_cast<std::size_t>(t)] : static_cast<vtkIdType>(t);
            for (int k = 0; k < components; ++k) {
                out[static_cast<std::size_t>(t * static_cast<std::uint64_t>(components) + static_cast<std::uint64_t>(k))] =
                    static_cast<float>(array->GetComponent(source, k));
            }
        }
    }
}

/// Cell fields first (the solver's own values), then point fields; each group in file order.
void orderFields(UnstructuredMesh& mesh) {
    std::stable_partition(mesh.fields.begin(), mesh.fields.end(), [](const UnstructuredField& f) { return f.location == FieldLocation::Cell; });
}

UnstructuredMesh convertDataSet(const fs::path& file, vtkDataSet& data) {
    UnstructuredMesh mesh;
    const std::vector<vtkIdType> kept = copyGeometry(file, data, mesh);
    copyArrays(data.GetCellData(), FieldLocation::Cell, kept, 0, 1, data.GetNumberOfCells(), mesh);
    copyArrays(data.GetPointData(), FieldLocation::Point, {}, 0, 1, data.GetNumberOfPoints(), mesh);
    orderFields(mesh);
    // foamToVTK and ParaView store the time as field data "TimeValue".
    if (vtkFieldData* fd = data.GetFieldData()) {
        if (vtkDataArray* time = fd->GetArray("TimeValue"); time && time->GetNumberOfTuples() >= 1) mesh.times = {time->GetComponent(0, 0)};
    }
    return mesh;
}

template <class Reader> UnstructuredMesh readWith(const fs::path& file, const std::string& what) {
    vtkNew<Reader> reader;
    reader->SetFileName(file.string().c_str());
    if constexpr (std::is_base_of_v<vtkDataReader, Reader>) {
        // The legacy readers keep only the first array of each kind unless told otherwise.
        reader->ReadAllScalarsOn();
        reader->ReadAllVectorsOn();
        reader->ReadAllNormalsOn();
        reader->ReadAllTensorsOn();
        reader->ReadAllColorScalarsOn();
        reader->ReadAllTCoordsOn();
        reader->ReadAllFieldsOn();
    }
    ReaderGuard guard(file, reader);
    reader->Update();
    guard.check("VTK could not read the " + what);
    vtkDataSet* data = vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
    if (!data) throw FileError(file, "VTK returned no " + what);
    return convertDataSet(file, *data);
}

/// The internal mesh of an OpenFOAM reader's output (its first unstructured block).
vtkUnstructuredGrid* internalMesh(vtkMultiBlockDataSet* blocks) {
    if (!blocks) return nullptr;
    for (unsigned b = 0; b < blocks->GetNumberOfBlocks(); ++b) {
        if (auto* grid = vtkUnstructuredGrid::SafeDownCast(blocks->GetBlock(b))) return grid;
    }
    return nullptr;
}

/// Joins the points a decomposed case's processors each have a copy of (those on processor
/// boundaries: decomposePar writes the same coordinates into every processor holding them), so
/// that cell values averaged to points see all of a point's cells, as in the reconstructed mesh.
/// Point fields keep the first copy's values.
void mergeCoincidentPoints(UnstructuredMesh& mesh) {
    struct Key {
        glm::dvec3 p;
        bool operator==(const Key& o) const noexcept { return p.x == o.p.x && p.y == o.p.y && p.z == o.p.z; }
    };
    struct KeyHash {
        std::size_t operator()(const Key& k) const noexcept {
            const std::hash<double> h;
            return h(k.p.x) ^ (h(k.p.y) * 0x9E3779B97F4A7C15ull) ^ (h(k.p.z) * 0xC2B2AE3D27D4EB4Full);
        }
    };
    std::unordered_map<Key, std::uint64_t, KeyHash> first;
    first.reserve(mesh.points.size());
    std::vector<std::uint64_t> newId(mesh.points.size());
    std::vector<std::uint64_t> kept;
    for (std::size_t p = 0; p < mesh.points.size(); ++p) {
        const auto [at, inserted] = first.try_emplace(Key{mesh.points[p]}, kept.size());
        if (inserted) kept.push_back(p);
        newId[p] = at->second;
    }
    if (kept.size() == mesh.points.size()) return;
    std::vector<glm::dvec3> points(kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i) points[i] = mesh.points[kept[i]];
    mesh.points = std::move(points);
    for (std::uint64_t& id : mesh.cellPoints) id = newId[id];
    for (std::uint64_t& id : mesh.facePoints) id = newId[id];
    for (UnstructuredField& f : mesh.fields) {
        if (f.location != FieldLocation::Point) continue;
        const auto components = static_cast<std::size_t>(f.components);
        for (std::vector<float>& values : f.steps) {
            if (values.empty()) continue;
            std::vector<float> merged(kept.size() * components);
            for (std::size_t i = 0; i < kept.size(); ++i) {
                std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(kept[i] * components), components, merged.begin() + static_cast<std::ptrdiff_t>(i * components));
            }
            values = std::move(merged);
        }
    }
}

UnstructuredMesh readOpenFoam(const fs::path& file, const UnstructuredReadOptions& options) {
    const fs::path controlDict = openFoamControlDict(file);
    const bool decomposed = isDecomposedOpenFoamCase(controlDict.parent_path().parent_path());
    vtkSmartPointer<vtkOpenFOAMReader> reader;
    if (decomposed) {
        // One process reads every processor directory and appends their meshes. Without MPI
        // initialised there is no global controller, and the reader dereferences it (measured:
        // SIGSEGV in RequestData): a dummy controller of one process stands in.
        auto parallel = vtkSmartPointer<vtkPOpenFOAMReader>::New();
        vtkNew<vtkDummyController> controller;
        parallel->SetController(controller);
        parallel->SetCaseType(vtkPOpenFOAMReader::DECOMPOSED_CASE);
        reader = parallel;
    } else {
        reader = vtkSmartPointer<vtkOpenFOAMReader>::New();
    }
    reader->SetFileName(controlDict.string().c_str());
    reader->SetSkipZeroTime(false);
    reader->SetCreateCellToPoint(0);   // the resampler averages to points itself when asked
    reader->SetDecomposePolyhedra(0);  // keep polyhedra whole: the resampler tests them exactly
    reader->SetCacheMesh(1);
    reader->SetReadZones(0);
    ReaderGuard guard(file, reader.Get());
    reader->UpdateInformation();
    guard.check(decomposed ? "VTK could not read the decomposed OpenFOAM case" : "VTK could not read the OpenFOAM case");
    reader->EnableAllCellArrays();
    reader->DisableAllPatchArrays();
    reader->SetPatchArrayStatus("internalMesh", 1);
    std::vector<double> times;
    if (vtkDoubleArray* values = reader->GetTimeValues()) {
        for (vtkIdType i = 0; i < values->GetNumberOfTuples(); ++i) times.push_back(values->GetValue(i));
    }
    if (times.empty()) times.push_back(0.0);  // a mesh without time directories
    std::vector<std::size_t> steps;
    if (options.timeStep) {
        if (*options.timeStep >= times.size()) {
            throw FileError(file, "time step " + std::to_string(*options.timeStep) + " does not exist (the case has " + std::to_string(times.size()) +
                                      (times.size() == 1 ? " time)" : " times)"));
        }
        steps.push_back(*options.timeStep);
    } else {
        for (std::size_t s = 0; s < times.size(); ++s) steps.push_back(s);
    }
    UnstructuredMesh mesh;
    std::vector<vtkIdType> kept;
    vtkIdType pointCount = 0, cellCount = 0;
    for (std::size_t i = 0; i < steps.size(); ++i) {
        reportProgress(options.progress, static_cast<double>(i) / static_cast<double>(steps.size()), "reading");
        reader->UpdateTimeStep(times[steps[i]]);
        guard.check("VTK could not read time " + timeName(times[steps[i]]));
        vtkUnstructuredGrid* grid = internalMesh(vtkMultiBlockDataSet::SafeDownCast(reader->GetOutputDataObject(0)));
        if (!grid) throw FileError(file, decomposed ? "the decomposed case has no internal mesh (processor*/constant/polyMesh)" : "the case has no internal mesh (constant/polyMesh)");
        if (i == 0) {
            kept = copyGeometry(file, *grid, mesh);
            pointCount = grid->GetNumberOfPoints();
            cellCount = grid->GetNumberOfCells();
        } else if (grid->GetNumberOfPoints() != pointCount || grid->GetNumberOfCells() != cellCount) {
            throw FileError(file, "the mesh changes at time " + timeName(times[steps[i]]) + "; moving meshes are not supported");
        }
        copyArrays(grid->GetCellData(), FieldLocation::Cell, kept, i, steps.size(), cellCount, mesh);
        copyArrays(grid->GetPointData(), FieldLocation::Point, {}, i, steps.size(), pointCount, mesh);
    }
    mesh.times.clear();
    for (const std::size_t s : steps) mesh.times.push_back(times[s]);
    // Fields seen first at a later time have no entry for the earlier ones.
    for (UnstructuredField& f : mesh.fields) f.steps.resize(steps.size());
    orderFields(mesh);
    if (decomposed) mergeCoincidentPoints(mesh);
    return mesh;
}

}  // namespace

bool isDecomposedOpenFoamCase(const fs::path& caseDir) {
    std::error_code ec;
    const fs::path mesh = caseDir / "constant" / "polyMesh";
    if (fs::exists(mesh / "faces", ec) || fs::exists(mesh / "faces.gz", ec)) return false;
    return fs::is_directory(caseDir / "processor0", ec);
}

fs::path openFoamControlDict(const fs::path& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) return path / "system" / "controlDict";
    if (path.filename() == "controlDict") return path;
    return path.parent_path() / "system" / "controlDict";
}

namespace {

bool isSeries(VtkMeshFormat format) noexcept {
    return format == VtkMeshFormat::ParaViewCollection || format == VtkMeshFormat::FileSeries;
}

bool hasOneTimeStep(VtkMeshFormat format) noexcept {
    return format != VtkMeshFormat::OpenFoam && !isSeries(format);
}

UnstructuredMesh readInProcess(const fs::path& file, VtkMeshFormat format, const UnstructuredReadOptions& options) {
    UnstructuredMesh mesh = [&] {
        switch (format) {
        case VtkMeshFormat::LegacyUnstructured: return readWith<vtkUnstructuredGridReader>(file, "legacy UNSTRUCTURED_GRID");
        case VtkMeshFormat::LegacyStructured: return readWith<vtkStructuredGridReader>(file, "legacy STRUCTURED_GRID");
        case VtkMeshFormat::XmlUnstructured: return readWith<vtkXMLUnstructuredGridReader>(file, "VTK XML UnstructuredGrid");
        case VtkMeshFormat::XmlStructured: return readWith<vtkXMLStructuredGridReader>(file, "VTK XML StructuredGrid");
        case VtkMeshFormat::XmlParallelUnstructured: return readWith<vtkXMLPUnstructuredGridReader>(file, "VTK XML PUnstructuredGrid");
        case VtkMeshFormat::XmlParallelStructured: return readWith<vtkXMLPStructuredGridReader>(file, "VTK XML PStructuredGrid");
        case VtkMeshFormat::OpenFoam: return readOpenFoam(file, options);
        case VtkMeshFormat::ParaViewCollection: return readMeshSeries(file, MeshSeriesFormat::ParaViewCollection, options);
        case VtkMeshFormat::FileSeries: return readMeshSeries(file, MeshSeriesFormat::FileSeriesJson, options);
        }
        throw FileError(file, "unknown mesh format");
    }();
    if (hasOneTimeStep(format) && options.timeStep && *options.timeStep != 0) {
        throw FileError(file, "the file has one time step; step " + std::to_string(*options.timeStep) + " does not exist");
    }
    if (mesh.fields.empty()) throw FileError(file, "the mesh has no numeric point or cell fields");
    if (const auto problem = mesh.validate()) throw FileError(file, *problem);
    return mesh;
}

}  // namespace

UnstructuredMesh readVtkMesh(const fs::path& file, VtkMeshFormat format, const UnstructuredReadOptions& options) {
    // VTK's readers are not hardened: a corrupt file can crash them (measured: mutated legacy
    // files segfault or corrupt the heap). So wherever a reader executable is known they run in
    // the reader process, trusted reads included; there (insideReaderProcess) they read directly.
    // Only a program that names no reader executable (library users, tests) runs VTK in-process.
    if (!insideReaderProcess() && !readerExecutable().empty()) return readVtkMeshInReader(file, format, options);
    // A series is bauvox's own index: each entry comes back here for its VTK read (which takes
    // the lock), so one reader process reads a whole series.
    if (isSeries(format)) return readInProcess(file, format, options);
    const std::lock_guard lock(vtkMutex());
    outputWindow();
    // The reader process has one thread, and nothing else there uses TBB: keep VTK's SMP layer
    // sequential (vtkSMPTools.h itself does not compile as C++20). Never setenv in the
    // multithreaded parent.
    if (insideReaderProcess()) {
        ::setenv("VTK_SMP_BACKEND_IN_USE", "Sequential", 1);
        // The volume job named the importer (bauvox's legacy VTK reader, say): VTK parses now.
        reader::announceLibrary("the VTK library");
    }
    return readInProcess(file, format, options);
}

}  // namespace bauvox::importers::detail
