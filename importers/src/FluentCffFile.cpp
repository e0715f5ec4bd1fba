#include "bauvox/importers/FluentCffFile.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <string>
#include <vector>

#include "Hdf5Support.hpp"
#include "Importers.hpp"
#include "VtkCommon.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "io/Allocate.hpp"
#include "io/TextParsing.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;
using namespace hdf5;

namespace {

constexpr const char* kOrigin = "/settings/Origin";
constexpr const char* kMesh = "/meshes/1";
constexpr const char* kCells = "/results/1/phase-1/cells";
constexpr std::size_t kMaxSections = 10000;
/// Automatic raster: about this many samples per average cell.
constexpr double kSamplesPerCell = 16.0;

bool isFluent(hid_t handle) {
    const auto origin = stringDataset(handle, kOrigin);
    return origin && origin->starts_with("ANSYS_FLUENT");
}

bool exists(hid_t handle, const std::string& path) {
    // H5Lexists needs every parent to exist: check them from the root down.
    std::size_t slash = 0;
    while ((slash = path.find('/', slash + 1)) != std::string::npos) {
        if (H5Lexists(handle, path.substr(0, slash).c_str(), H5P_DEFAULT) <= 0) {
            H5Eclear2(H5E_DEFAULT);
            return false;
        }
    }
    const bool found = H5Lexists(handle, path.c_str(), H5P_DEFAULT) > 0;
    H5Eclear2(H5E_DEFAULT);
    return found;
}

fs::path replaceSuffix(const fs::path& file, std::string_view from, std::string_view to) {
    std::string name = file.filename().string();
    if (name.size() > from.size() && name.ends_with(from)) {
        name.replace(name.size() - from.size(), from.size(), to);
        return file.parent_path() / name;
    }
    return {};
}

/// One data file of a case and its flow time.
struct DataStep {
    fs::path path;
    double time = 0.0;
};

/// A Fluent case (open) and its data files in flow-time order (opened when read: a long series
/// would hold a file descriptor per step).
struct FluentSeries {
    fs::path casePath;
    Hid caseFile;
    std::vector<DataStep> steps;
};

/// A flow time as messages show it: the shortest text that reads back to it.
std::string timeText(double t) {
    char buffer[32];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), t);
    return ec == std::errc{} ? std::string(buffer, end) : std::to_string(t);
}

/// Data files scanned beside a case at most: far beyond real series, so that a folder of
/// millions of files cannot keep bauvox opening them.
constexpr std::size_t kMaxDataFiles = 100000;

/// The flow time a data file records: the `(flow-time T)` entry of its `/settings/Data Variables`
/// (Fluent's rpvars, a Scheme list); nullopt without one.
std::optional<double> flowTime(hid_t data) {
    const auto vars = stringDataset(data, "/settings/Data Variables");
    if (!vars) return std::nullopt;
    constexpr std::string_view key = "(flow-time";
    for (std::size_t at = vars->find(key); at != std::string::npos; at = vars->find(key, at + 1)) {
        std::size_t p = at + key.size();
        const auto blank = [&](std::size_t i) { return (*vars)[i] == ' ' || (*vars)[i] == '\t' || (*vars)[i] == '\n'; };
        if (p >= vars->size() || !blank(p)) continue;  // (flow-time-step ...
        while (p < vars->size() && blank(p)) ++p;
        double t = 0.0;
        const auto [end, ec] = std::from_chars(vars->data() + p, vars->data() + vars->size(), t);
        if (ec != std::errc{} || end == vars->data() + vars->size() || *end != ')' || !std::isfinite(t)) continue;
        return t;
    }
    return std::nullopt;
}

/// The file name of a `/settings/Case File` entry, which Fluent writes as given, possibly with a
/// folder of the machine that ran it (also a Windows one, with backslashes).
std::string baseName(std::string_view named) {
    const std::size_t slash = named.find_last_of("/\\");
    return std::string(slash == std::string_view::npos ? named : named.substr(slash + 1));
}

/// True for `<stem>.dat.h5` and Fluent's autosave names `<stem>-<digits and dashes>.dat.h5`.
bool autosaveName(const std::string& name, const std::string& stem) {
    if (stem.empty()) return false;
    if (name == stem + ".dat.h5") return true;
    constexpr std::string_view suffix = ".dat.h5";
    if (!name.starts_with(stem + "-") || !name.ends_with(suffix) || name.size() <= stem.size() + 1 + suffix.size()) return false;
    const std::string_view middle = std::string_view(name).substr(stem.size() + 1, name.size() - stem.size() - 1 - suffix.size());
    return std::all_of(middle.begin(), middle.end(), [](char c) { return (c >= '0' && c <= '9') || c == '-'; });
}

/// The data files of the case @p casePath in its folder: each `*.dat.h5` with cell results whose
/// `/settings/Case File` names the case, or named `<stem>.dat.h5` / `<stem>-<digits>.dat.h5` when the
/// case it names is not in the folder (renamed files). @p given (a data file the user named) is
/// always one of them. Sorted by path.
std::vector<fs::path> caseDataFiles(const fs::path& casePath, const std::optional<fs::path>& given) {
    const std::string caseName = casePath.filename().string();
    const std::string stem = caseName.ends_with(".cas.h5") ? caseName.substr(0, caseName.size() - 7) : std::string();
    const fs::path folder = casePath.parent_path().empty() ? fs::path(".") : casePath.parent_path();
    std::vector<fs::path> out;
    std::error_code ec;
    std::size_t scanned = 0;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        std::error_code statError;  // apart from ec, which reports the listing's own errors
        if (!name.ends_with(".dat.h5") || !it->is_regular_file(statError)) continue;
        if (++scanned > kMaxDataFiles) throw FileError(casePath, "has more than " + std::to_string(kMaxDataFiles) + " data files (*.dat.h5) beside it");
        const fs::path path = casePath.parent_path() / name;
        if (given && path == *given) continue;
        const bool byName = autosaveName(name, stem);
        std::optional<std::string> named;
        try {
            const Hid data = openFile(path);
            if (!isFluent(data.get()) || !exists(data.get(), kCells)) continue;
            named = stringDataset(data.get(), "/settings/Case File");
        } catch (const FileError&) {
            if (byName) throw;  // named as the case's own: a damaged step, not another file
            continue;
        }
        const std::string namedCase = named ? baseName(*named) : std::string();
        if (namedCase == caseName || (byName && (namedCase.empty() || !fs::is_regular_file(folder / namedCase, statError)))) out.push_back(path);
    }
    if (ec) throw FileError(folder, "cannot list the folder of the case for its data files: " + ec.message());
    if (given) out.push_back(*given);
    std::sort(out.begin(), out.end());
    return out;
}

/// The case @p file is or belongs to, open, with no data files yet; @p given is set to @p file
/// when it is a data file.
FluentSeries openCase(const fs::path& file, std::optional<fs::path>& given) {
    Hid handle = openFile(file);
    if (!isFluent(handle.get())) throw FileError(file, "not an ANSYS Fluent CFF file (no /settings/Origin naming ANSYS_FLUENT)");
    FluentSeries series;
    std::error_code ec;
    if (exists(handle.get(), kMesh)) {
        series.casePath = file;
        series.caseFile = std::move(handle);
    } else if (exists(handle.get(), kCells)) {
        given = file;
        std::vector<fs::path> candidates;
        if (auto named = stringDataset(handle.get(), "/settings/Case File")) {
            candidates.push_back(file.parent_path() / baseName(*named));
        }
        if (auto sibling = replaceSuffix(file, ".dat.h5", ".cas.h5"); !sibling.empty()) candidates.push_back(sibling);
        // An autosaved step `<stem>-<digits and dashes>.dat.h5`: the case `<stem>.cas.h5`, the
        // longest stem first (`run-1-00100.dat.h5`: run-1.cas.h5, then run.cas.h5).
        const std::string name = file.filename().string();
        for (std::size_t dash = name.rfind('-'); dash != std::string::npos && dash > 0; dash = name.rfind('-', dash - 1)) {
            const std::string stem = name.substr(0, dash);
            if (autosaveName(name, stem)) candidates.push_back(file.parent_path() / (stem + ".cas.h5"));
        }
        for (const fs::path& c : candidates) {
            if (fs::is_regular_file(c, ec)) {
                series.casePath = c;
                break;
            }
        }
        if (series.casePath.empty()) {
            std::string names;
            for (const fs::path& c : candidates) names += (names.empty() ? "" : " or ") + c.filename().string();
            throw FileError(file, "is a Fluent data file; its case file (the mesh) " + (names.empty() ? std::string("<name>.cas.h5") : names) +
                                      " is not beside it");
        }
        handle = Hid();
        series.caseFile = openFile(series.casePath);
    } else {
        throw FileError(file, "Fluent CFF file with neither a mesh (" + std::string(kMesh) + ") nor cell results (" + kCells + ")");
    }
    return series;
}

/// The case @p file is or belongs to, with its data files ordered by flow time. A lone data file
/// without a flow time is at time 0; in a series of several each must have one, all different.
FluentSeries openSeries(const fs::path& file) {
    std::optional<fs::path> given;
    FluentSeries series = openCase(file, given);
    const std::vector<fs::path> dataFiles = caseDataFiles(series.casePath, given);
    if (dataFiles.empty()) {
        const fs::path expected = replaceSuffix(file, ".cas.h5", ".dat.h5");
        throw FileError(file, "is a Fluent case (the mesh); its data file " + (expected.empty() ? std::string("<name>.dat.h5") : expected.filename().string()) +
                                  " with the cell fields is not beside it (nor a data file naming it in /settings/Case File)");
    }
    for (const fs::path& path : dataFiles) {
        const Hid data = openFile(path);
        const std::optional<double> t = flowTime(data.get());
        if (!t && dataFiles.size() > 1) {
            throw FileError(path, "has no flow time (no (flow-time T) in /settings/Data Variables); each of the " + std::to_string(dataFiles.size()) +
                                      " data files of " + series.casePath.filename().string() + " needs one to order the series");
        }
        series.steps.push_back({path, t.value_or(0.0)});
    }
    std::stable_sort(series.steps.begin(), series.steps.end(), [](const DataStep& a, const DataStep& b) { return a.time < b.time; });
    for (std::size_t k = 1; k < series.steps.size(); ++k) {
        if (series.steps[k].time == series.steps[k - 1].time) {
            throw FileError(series.steps[k].path, "has flow time " + timeText(series.steps[k].time) + ", as " + series.steps[k - 1].path.filename().string() +
                                                      " has: two data files of " + series.casePath.filename().string() + " at one time");
        }
    }
    return series;
}

/// The flow times of the series' steps.
std::vector<double> seriesTimes(const FluentSeries& series) {
    std::vector<double> out;
    for (const DataStep& s : series.steps) out.push_back(s.time);
    return out;
}

/// Keeps only step @p step (an index into the flow times) when one is asked for.
void selectStep(const fs::path& file, FluentSeries& series, const std::optional<std::size_t>& step) {
    if (!step) return;
    if (*step >= series.steps.size()) {
        std::string times;
        for (const DataStep& s : series.steps) times += (times.empty() ? "" : ", ") + timeText(s.time);
        throw FileError(file, "the case has " + std::to_string(series.steps.size()) + " data file" + (series.steps.size() == 1 ? "" : "s") +
                                  " (flow times " + times + "); time step " + std::to_string(*step) + " does not exist");
    }
    DataStep chosen = series.steps[*step];
    series.steps = {std::move(chosen)};
}

std::uint64_t requiredCount(const fs::path& file, hid_t object, const std::string& path, const char* name) {
    const auto v = numericAttribute(object, name);
    if (!v || v->size() != 1 || !(v->front() >= 0) || v->front() > 9.0e15 || std::floor(v->front()) != v->front()) {
        throw FileError(file, path + ": attribute " + name + " is missing or not a count");
    }
    return static_cast<std::uint64_t>(v->front());
}

/// The numbered sections `group/1`, `group/2`, ... with their id ranges [minId, maxId].
struct Section {
    std::string path;
    std::uint64_t minId = 0, maxId = 0;
    std::uint64_t count() const noexcept { return maxId - minId + 1; }
};

std::vector<Section> sections(const fs::path& file, hid_t handle, const std::string& group, std::uint64_t idLimit) {
    std::vector<Section> out;
    for (std::size_t k = 1; k <= kMaxSections; ++k) {
        const std::string path = group + "/" + std::to_string(k);
        if (!exists(handle, path)) break;
        const Hid object = checked(file, H5Oopen(handle, path.c_str(), H5P_DEFAULT), H5Oclose, "open " + path);
        Section s{path, requiredCount(file, object.get(), path, "minId"), requiredCount(file, object.get(), path, "maxId")};
        if (s.minId < 1 || s.maxId < s.minId || s.maxId > idLimit) {
            throw FileError(file, path + ": ids " + std::to_string(s.minId) + " to " + std::to_string(s.maxId) +
                                      " are outside 1 to " + std::to_string(idLimit));
        }
        out.push_back(s);
    }
    // Not silently short: a file with more sections than that is refused.
    if (out.size() == kMaxSections && exists(handle, group + "/" + std::to_string(kMaxSections + 1))) {
        throw FileError(file, group + " has more than " + std::to_string(kMaxSections) + " sections");
    }
    return out;
}

/// Reads the whole numeric dataset @p path as @p T (HDF5 converts), checking its element count.
template <class T>
std::vector<T> readNumbers(const fs::path& file, hid_t handle, const std::string& path, hid_t memType, std::uint64_t count) {
    const Hid dataset = checked(file, H5Dopen2(handle, path.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + path);
    const Hid type = checked(file, H5Dget_type(dataset.get()), H5Tclose, "get the type of " + path);
    const Hid space = checked(file, H5Dget_space(dataset.get()), H5Sclose, "get the dataspace of " + path);
    bool numeric = false;
    const std::string typeText = typeName(type.get(), &numeric);
    if (!numeric) throw FileError(file, "dataset " + path + " has type " + typeText + ", not a number type");
    const hssize_t points = H5Sget_simple_extent_npoints(space.get());
    if (points < 0 || static_cast<std::uint64_t>(points) != count) {
        throw FileError(file, "dataset " + path + " has " + std::to_string(points) + " values, its ids need " + std::to_string(count));
    }
    io::namingLimits(file, [&] { checkAllocation(checkedMultiply(count, sizeof(T), path), "dataset " + path); });
    std::vector<T> out(static_cast<std::size_t>(count));
    check(file, H5Dread(dataset.get(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "read dataset " + path);
    return out;
}

/// Columns of a dataset of shape (n) or (n, k): k (1 for 1-D).
int columnsOf(const fs::path& file, hid_t handle, const std::string& path) {
    const Hid dataset = checked(file, H5Dopen2(handle, path.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + path);
    const Hid space = checked(file, H5Dget_space(dataset.get()), H5Sclose, "get the dataspace of " + path);
    const auto shape = shapeOf(space.get());
    if (shape.size() == 1) return 1;
    if (shape.size() == 2 && shape[1] >= 1 && shape[1] <= 16) return static_cast<int>(shape[1]);
    throw FileError(file, "dataset " + path + " is not a list of cell values");
}

/// What /meshes/1 says about the case: its dimension and counts (each at least 1).
struct MeshHeader {
    std::uint64_t dimension = 0, nodes = 0, faces = 0, cells = 0;
};

MeshHeader readHeader(const fs::path& file, hid_t handle) {
    const Hid mesh = checked(file, H5Oopen(handle, kMesh, H5P_DEFAULT), H5Oclose, "open " + std::string(kMesh));
    MeshHeader h;
    h.dimension = requiredCount(file, mesh.get(), kMesh, "dimension");
    if (h.dimension != 2 && h.dimension != 3) {
        throw FileError(file, std::string(kMesh) + ": attribute dimension is " + std::to_string(h.dimension) + ", not 2 or 3");
    }
    h.nodes = requiredCount(file, mesh.get(), kMesh, "nodeCount");
    h.faces = requiredCount(file, mesh.get(), kMesh, "faceCount");
    h.cells = requiredCount(file, mesh.get(), kMesh, "cellCount");
    if (h.nodes == 0 || h.faces == 0 || h.cells == 0) throw FileError(file, "the mesh is empty");
    return h;
}

/// The cells on one side (`c0` or `c1`) of every face: 1-based cell ids, 0 where a section gives
/// none (a boundary face has no c1).
std::vector<std::uint64_t> faceCells(const fs::path& file, hid_t handle, const char* side, std::uint64_t faces, std::uint64_t cells) {
    std::vector<std::uint64_t> out(static_cast<std::size_t>(faces), 0);
    for (const Section& s : sections(file, handle, std::string(kMesh) + "/faces/" + side, faces)) {
        const auto ids = readNumbers<std::uint64_t>(file, handle, s.path, H5T_NATIVE_UINT64, s.count());
        for (std::size_t i = 0; i < ids.size(); ++i) {
            if (ids[i] > cells) throw FileError(file, s.path + ": cell id " + std::to_string(ids[i]) + " is out of range");
            out[static_cast<std::size_t>(s.minId - 1) + i] = ids[i];
        }
    }
    return out;
}

/// The 2-D mesh: node coordinates and, per face, its two nodes and the cells on either side.
struct Mesh2D {
    std::uint64_t cells = 0;
    std::vector<double> xy;                  ///< 2 per node
    std::vector<std::uint64_t> faceNodes;    ///< 2 per face, 0-based
    std::vector<std::uint64_t> c0, c1;       ///< cell ids, 1-based; 0: none (a boundary)
};

Mesh2D readMesh2D(const fs::path& file, hid_t handle, const MeshHeader& header) {
    Mesh2D m;
    const std::uint64_t nodes = header.nodes;
    const std::uint64_t faces = header.faces;
    m.cells = header.cells;
    io::namingLimits(file, [&] {
        checkAllocation(checkedMultiply(checkedMultiply(faces, 4, "faces"), sizeof(std::uint64_t), "faces"), "the mesh's faces");
        checkAllocation(checkedMultiply(nodes, 2 * sizeof(double), "nodes"), "the mesh's nodes");
    });
    m.xy.assign(static_cast<std::size_t>(2 * nodes), std::numeric_limits<double>::quiet_NaN());
    for (const Section& s : sections(file, handle, std::string(kMesh) + "/nodes/coords", nodes)) {
        const auto values = readNumbers<double>(file, handle, s.path, H5T_NATIVE_DOUBLE, checkedMultiply(s.count(), 2, s.path));
        std::copy(values.begin(), values.end(), m.xy.begin() + static_cast<std::ptrdiff_t>(2 * (s.minId - 1)));
    }
    m.faceNodes.assign(static_cast<std::size_t>(2 * faces), nodes);  // `nodes`: not set
    for (const Section& s : sections(file, handle, std::string(kMesh) + "/faces/nodes", faces)) {
        const auto counts = readNumbers<std::uint64_t>(file, handle, s.path + "/nnodes", H5T_NATIVE_UINT64, s.count());
        if (std::any_of(counts.begin(), counts.end(), [](std::uint64_t n) { return n != 2; })) {
            throw FileError(file, s.path + "/nnodes: a face of a 2-D case must have 2 nodes");
        }
        const auto ids = readNumbers<std::uint64_t>(file, handle, s.path + "/nodes", H5T_NATIVE_UINT64, 2 * s.count());
        for (std::size_t i = 0; i < ids.size(); ++i) {
            if (ids[i] < 1 || ids[i] > nodes) throw FileError(file, s.path + "/nodes: node id " + std::to_string(ids[i]) + " is out of range");
            m.faceNodes[static_cast<std::size_t>(2 * (s.minId - 1)) + i] = ids[i] - 1;
        }
    }
    m.c0 = faceCells(file, handle, "c0", faces, m.cells);
    m.c1 = faceCells(file, handle, "c1", faces, m.cells);
    for (std::size_t f = 0; f < m.faceNodes.size(); ++f) {
        if (m.faceNodes[f] == nodes) throw FileError(file, "face " + std::to_string(f / 2 + 1) + " has no nodes");
        if (!std::isfinite(m.xy[static_cast<std::size_t>(2 * m.faceNodes[f])])) {
            throw FileError(file, "node " + std::to_string(m.faceNodes[f] + 1) + " has no (finite) coordinates");
        }
    }
    return m;
}

/// Fluent's cell types: the `elementType` of a /meshes/1/cells/ctype section, or per cell in the
/// `cell-types` dataset of a mixed section (type 0).
enum class FluentCellType : std::uint8_t { Mixed = 0, Triangle = 1, Tetra = 2, Quadrilateral = 3, Hexahedron = 4, Pyramid = 5, Wedge = 6, Polyhedron = 7 };
constexpr std::uint64_t kLastCellType = 7;

std::string_view cellTypeName(FluentCellType type) noexcept {
    switch (type) {
    case FluentCellType::Mixed: return "mixed";
    case FluentCellType::Triangle: return "triangle";
    case FluentCellType::Tetra: return "tetrahedron";
    case FluentCellType::Quadrilateral: return "quadrilateral";
    case FluentCellType::Hexahedron: return "hexahedron";
    case FluentCellType::Pyramid: return "pyramid";
    case FluentCellType::Wedge: return "wedge";
    case FluentCellType::Polyhedron: return "polyhedron";
    }
    return "unknown";
}

/// The faces a conformal cell of @p type has; 0 for any number (polyhedra: at least 4).
std::uint64_t expectedFaces(FluentCellType type) noexcept {
    switch (type) {
    case FluentCellType::Tetra: return 4;
    case FluentCellType::Hexahedron: return 6;
    case FluentCellType::Pyramid:
    case FluentCellType::Wedge: return 5;
    case FluentCellType::Polyhedron:
    case FluentCellType::Mixed:
    case FluentCellType::Triangle:
    case FluentCellType::Quadrilateral: return 0;
    }
    return 0;
}

/// The model's shape for the Fluent cell types it has as such (tetrahedra are told by their faces).
std::optional<CellShape> linearShape(FluentCellType type) noexcept {
    switch (type) {
    case FluentCellType::Hexahedron: return CellShape::Hexahedron;
    case FluentCellType::Wedge: return CellShape::Wedge;
    case FluentCellType::Pyramid: return CellShape::Pyramid;
    case FluentCellType::Tetra:
    case FluentCellType::Polyhedron:
    case FluentCellType::Mixed:
    case FluentCellType::Triangle:
    case FluentCellType::Quadrilateral: return std::nullopt;
    }
    return std::nullopt;
}

/// The most nodes one face may have: Fluent stores the count as int16; far beyond real polygons.
constexpr std::uint64_t kMaxFaceNodes = 4096;

/// Groups whose meaning bauvox does not reconstruct: refused rather than read wrong.
constexpr std::array<std::pair<const char*, const char*>, 4> kUnsupported{{
    {"/meshes/1/cells/tree", "hanging-node adaption (a cell tree, /meshes/1/cells/tree)"},
    {"/meshes/1/faces/tree", "hanging-node adaption (a face tree, /meshes/1/faces/tree)"},
    {"/meshes/1/faces/interface", "non-conformal interfaces (/meshes/1/faces/interface)"},
    {"/special/Overset_DCI", "an overset mesh (/special/Overset_DCI)"},
}};

/// Per cell its Fluent type (from /meshes/1/cells/ctype), every cell covered.
std::vector<FluentCellType> readCellTypes(const fs::path& file, hid_t handle, std::uint64_t cells) {
    const std::string group = std::string(kMesh) + "/cells/ctype";
    constexpr auto unset = static_cast<std::uint8_t>(255);
    std::vector<std::uint8_t> types(static_cast<std::size_t>(cells), unset);
    for (const Section& s : sections(file, handle, group, cells)) {
        const Hid object = checked(file, H5Oopen(handle, s.path.c_str(), H5P_DEFAULT), H5Oclose, "open " + s.path);
        const std::uint64_t elementType = requiredCount(file, object.get(), s.path, "elementType");
        if (elementType > kLastCellType) throw FileError(file, s.path + ": elementType " + std::to_string(elementType) + " is not a Fluent cell type");
        if (elementType != 0) {
            std::fill_n(types.begin() + static_cast<std::ptrdiff_t>(s.minId - 1), s.count(), static_cast<std::uint8_t>(elementType));
            continue;
        }
        const std::string path = s.path + "/cell-types";
        const auto perCell = readNumbers<std::uint64_t>(file, handle, path, H5T_NATIVE_UINT64, s.count());
        for (std::size_t i = 0; i < perCell.size(); ++i) {
            if (perCell[i] < 1 || perCell[i] > kLastCellType) {
                throw FileError(file, path + ": cell " + std::to_string(s.minId + i) + " has type " + std::to_string(perCell[i]) + ", not a Fluent cell type");
            }
            types[static_cast<std::size_t>(s.minId - 1) + i] = static_cast<std::uint8_t>(perCell[i]);
        }
    }
    std::vector<FluentCellType> out(types.size());
    for (std::size_t c = 0; c < types.size(); ++c) {
        if (types[c] == unset) throw FileError(file, "cell " + std::to_string(c + 1) + " has no type (no section of " + group + " covers it)");
        out[c] = static_cast<FluentCellType>(types[c]);
    }
    return out;
}

/// The corners of a hexahedron, wedge or pyramid in VTK's order (UnstructuredMesh.hpp), found from
/// its faces: a base face (a quad of a hexahedron or pyramid, a triangle of a wedge) turned by c0/c1
/// (Fluent's node order gives a normal out of c0) so that its normal points into the cell for a
/// hexahedron and pyramid, out of it for a wedge (VTK's conventions), then each base node's edge
/// to the opposite face, or the apex. False when the faces do not form that shape (the cell then
/// stays a polyhedron).
bool vtkCorners(const UnstructuredMesh& m, FluentCellType type, std::uint64_t cell, std::span<const std::uint64_t> faces,
                const std::vector<std::uint64_t>& c0, std::span<const std::uint64_t> distinct, std::vector<std::uint64_t>& corners) {
    const std::size_t baseSize = type == FluentCellType::Wedge ? 3 : 4;
    const std::size_t nodes = type == FluentCellType::Hexahedron ? 8 : type == FluentCellType::Wedge ? 6 : 5;
    if (distinct.size() != nodes) return false;
    const auto faceNodes = [&](std::uint64_t f) {
        return std::span<const std::uint64_t>(m.facePoints.data() + m.faceOffsets[f], static_cast<std::size_t>(m.faceOffsets[f + 1] - m.faceOffsets[f]));
    };
    const auto base = std::find_if(faces.begin(), faces.end(), [&](std::uint64_t f) { return faceNodes(f).size() == baseSize; });
    if (base == faces.end()) return false;
    corners.assign(faceNodes(*base).begin(), faceNodes(*base).end());
    const bool outward = c0[static_cast<std::size_t>(*base)] == cell + 1;  // as stored, the normal leaves this cell
    const bool wantOutward = type == FluentCellType::Wedge;
    if (outward != wantOutward) std::reverse(corners.begin(), corners.end());
    const auto inBase = [&](std::uint64_t n) { return std::find(corners.begin(), corners.begin() + static_cast<std::ptrdiff_t>(baseSize), n) != corners.begin() + static_cast<std::ptrdiff_t>(baseSize); };
    if (type == FluentCellType::Pyramid) {
        const auto apex = std::find_if(distinct.begin(), distinct.end(), [&](std::uint64_t n) { return !inBase(n); });
        corners.push_back(*apex);
        return true;
    }
    for (std::size_t i = 0; i < baseSize; ++i) {
        std::uint64_t opposite = std::numeric_limits<std::uint64_t>::max();
        for (const std::uint64_t f : faces) {
            const auto ids = faceNodes(f);
            for (std::size_t k = 0; k < ids.size(); ++k) {
                const std::uint64_t a = ids[k], b = ids[(k + 1) % ids.size()];
                const std::uint64_t other = a == corners[i] ? b : b == corners[i] ? a : std::numeric_limits<std::uint64_t>::max();
                if (other == std::numeric_limits<std::uint64_t>::max() || inBase(other)) continue;
                if (opposite != std::numeric_limits<std::uint64_t>::max() && opposite != other) return false;
                opposite = other;
            }
        }
        if (opposite == std::numeric_limits<std::uint64_t>::max()) return false;
        corners.push_back(opposite);
    }
    std::vector<std::uint64_t> sorted(corners);
    std::sort(sorted.begin(), sorted.end());
    return std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
}

/// The 3-D mesh in bauvox's model, without fields: Fluent's faces as the model's faces (shared by
/// the cells on both sides), each cell's faces gathered from c0 and c1. Tetrahedra, hexahedra,
/// wedges and pyramids become those shapes (their corners in VTK's order from the faces), every
/// other cell a polyhedron of its faces. Fluent orders a face's nodes so that its right-hand normal
/// leaves c0 (into c1); CellGeometry orients every polyhedron from its edges anyway, so a face
/// shared by two cells needs no copy per side.
UnstructuredMesh readMesh3D(const fs::path& file, hid_t handle, const MeshHeader& header, const ProgressCallback& progress) {
    for (const auto& [path, what] : kUnsupported) {
        if (exists(handle, path)) throw FileError(file, std::string("uses ") + what + ", which bauvox does not read");
    }
    const std::uint64_t nodes = header.nodes, faces = header.faces, cells = header.cells;
    io::namingLimits(file, [&] {
        checkAllocation(checkedMultiply(nodes, sizeof(glm::dvec3), "nodes"), "the mesh's nodes");
        // c0, c1, the face offsets and the cells' face lists: 8 bytes each, 5 per face.
        checkAllocation(checkedMultiply(faces, 5 * sizeof(std::uint64_t), "faces"), "the mesh's faces");
        checkAllocation(checkedMultiply(cells, 4 * sizeof(std::uint64_t), "cells"), "the mesh's cells");
    });
    UnstructuredMesh m;

    // Nodes: (n, 3) per section; every node must be given.
    const std::string coords = std::string(kMesh) + "/nodes/coords";
    m.points.assign(static_cast<std::size_t>(nodes), glm::dvec3(std::numeric_limits<double>::quiet_NaN()));
    for (const Section& s : sections(file, handle, coords, nodes)) {
        if (const int columns = columnsOf(file, handle, s.path); columns != 3) {
            throw FileError(file, "dataset " + s.path + " has " + std::to_string(columns) + " coordinates per node, a 3-D case 3");
        }
        const auto values = readNumbers<double>(file, handle, s.path, H5T_NATIVE_DOUBLE, checkedMultiply(s.count(), 3, s.path));
        for (std::uint64_t i = 0; i < s.count(); ++i) {
            m.points[static_cast<std::size_t>(s.minId - 1 + i)] = glm::dvec3(values[3 * i], values[3 * i + 1], values[3 * i + 2]);
        }
    }
    for (std::size_t n = 0; n < m.points.size(); ++n) {
        const glm::dvec3& p = m.points[n];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            throw FileError(file, "node " + std::to_string(n + 1) + " has no (finite) coordinates in " + coords);
        }
    }
    reportProgress(progress, 0.2, "reading");

    // Faces: per section the node counts, then the concatenated node lists.
    const std::string faceGroup = std::string(kMesh) + "/faces/nodes";
    std::vector<Section> faceSections = sections(file, handle, faceGroup, faces);
    std::vector<std::vector<std::uint64_t>> counts;
    std::vector<std::uint64_t> faceSize(static_cast<std::size_t>(faces), 0);
    for (const Section& s : faceSections) {
        const std::string path = s.path + "/nnodes";
        auto n = readNumbers<std::uint64_t>(file, handle, path, H5T_NATIVE_UINT64, s.count());
        for (std::size_t i = 0; i < n.size(); ++i) {
            if (n[i] < 3 || n[i] > kMaxFaceNodes) {
                throw FileError(file, path + ": face " + std::to_string(s.minId + i) + " has " + std::to_string(n[i]) + " nodes, a 3-D face 3 to " +
                                          std::to_string(kMaxFaceNodes));
            }
            faceSize[static_cast<std::size_t>(s.minId - 1) + i] = n[i];
        }
        counts.push_back(std::move(n));
    }
    m.faceOffsets.assign(static_cast<std::size_t>(faces + 1), 0);
    for (std::size_t f = 0; f < faceSize.size(); ++f) {
        if (faceSize[f] == 0) throw FileError(file, "face " + std::to_string(f + 1) + " has no nodes (no section of " + faceGroup + " covers it)");
        m.faceOffsets[f + 1] = m.faceOffsets[f] + faceSize[f];  // at most 4096 * faces: no overflow
    }
    io::namingLimits(file, [&] { checkAllocation(checkedMultiply(m.faceOffsets.back(), sizeof(std::uint64_t), "face nodes"), "the faces' node lists"); });
    m.facePoints.resize(static_cast<std::size_t>(m.faceOffsets.back()));
    for (std::size_t k = 0; k < faceSections.size(); ++k) {
        const Section& s = faceSections[k];
        std::uint64_t total = 0;
        for (const std::uint64_t n : counts[k]) total += n;
        const std::string path = s.path + "/nodes";
        const auto ids = readNumbers<std::uint64_t>(file, handle, path, H5T_NATIVE_UINT64, total);
        std::size_t at = 0;
        for (std::uint64_t i = 0; i < s.count(); ++i) {
            const std::uint64_t face = s.minId - 1 + i;
            for (std::uint64_t j = m.faceOffsets[face]; j < m.faceOffsets[face + 1]; ++j, ++at) {
                if (ids[at] < 1 || ids[at] > nodes) {
                    throw FileError(file, path + ": face " + std::to_string(face + 1) + " has node id " + std::to_string(ids[at]) + ", outside 1 to " +
                                              std::to_string(nodes));
                }
                m.facePoints[j] = ids[at] - 1;
            }
        }
    }
    counts.clear();
    faceSize.clear();
    faceSize.shrink_to_fit();
    reportProgress(progress, 0.5, "reading");

    // Cells: their faces from c0 and c1.
    const std::vector<std::uint64_t> c0 = faceCells(file, handle, "c0", faces, cells);
    const std::vector<std::uint64_t> c1 = faceCells(file, handle, "c1", faces, cells);
    std::vector<std::uint64_t> cellFaceOffsets(static_cast<std::size_t>(cells + 1), 0);
    for (std::size_t f = 0; f < c0.size(); ++f) {
        if (c0[f] == 0) throw FileError(file, "face " + std::to_string(f + 1) + " has no cell on its c0 side (" + std::string(kMesh) + "/faces/c0)");
        if (c0[f] == c1[f]) throw FileError(file, "face " + std::to_string(f + 1) + " has cell " + std::to_string(c0[f]) + " on both sides");
        ++cellFaceOffsets[static_cast<std::size_t>(c0[f])];
        if (c1[f] != 0) ++cellFaceOffsets[static_cast<std::size_t>(c1[f])];
    }
    const std::vector<FluentCellType> types = readCellTypes(file, handle, cells);
    for (std::size_t c = 0; c < types.size(); ++c) {
        const std::uint64_t n = cellFaceOffsets[c + 1];
        const FluentCellType type = types[c];
        if (type == FluentCellType::Triangle || type == FluentCellType::Quadrilateral) {
            throw FileError(file, "cell " + std::to_string(c + 1) + " is a " + std::string(cellTypeName(type)) + ", a 2-D cell in a 3-D case");
        }
        const std::uint64_t expected = expectedFaces(type);
        if ((expected != 0 && n != expected) || n < 4) {
            throw FileError(file, "cell " + std::to_string(c + 1) + " is a " + std::string(cellTypeName(type)) + " with " + std::to_string(n) +
                                      " faces (from c0/c1); " + (n < 4 ? "a cell needs at least 4" : "the mesh is not conformal"));
        }
    }
    for (std::size_t c = 0; c < cells; ++c) cellFaceOffsets[c + 1] += cellFaceOffsets[c];
    std::vector<std::uint64_t> cellFaces(static_cast<std::size_t>(cellFaceOffsets.back()));
    {
        std::vector<std::uint64_t> fill(cellFaceOffsets.begin(), cellFaceOffsets.end() - 1);
        for (std::size_t f = 0; f < c0.size(); ++f) {
            cellFaces[static_cast<std::size_t>(fill[static_cast<std::size_t>(c0[f] - 1)]++)] = f;
            if (c1[f] != 0) cellFaces[static_cast<std::size_t>(fill[static_cast<std::size_t>(c1[f] - 1)]++)] = f;
        }
    }

    // Into the model: the distinct nodes of each cell, its faces for a polyhedron.
    m.shapes.reserve(static_cast<std::size_t>(cells));
    m.cellOffsets.reserve(static_cast<std::size_t>(cells + 1));
    m.polyFaceOffsets.reserve(static_cast<std::size_t>(cells + 1));
    std::vector<std::uint64_t> distinct, corners;
    for (std::size_t c = 0; c < cells; ++c) {
        distinct.clear();
        bool triangles = true;
        for (std::uint64_t k = cellFaceOffsets[c]; k < cellFaceOffsets[c + 1]; ++k) {
            const std::uint64_t f = cellFaces[k];
            triangles = triangles && m.faceOffsets[f + 1] - m.faceOffsets[f] == 3;
            distinct.insert(distinct.end(), m.facePoints.begin() + static_cast<std::ptrdiff_t>(m.faceOffsets[f]),
                            m.facePoints.begin() + static_cast<std::ptrdiff_t>(m.faceOffsets[f + 1]));
        }
        std::sort(distinct.begin(), distinct.end());
        distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
        if (distinct.size() < 4) throw FileError(file, "cell " + std::to_string(c + 1) + " has " + std::to_string(distinct.size()) + " distinct nodes, a 3-D cell at least 4");
        const bool tetra = types[c] == FluentCellType::Tetra || (types[c] == FluentCellType::Polyhedron && cellFaceOffsets[c + 1] - cellFaceOffsets[c] == 4);
        if (tetra && (!triangles || distinct.size() != 4)) {
            throw FileError(file, "cell " + std::to_string(c + 1) + " has 4 faces but is no tetrahedron (" + std::to_string(distinct.size()) + " nodes)");
        }
        const std::span<const std::uint64_t> faceList(cellFaces.data() + cellFaceOffsets[c], static_cast<std::size_t>(cellFaceOffsets[c + 1] - cellFaceOffsets[c]));
        const std::optional<CellShape> shape = tetra ? std::optional(CellShape::Tetra) : linearShape(types[c]);
        if (shape && (tetra || vtkCorners(m, types[c], c, faceList, c0, distinct, corners))) {
            m.shapes.push_back(*shape);
            const std::vector<std::uint64_t>& ids = tetra ? distinct : corners;
            m.cellPoints.insert(m.cellPoints.end(), ids.begin(), ids.end());
        } else {
            m.shapes.push_back(CellShape::Polyhedron);
            m.cellPoints.insert(m.cellPoints.end(), distinct.begin(), distinct.end());
            m.polyFaces.insert(m.polyFaces.end(), faceList.begin(), faceList.end());
        }
        m.cellOffsets.push_back(m.cellPoints.size());
        m.polyFaceOffsets.push_back(m.polyFaces.size());
    }
    reportProgress(progress, 0.8, "reading");
    return m;
}

/// Phases after the first are looked for up to this number (Fluent numbers them from 1).
constexpr int kMaxPhases = 64;

/// The cell results of phase @p phase: `/results/1/phase-<k>/cells`.
std::string phaseCells(int phase) { return "/results/1/phase-" + std::to_string(phase) + "/cells"; }

/// The group of a field as fieldInfos names it: phase 1's by their own name, the other phases'
/// as `phase-<k>/<name>`.
std::string fieldGroup(const std::string& name) {
    if (name.starts_with("phase-")) {
        if (const std::size_t slash = name.find('/'); slash != std::string::npos) return "/results/1/" + name.substr(0, slash) + "/cells/" + name.substr(slash + 1);
    }
    return std::string(kCells) + "/" + name;
}

/// The names of a `;`-separated list (`SV_T;SV_U;...`, `fluid;solid`), blanks trimmed.
std::vector<std::string> splitList(std::string_view list) {
    std::vector<std::string> names;
    std::size_t start = 0;
    while (start < list.size()) {
        const std::size_t end = std::min(list.find(';', start), list.size());
        const std::string name(io::trim(list.substr(start, end - start)));
        if (!name.empty()) names.push_back(name);
        start = end + 1;
    }
    return names;
}

/// The names in a phase's `fields` list (`SV_T;SV_U;...`); nullopt if the phase has none.
std::optional<std::vector<std::string>> fieldNames(hid_t data, int phase) {
    const auto list = stringDataset(data, (phaseCells(phase) + "/fields").c_str());
    if (!list) return std::nullopt;
    return splitList(*list);
}

/// The cell fields of every phase: phase 1's by name, the others' as `phase-<k>/<name>`.
std::vector<VtkArrayInfo> fieldInfos(const fs::path& file, hid_t data) {
    std::vector<VtkArrayInfo> out;
    for (int phase = 1; phase <= kMaxPhases; ++phase) {
        const auto names = fieldNames(data, phase);
        if (!names) {
            if (phase == 1) throw FileError(file, std::string("has no cell field list (") + kCells + "/fields)");
            break;
        }
        for (const std::string& listed : *names) {
            const std::string name = phase == 1 ? listed : "phase-" + std::to_string(phase) + "/" + listed;
            const std::string first = fieldGroup(name) + "/1";
            if (!exists(data, first)) continue;
            const Hid d = checked(file, H5Dopen2(data, first.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + first);
            const Hid type = checked(file, H5Dget_type(d.get()), H5Tclose, "get the type of " + first);
            out.push_back({name, typeName(type.get()), columnsOf(file, data, first), "cell_data"});
        }
    }
    return out;
}

/// One value per cell (1-based ids; index 0 unused): the field's magnitude or one component.
std::vector<double> cellValues(const fs::path& file, hid_t data, const VtkArrayInfo& field, int component, std::uint64_t cells) {
    std::vector<double> out(static_cast<std::size_t>(cells + 1), std::numeric_limits<double>::quiet_NaN());
    const std::string group = fieldGroup(field.name);
    for (const Section& s : sections(file, data, group, cells)) {
        if (columnsOf(file, data, s.path) != field.components) throw FileError(file, s.path + ": another number of components than section 1");
        const auto values = readNumbers<double>(file, data, s.path, H5T_NATIVE_DOUBLE,
                                                checkedMultiply(s.count(), static_cast<std::uint64_t>(field.components), s.path));
        detail::TupleReducer reducer(field.components, component, std::span(out).subspan(static_cast<std::size_t>(s.minId), static_cast<std::size_t>(s.count())));
        for (const double v : values) reducer.push(v);
    }
    return out;
}

/// The field to read: `options.field`, else SV_T, else the first single-component field (of the
/// series' first data file).
struct ChosenField {
    VtkArrayInfo info;
    detail::ArraySelection selection;
};

ChosenField chooseField(const FluentSeries& series, const std::string& requested) {
    const fs::path& first = series.steps.front().path;
    const std::vector<VtkArrayInfo> fields = fieldInfos(first, openFile(first).get());
    std::size_t defaultIndex = 0;
    const auto t = std::find_if(fields.begin(), fields.end(), [](const VtkArrayInfo& f) { return f.name == "SV_T"; });
    if (t != fields.end()) {
        defaultIndex = static_cast<std::size_t>(t - fields.begin());
    } else {
        const auto single = std::find_if(fields.begin(), fields.end(), [](const VtkArrayInfo& f) { return f.components == 1; });
        if (single != fields.end()) defaultIndex = static_cast<std::size_t>(single - fields.begin());
    }
    const detail::ArraySelection selection = detail::parseArraySelection(requested);
    const std::size_t index = detail::chooseArray(first, fields, selection, defaultIndex);
    return {fields[index], selection};
}

/// The id ranges of @p field's sections in one data file, as text ("1 to 300, 301 to 420").
std::string sectionRanges(const fs::path& file, hid_t data, const VtkArrayInfo& field, std::uint64_t cells) {
    std::string out;
    for (const Section& s : sections(file, data, fieldGroup(field.name), cells)) {
        out += (out.empty() ? "" : ", ") + std::to_string(s.minId) + " to " + std::to_string(s.maxId);
    }
    return out;
}

/// Every data file of the series has @p field over the same cells as the first (a data file of
/// another mesh, or one cut short, is an error naming it; each one's ids are checked against the
/// case's cell count as they are read).
void checkSeriesField(const FluentSeries& series, const VtkArrayInfo& field, std::uint64_t cells) {
    if (series.steps.size() < 2) return;
    const DataStep& first = series.steps.front();
    const std::string expected = sectionRanges(first.path, openFile(first.path).get(), field, cells);
    for (std::size_t k = 1; k < series.steps.size(); ++k) {
        const DataStep& step = series.steps[k];
        const Hid data = openFile(step.path);
        if (!exists(data.get(), fieldGroup(field.name) + "/1")) {
            throw FileError(step.path, "has no cell field " + quoteForMessage(field.name) + " (" + fieldGroup(field.name) + "/1), which " +
                                           first.path.filename().string() + " of the same case has");
        }
        const std::string got = sectionRanges(step.path, data.get(), field, cells);
        if (got != expected) {
            throw FileError(step.path, "field " + quoteForMessage(field.name) + " has cells " + got + ", " + first.path.filename().string() + " has cells " +
                                           expected + ": not a data file of the same mesh");
        }
    }
}

/// Every tuple of @p field per cell and per step of @p series, as the unstructured model holds it
/// (0-based cells, cells * components values; NaN for a cell no section gives; an empty step where
/// a data file lacks the field).
UnstructuredField cellField(const FluentSeries& series, const VtkArrayInfo& field, std::uint64_t cells) {
    const auto components = static_cast<std::uint64_t>(field.components);
    UnstructuredField out{field.name, FieldLocation::Cell, field.components, {}};
    // Every step is held at once: the cap applies to all of them together.
    io::namingLimits(series.steps.front().path, [&] {
        const std::uint64_t perStep = checkedMultiply(checkedMultiply(cells, components, field.name), sizeof(float), field.name);
        checkAllocation(checkedMultiply(perStep, series.steps.size(), field.name), "field " + quoteForMessage(field.name) + " at " +
                                                                                       std::to_string(series.steps.size()) + " time step(s)");
    });
    for (const DataStep& step : series.steps) {
        const fs::path& file = step.path;
        const Hid data = openFile(file);
        if (!exists(data.get(), fieldGroup(field.name) + "/1")) {
            out.steps.emplace_back();
            continue;
        }
        std::vector<float> values(static_cast<std::size_t>(cells * components), std::numeric_limits<float>::quiet_NaN());
        for (const Section& s : sections(file, data.get(), fieldGroup(field.name), cells)) {
            if (columnsOf(file, data.get(), s.path) != field.components) throw FileError(file, s.path + ": another number of components than section 1");
            const auto section = readNumbers<float>(file, data.get(), s.path, H5T_NATIVE_FLOAT, checkedMultiply(s.count(), components, s.path));
            std::copy(section.begin(), section.end(), values.begin() + static_cast<std::ptrdiff_t>((s.minId - 1) * components));
        }
        out.steps.push_back(std::move(values));
    }
    return out;
}

// ---- cell zones ----

constexpr const char* kZones = "/meshes/1/cells/zoneTopology";

/// One cell zone: its cells are the ids minId to maxId.
struct CellZone {
    std::string name;
    std::int64_t id = 0;
    std::uint64_t minId = 0, maxId = 0;
};

/// The cell zones of /meshes/1/cells/zoneTopology (the `nZones` attribute; datasets `id`,
/// `minId`, `maxId` of one entry per zone and `name`, the names joined by `;`), each a range of
/// cell ids inside the case, no two overlapping. A case without zone topology: one zone `all` of
/// every cell.
std::vector<CellZone> readCellZones(const fs::path& file, hid_t handle, std::uint64_t cells) {
    if (!exists(handle, kZones)) return {{"all", 0, 1, cells}};
    const std::string group = kZones;
    const Hid object = checked(file, H5Oopen(handle, kZones, H5P_DEFAULT), H5Oclose, "open " + group);
    const std::uint64_t n = requiredCount(file, object.get(), group, "nZones");
    if (n == 0 || n > cells) throw FileError(file, group + ": attribute nZones is " + std::to_string(n) + ", not 1 to the " + std::to_string(cells) + " cells");
    const auto ids = readNumbers<std::int64_t>(file, handle, group + "/id", H5T_NATIVE_INT64, n);
    const auto minIds = readNumbers<std::uint64_t>(file, handle, group + "/minId", H5T_NATIVE_UINT64, n);
    const auto maxIds = readNumbers<std::uint64_t>(file, handle, group + "/maxId", H5T_NATIVE_UINT64, n);
    const auto list = stringDataset(handle, (group + "/name").c_str());
    if (!list) throw FileError(file, group + "/name is missing or not a string");
    const std::vector<std::string> names = splitList(*list);
    if (names.size() != n) {
        throw FileError(file, group + "/name lists " + std::to_string(names.size()) + " names for " + std::to_string(n) + " zones");
    }
    std::vector<CellZone> zones;
    for (std::size_t z = 0; z < n; ++z) {
        if (minIds[z] < 1 || maxIds[z] < minIds[z] || maxIds[z] > cells) {
            throw FileError(file, group + ": zone " + quoteForMessage(names[z]) + " has cells " + std::to_string(minIds[z]) + " to " + std::to_string(maxIds[z]) +
                                      ", outside 1 to " + std::to_string(cells));
        }
        zones.push_back({names[z], ids[z], minIds[z], maxIds[z]});
    }
    std::vector<const CellZone*> order;
    for (const CellZone& z : zones) order.push_back(&z);
    std::sort(order.begin(), order.end(), [](const CellZone* a, const CellZone* b) { return a->minId < b->minId; });
    for (std::size_t k = 1; k < order.size(); ++k) {
        if (order[k]->minId <= order[k - 1]->maxId) {
            throw FileError(file, group + ": zones " + quoteForMessage(order[k - 1]->name) + " and " + quoteForMessage(order[k]->name) + " share cell " +
                                      std::to_string(order[k]->minId));
        }
    }
    return zones;
}

/// Per cell (0-based) whether it lies in one of the zones named @p names; empty when @p names is
/// (every cell is read). @throws FileError for a name no zone has, listing the zones.
std::vector<std::uint8_t> selectedCells(const fs::path& file, const std::vector<CellZone>& zones, const std::vector<std::string>& names, std::uint64_t cells) {
    if (names.empty()) return {};
    std::vector<std::uint8_t> keep(static_cast<std::size_t>(cells), 0);
    for (const std::string& name : names) {
        bool found = false;
        for (const CellZone& z : zones) {
            if (z.name != name) continue;
            found = true;
            std::fill(keep.begin() + static_cast<std::ptrdiff_t>(z.minId - 1), keep.begin() + static_cast<std::ptrdiff_t>(z.maxId), std::uint8_t{1});
        }
        if (!found) {
            std::string list;
            for (const CellZone& z : zones) list += (list.empty() ? "" : ", ") + z.name;
            throw FileError(file, "has no cell zone named " + quoteForMessage(name) + " (zones: " + list + ")");
        }
    }
    return keep;
}

/// Drops the cells of @p mesh that @p keep does not mark, with their cell field values; points and
/// faces stay. Returns the Fluent id (1-based) of each cell kept, in order.
std::vector<std::uint64_t> keepCells(UnstructuredMesh& mesh, const std::vector<std::uint8_t>& keep) {
    UnstructuredMesh kept;
    std::vector<std::uint64_t> ids;
    for (std::size_t c = 0; c < mesh.cellCount(); ++c) {
        if (!keep[c]) continue;
        ids.push_back(c + 1);
        kept.shapes.push_back(mesh.shapes[c]);
        kept.cellPoints.insert(kept.cellPoints.end(), mesh.cellPoints.begin() + static_cast<std::ptrdiff_t>(mesh.cellOffsets[c]),
                               mesh.cellPoints.begin() + static_cast<std::ptrdiff_t>(mesh.cellOffsets[c + 1]));
        kept.cellOffsets.push_back(kept.cellPoints.size());
        kept.polyFaces.insert(kept.polyFaces.end(), mesh.polyFaces.begin() + static_cast<std::ptrdiff_t>(mesh.polyFaceOffsets[c]),
                              mesh.polyFaces.begin() + static_cast<std::ptrdiff_t>(mesh.polyFaceOffsets[c + 1]));
        kept.polyFaceOffsets.push_back(kept.polyFaces.size());
    }
    for (UnstructuredField& field : mesh.fields) {
        const auto components = static_cast<std::size_t>(field.components);
        for (std::vector<float>& step : field.steps) {
            if (step.empty()) continue;
            std::vector<float> values;
            values.reserve(ids.size() * components);
            for (const std::uint64_t id : ids) {
                const auto from = step.begin() + static_cast<std::ptrdiff_t>((id - 1) * components);
                values.insert(values.end(), from, from + static_cast<std::ptrdiff_t>(components));
            }
            step = std::move(values);
        }
    }
    mesh.shapes = std::move(kept.shapes);
    mesh.cellOffsets = std::move(kept.cellOffsets);
    mesh.cellPoints = std::move(kept.cellPoints);
    mesh.polyFaceOffsets = std::move(kept.polyFaceOffsets);
    mesh.polyFaces = std::move(kept.polyFaces);
    return ids;
}

/// The model counts cells from 0, Fluent from 1: a message of the resampler that starts with
/// "cell N:" names Fluent's id instead (@p ids: the Fluent id of each model cell when cells were
/// dropped; empty: N + 1).
std::string withFluentCellId(const std::string& message, const std::vector<std::uint64_t>& ids) {
    constexpr std::string_view prefix = "cell ";
    if (!message.starts_with(prefix)) return message;
    std::size_t end = prefix.size();
    std::uint64_t id = 0;
    while (end < message.size() && end < prefix.size() + 18 && message[end] >= '0' && message[end] <= '9') id = id * 10 + static_cast<std::uint64_t>(message[end++] - '0');
    if (end == prefix.size() || end >= message.size() || message[end] != ':') return message;
    const std::uint64_t fluentId = ids.empty() ? id + 1 : id < ids.size() ? ids[static_cast<std::size_t>(id)] : id + 1;
    return std::string(prefix) + std::to_string(fluentId) + message.substr(end);
}

ProgressCallback scaledProgress(const ProgressCallback& progress, double from, double to) {
    if (!progress) return {};
    return [&progress, from, to](double f, std::string_view stage) { return progress(from + (to - from) * f, stage); };
}

std::shared_ptr<Volume> read3D(const FluentSeries& series, const MeshHeader& header, const FluentReadOptions& options) {
    UnstructuredMesh mesh = readMesh3D(series.casePath, series.caseFile.get(), header, scaledProgress(options.progress, 0.0, 0.3));
    const std::vector<std::uint8_t> keep =
        selectedCells(series.casePath, readCellZones(series.casePath, series.caseFile.get(), header.cells), options.zones, header.cells);
    const ChosenField chosen = chooseField(series, options.field);
    checkSeriesField(series, chosen.info, header.cells);
    mesh.fields.push_back(cellField(series, chosen.info, header.cells));
    mesh.times = seriesTimes(series);
    reportProgress(options.progress, 0.3, "reading");
    UnstructuredResampleOptions resample;
    resample.field = chosen.selection.component >= 0 ? chosen.info.name + "[" + std::to_string(chosen.selection.component) + "]" : chosen.info.name;
    resample.interpolation = options.interpolation;
    resample.spacing = options.spacing;
    resample.box = options.box;
    resample.progress = scaledProgress(options.progress, 0.3, 1.0);
    // The zones' cells only, on the grid of the whole mesh (its bounds by default), so that a
    // zone's volume lines up with the case's.
    if (!resample.box) resample.box = mesh.bounds();
    std::vector<std::uint64_t> ids;
    if (!keep.empty()) {
        ids = keepCells(mesh, keep);
        if (ids.empty()) throw FileError(series.casePath, "the zones asked for have no cells");
    }
    UnstructuredResampleResult result =
        resampleUnstructuredFile(series.casePath, mesh, resample, [&ids](const std::string& message) { return withFluentCellId(message, ids); });
    result.volume->setName(result.field);
    return result.volume;
}

std::shared_ptr<Volume> read(const fs::path& file, const FluentReadOptions& options) {
    silenceHdf5();
    FluentSeries series = openSeries(file);
    selectStep(file, series, options.timeStep);
    reportProgress(options.progress, 0.0, "reading");
    const MeshHeader header = readHeader(series.casePath, series.caseFile.get());
    if (header.dimension == 3) return read3D(series, header, options);
    if ((options.interpolation && *options.interpolation != CellInterpolation::Cell) || options.box) {
        throw FileError(series.casePath, "is a 2-D Fluent case, rasterised cell by cell over its bounds: point interpolation and a box apply to 3-D cases");
    }
    const Mesh2D mesh = readMesh2D(series.casePath, series.caseFile.get(), header);
    const std::vector<std::uint8_t> keep =
        selectedCells(series.casePath, readCellZones(series.casePath, series.caseFile.get(), header.cells), options.zones, header.cells);
    const auto kept = [&keep](std::uint64_t cell) { return cell != 0 && (keep.empty() || keep[static_cast<std::size_t>(cell - 1)] != 0); };
    const ChosenField chosen = chooseField(series, options.field);
    const VtkArrayInfo& field = chosen.info;
    const detail::ArraySelection& selection = chosen.selection;
    checkSeriesField(series, field, mesh.cells);
    std::vector<std::vector<double>> values;
    for (const DataStep& step : series.steps) {
        values.push_back(cellValues(step.path, openFile(step.path).get(), field, selection.component, mesh.cells));
    }
    reportProgress(options.progress, 0.3, "reading");

    // The raster over the nodes' bounding box (also when zones are chosen: it lines up with the
    // whole case's).
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    for (std::size_t n = 0; n < mesh.xy.size(); n += 2) {
        if (!std::isfinite(mesh.xy[n]) || !std::isfinite(mesh.xy[n + 1])) continue;
        x0 = std::min(x0, mesh.xy[n]);
        x1 = std::max(x1, mesh.xy[n]);
        y0 = std::min(y0, mesh.xy[n + 1]);
        y1 = std::max(y1, mesh.xy[n + 1]);
    }
    if (!(x1 > x0 && y1 > y0)) throw FileError(series.casePath, "the mesh has no area");
    double spacing = options.spacing;
    if (!(spacing > 0)) spacing = std::sqrt((x1 - x0) * (y1 - y0) / (kSamplesPerCell * static_cast<double>(mesh.cells)));
    const double nxReal = std::floor((x1 - x0) / spacing) + 1, nyReal = std::floor((y1 - y0) / spacing) + 1;
    if (!(nxReal * nyReal < 1e12)) throw FileError(series.casePath, "a raster spacing of " + std::to_string(spacing) + " is far too fine");
    const Dims3 dims{static_cast<std::uint64_t>(nxReal), static_cast<std::uint64_t>(nyReal), 2};
    auto volume = io::allocateVolume(series.casePath, dims, ScalarType::Float32, series.steps.size());
    io::setGeometry(series.casePath, *volume, glm::dvec3(spacing), glm::dvec3(x0, y0, 0.0));
    volume->setName(selection.component >= 0 ? field.name + "[" + std::to_string(selection.component) + "]" : field.name);
    volume->setTimes(seriesTimes(series));

    // Scanlines: every face crossing a row's y adds its x to the cells on both sides; between the
    // sorted crossings of one cell lie its samples (even-odd rule, half-open in y and x). Cells of
    // zones not read are skipped: their samples stay NaN.
    std::vector<std::span<float>> out;
    for (std::size_t k = 0; k < series.steps.size(); ++k) {
        out.push_back(volume->mutableValues<float>(k));
        std::fill(out[k].begin(), out[k].end(), std::numeric_limits<float>::quiet_NaN());
    }
    std::vector<std::pair<std::uint64_t, double>> crossings;
    const std::size_t faces = mesh.c0.size();
    for (std::uint64_t j = 0; j < dims[1]; ++j) {
        const double y = y0 + spacing * static_cast<double>(j);
        crossings.clear();
        for (std::size_t f = 0; f < faces; ++f) {
            const std::size_t a = static_cast<std::size_t>(2 * mesh.faceNodes[2 * f]), b = static_cast<std::size_t>(2 * mesh.faceNodes[2 * f + 1]);
            const double ya = mesh.xy[a + 1], yb = mesh.xy[b + 1];
            if (!((ya <= y && y < yb) || (yb <= y && y < ya))) continue;
            const double x = mesh.xy[a] + (y - ya) * (mesh.xy[b] - mesh.xy[a]) / (yb - ya);
            if (kept(mesh.c0[f])) crossings.emplace_back(mesh.c0[f], x);
            if (kept(mesh.c1[f])) crossings.emplace_back(mesh.c1[f], x);
        }
        std::sort(crossings.begin(), crossings.end());
        for (std::size_t k = 0; k + 1 < crossings.size();) {
            if (crossings[k + 1].first != crossings[k].first) {
                ++k;  // an odd crossing (a degenerate cell): skipped
                continue;
            }
            const auto cell = static_cast<std::size_t>(crossings[k].first);
            const double from = crossings[k].second, to = crossings[k + 1].second;
            const auto i0 = static_cast<std::int64_t>(std::ceil((from - x0) / spacing));
            const auto i1 = static_cast<std::int64_t>(std::ceil((to - x0) / spacing));  // exclusive
            for (std::int64_t i = std::max<std::int64_t>(i0, 0); i < std::min<std::int64_t>(i1, static_cast<std::int64_t>(dims[0])); ++i) {
                for (std::size_t step = 0; step < out.size(); ++step) {
                    const float v = static_cast<float>(values[step][cell]);
                    out[step][volume->linearIndex(static_cast<std::uint64_t>(i), j, 0)] = v;
                    out[step][volume->linearIndex(static_cast<std::uint64_t>(i), j, 1)] = v;
                }
            }
            k += 2;
        }
        reportProgress(options.progress, 0.3 + 0.7 * static_cast<double>(j + 1) / static_cast<double>(dims[1]), "rasterising");
    }
    return volume;
}

/// Every cell field of the series' first data file, as arrays of kind "cell_data".
std::vector<VtkArrayInfo> seriesFields(const FluentSeries& series) {
    const fs::path& first = series.steps.front().path;
    return fieldInfos(first, openFile(first).get());
}

class FluentImporter final : public VolumeImporter {
public:
    std::string_view format() const noexcept override { return "fluent-cff"; }
    std::string_view displayName() const noexcept override { return "ANSYS Fluent CFF"; }
    std::span<const std::string_view> extensions() const noexcept override { return {}; }
    std::string_view selector() const noexcept override { return "array"; }
    std::string_view library() const noexcept override { return "the HDF5 library"; }
    // 3-D cases go through the unstructured resampler (2-D ones take --spacing only).
    bool readsMeshes() const noexcept override { return true; }
    bool sniff(std::string_view head) const noexcept override { return detail::hdf5Importer().sniff(head); }
    bool recognises(const fs::path& file, std::string_view head) const noexcept override {
        return sniff(head) && isFluentCff(file);
    }
    std::string_view signatureDescription() const noexcept override { return "is not a Fluent CFF (HDF5) file"; }
    std::shared_ptr<Volume> read(const fs::path& file, const VolumeReadOptions& options) const override {
        FluentReadOptions fluent{.field = options.grid, .spacing = options.spacing, .progress = options.progress, .interpolation = {}, .box = options.box,
                                 .timeStep = options.timeStep, .zones = options.zones};
        if (!options.interpolation.empty()) {
            fluent.interpolation = cellInterpolationFromName(options.interpolation);
            if (!fluent.interpolation) throw FileError(file, "interpolation is cell or point, got " + quoteForMessage(options.interpolation));
        }
        return readFluentCff(file, fluent);
    }
    VolumeFileContents contents(const fs::path& file) const override {
        return io::namingLimits(file, [&] {
            silenceHdf5();
            const FluentSeries series = openSeries(file);
            VolumeFileContents c;
            c.arrays = seriesFields(series);
            const MeshHeader header = readHeader(series.casePath, series.caseFile.get());
            for (const CellZone& z : readCellZones(series.casePath, series.caseFile.get(), header.cells)) {
                c.zones.push_back({z.name, z.id, z.maxId - z.minId + 1});
            }
            if (header.dimension == 3) {
                const UnstructuredMesh mesh = readMesh3D(series.casePath, series.caseFile.get(), header, {});
                MeshContents m;
                m.cells = mesh.cellCount();
                m.points = mesh.points.size();
                m.faces = header.faces;
                m.times = seriesTimes(series);
                m.bounds = mesh.bounds();
                for (const VtkArrayInfo& a : c.arrays) m.fields.push_back({a.name, a.kind, a.components, {}});
                for (const DataStep& step : series.steps) {
                    const Hid data = openFile(step.path);
                    for (MeshFieldInfo& f : m.fields) {
                        if (exists(data.get(), fieldGroup(f.name) + "/1")) f.times.push_back(step.time);
                    }
                }
                c.mesh = std::move(m);
            }
            return c;
        });
    }
};

}  // namespace

bool isFluentCff(const fs::path& file) noexcept {
    try {
        silenceHdf5();
        const Hid handle = openFile(file);
        return isFluent(handle.get());
    } catch (...) {
        return false;
    }
}

std::shared_ptr<Volume> readFluentCff(const fs::path& file, const FluentReadOptions& options) {
    return io::namingLimits(file, [&] { return read(file, options); });
}

std::vector<VtkArrayInfo> listFluentFields(const fs::path& file) {
    return io::namingLimits(file, [&] {
        silenceHdf5();
        return seriesFields(openSeries(file));
    });
}

std::vector<CellZoneInfo> listFluentZones(const fs::path& file) {
    return io::namingLimits(file, [&] {
        silenceHdf5();
        std::optional<fs::path> given;
        const FluentSeries series = openCase(file, given);  // the case alone: zones need no data file
        const MeshHeader header = readHeader(series.casePath, series.caseFile.get());
        std::vector<CellZoneInfo> out;
        for (const CellZone& z : readCellZones(series.casePath, series.caseFile.get(), header.cells)) out.push_back({z.name, z.id, z.maxId - z.minId + 1});
        return out;
    });
}

UnstructuredMesh readFluentMesh(const fs::path& file, const ProgressCallback& progress) {
    return io::namingLimits(file, [&] {
        silenceHdf5();
        const FluentSeries series = openSeries(file);
        const MeshHeader header = readHeader(series.casePath, series.caseFile.get());
        if (header.dimension != 3) throw FileError(series.casePath, "is a 2-D Fluent case: it has no 3-D cells (it is read as a rasterised slab)");
        UnstructuredMesh mesh = readMesh3D(series.casePath, series.caseFile.get(), header, scaledProgress(progress, 0.0, 0.8));
        mesh.times = seriesTimes(series);
        for (const VtkArrayInfo& f : seriesFields(series)) mesh.fields.push_back(cellField(series, f, header.cells));
        reportProgress(progress, 1.0, "reading");
        return mesh;
    });
}

const VolumeImporter& detail::fluentImporter() {
    static const FluentImporter importer;
    return importer;
}

}  // namespace bauvox::importers
