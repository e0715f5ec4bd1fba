#include "bauvox/importers/FluentCffFile.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "Hdf5Support.hpp"
#include "Importers.hpp"
#include "VtkCommon.hpp"
#include "bauvox/core/Error.hpp"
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

/// A Fluent case and data file pair, both open.
struct FluentPair {
    fs::path casePath, dataPath;
    Hid caseFile, dataFile;
};

fs::path replaceSuffix(const fs::path& file, std::string_view from, std::string_view to) {
    std::string name = file.filename().string();
    if (name.size() > from.size() && name.ends_with(from)) {
        name.replace(name.size() - from.size(), from.size(), to);
        return file.parent_path() / name;
    }
    return {};
}

FluentPair openPair(const fs::path& file) {
    Hid handle = openFile(file);
    if (!isFluent(handle.get())) throw FileError(file, "not an ANSYS Fluent CFF file (no /settings/Origin naming ANSYS_FLUENT)");
    FluentPair pair;
    std::error_code ec;
    if (exists(handle.get(), kMesh)) {
        pair.casePath = file;
        pair.caseFile = std::move(handle);
        pair.dataPath = replaceSuffix(file, ".cas.h5", ".dat.h5");
        if (pair.dataPath.empty() || !fs::is_regular_file(pair.dataPath, ec)) {
            throw FileError(file, "is a Fluent case (the mesh); its data file " +
                                      (pair.dataPath.empty() ? std::string("<name>.dat.h5") : pair.dataPath.filename().string()) +
                                      " with the cell fields is not beside it");
        }
        pair.dataFile = openFile(pair.dataPath);
    } else if (exists(handle.get(), kCells)) {
        pair.dataPath = file;
        std::vector<fs::path> candidates;
        if (auto named = stringDataset(handle.get(), "/settings/Case File")) {
            candidates.push_back(file.parent_path() / fs::path(*named).filename());
        }
        if (auto sibling = replaceSuffix(file, ".dat.h5", ".cas.h5"); !sibling.empty()) candidates.push_back(sibling);
        for (const fs::path& c : candidates) {
            if (fs::is_regular_file(c, ec)) {
                pair.casePath = c;
                break;
            }
        }
        if (pair.casePath.empty()) {
            std::string names;
            for (const fs::path& c : candidates) names += (names.empty() ? "" : " or ") + c.filename().string();
            throw FileError(file, "is a Fluent data file; its case file (the mesh) " + (names.empty() ? std::string("<name>.cas.h5") : names) +
                                      " is not beside it");
        }
        pair.dataFile = std::move(handle);
        pair.caseFile = openFile(pair.casePath);
    } else {
        throw FileError(file, "Fluent CFF file with neither a mesh (" + std::string(kMesh) + ") nor cell results (" + kCells + ")");
    }
    return pair;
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
    if (out.empty() && exists(handle, group)) return out;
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

/// The 2-D mesh: node coordinates and, per face, its two nodes and the cells on either side.
struct Mesh2D {
    std::uint64_t cells = 0;
    std::vector<double> xy;                  ///< 2 per node
    std::vector<std::uint64_t> faceNodes;    ///< 2 per face, 0-based
    std::vector<std::uint64_t> c0, c1;       ///< cell ids, 1-based; 0: none (a boundary)
};

Mesh2D readMesh(const fs::path& file, hid_t handle) {
    const Hid mesh = checked(file, H5Oopen(handle, kMesh, H5P_DEFAULT), H5Oclose, "open " + std::string(kMesh));
    const std::uint64_t dimension = requiredCount(file, mesh.get(), kMesh, "dimension");
    if (dimension != 2) {
        throw FileError(file, "is a " + std::to_string(dimension) + "-D Fluent case; bauvox rasterises 2-D cases only");
    }
    Mesh2D m;
    const std::uint64_t nodes = requiredCount(file, mesh.get(), kMesh, "nodeCount");
    const std::uint64_t faces = requiredCount(file, mesh.get(), kMesh, "faceCount");
    m.cells = requiredCount(file, mesh.get(), kMesh, "cellCount");
    if (nodes == 0 || faces == 0 || m.cells == 0) throw FileError(file, "the mesh is empty");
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
    const auto cellsOf = [&](const char* side, std::vector<std::uint64_t>& out) {
        out.assign(static_cast<std::size_t>(faces), 0);
        for (const Section& s : sections(file, handle, std::string(kMesh) + "/faces/" + side, faces)) {
            const auto ids = readNumbers<std::uint64_t>(file, handle, s.path, H5T_NATIVE_UINT64, s.count());
            for (std::size_t i = 0; i < ids.size(); ++i) {
                if (ids[i] > m.cells) throw FileError(file, s.path + ": cell id " + std::to_string(ids[i]) + " is out of range");
                out[static_cast<std::size_t>(s.minId - 1) + i] = ids[i];
            }
        }
    };
    cellsOf("c0", m.c0);
    cellsOf("c1", m.c1);
    for (std::size_t f = 0; f < m.faceNodes.size(); ++f) {
        if (m.faceNodes[f] == nodes) throw FileError(file, "face " + std::to_string(f / 2 + 1) + " has no nodes");
        if (!std::isfinite(m.xy[static_cast<std::size_t>(2 * m.faceNodes[f])])) {
            throw FileError(file, "node " + std::to_string(m.faceNodes[f] + 1) + " has no (finite) coordinates");
        }
    }
    return m;
}

std::vector<std::string> fieldNames(const fs::path& file, hid_t data) {
    const auto list = stringDataset(data, (std::string(kCells) + "/fields").c_str());
    if (!list) throw FileError(file, std::string("has no cell field list (") + kCells + "/fields)");
    std::vector<std::string> names;
    std::size_t start = 0;
    while (start < list->size()) {
        const std::size_t end = std::min(list->find(';', start), list->size());
        const std::string name(io::trim(std::string_view(*list).substr(start, end - start)));
        if (!name.empty()) names.push_back(name);
        start = end + 1;
    }
    return names;
}

std::vector<VtkArrayInfo> fieldInfos(const fs::path& file, hid_t data) {
    std::vector<VtkArrayInfo> out;
    for (const std::string& name : fieldNames(file, data)) {
        const std::string first = std::string(kCells) + "/" + name + "/1";
        if (!exists(data, first)) continue;
        const Hid d = checked(file, H5Dopen2(data, first.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + first);
        const Hid type = checked(file, H5Dget_type(d.get()), H5Tclose, "get the type of " + first);
        out.push_back({name, typeName(type.get()), columnsOf(file, data, first), "cell_data"});
    }
    return out;
}

/// One value per cell (1-based ids; index 0 unused): the field's magnitude or one component.
std::vector<double> cellValues(const fs::path& file, hid_t data, const VtkArrayInfo& field, int component, std::uint64_t cells) {
    std::vector<double> out(static_cast<std::size_t>(cells + 1), std::numeric_limits<double>::quiet_NaN());
    const std::string group = std::string(kCells) + "/" + field.name;
    for (const Section& s : sections(file, data, group, cells)) {
        if (columnsOf(file, data, s.path) != field.components) throw FileError(file, s.path + ": another number of components than section 1");
        const auto values = readNumbers<double>(file, data, s.path, H5T_NATIVE_DOUBLE,
                                                checkedMultiply(s.count(), static_cast<std::uint64_t>(field.components), s.path));
        detail::TupleReducer reducer(field.components, component, std::span(out).subspan(static_cast<std::size_t>(s.minId), static_cast<std::size_t>(s.count())));
        for (const double v : values) reducer.push(v);
    }
    return out;
}

std::shared_ptr<Volume> read(const fs::path& file, const FluentReadOptions& options) {
    silenceHdf5();
    const FluentPair pair = openPair(file);
    reportProgress(options.progress, 0.0, "reading");
    const Mesh2D mesh = readMesh(pair.casePath, pair.caseFile.get());
    const std::vector<VtkArrayInfo> fields = fieldInfos(pair.dataPath, pair.dataFile.get());
    std::size_t defaultIndex = 0;
    const auto t = std::find_if(fields.begin(), fields.end(), [](const VtkArrayInfo& f) { return f.name == "SV_T"; });
    if (t != fields.end()) {
        defaultIndex = static_cast<std::size_t>(t - fields.begin());
    } else {
        const auto single = std::find_if(fields.begin(), fields.end(), [](const VtkArrayInfo& f) { return f.components == 1; });
        if (single != fields.end()) defaultIndex = static_cast<std::size_t>(single - fields.begin());
    }
    const detail::ArraySelection selection = detail::parseArraySelection(options.field);
    const std::size_t index = detail::chooseArray(pair.dataPath, fields, selection, defaultIndex);
    const VtkArrayInfo& field = fields[index];
    const std::vector<double> values = cellValues(pair.dataPath, pair.dataFile.get(), field, selection.component, mesh.cells);
    reportProgress(options.progress, 0.3, "reading");

    // The raster over the nodes' bounding box.
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    for (std::size_t n = 0; n < mesh.xy.size(); n += 2) {
        if (!std::isfinite(mesh.xy[n]) || !std::isfinite(mesh.xy[n + 1])) continue;
        x0 = std::min(x0, mesh.xy[n]);
        x1 = std::max(x1, mesh.xy[n]);
        y0 = std::min(y0, mesh.xy[n + 1]);
        y1 = std::max(y1, mesh.xy[n + 1]);
    }
    if (!(x1 > x0 && y1 > y0)) throw FileError(pair.casePath, "the mesh has no area");
    double spacing = options.spacing;
    if (!(spacing > 0)) spacing = std::sqrt((x1 - x0) * (y1 - y0) / (kSamplesPerCell * static_cast<double>(mesh.cells)));
    const double nxReal = std::floor((x1 - x0) / spacing) + 1, nyReal = std::floor((y1 - y0) / spacing) + 1;
    if (!(nxReal * nyReal < 1e12)) throw FileError(pair.casePath, "a raster spacing of " + std::to_string(spacing) + " is far too fine");
    const Dims3 dims{static_cast<std::uint64_t>(nxReal), static_cast<std::uint64_t>(nyReal), 2};
    auto volume = io::allocateVolume(pair.casePath, dims, ScalarType::Float32);
    io::setGeometry(pair.casePath, *volume, glm::dvec3(spacing), glm::dvec3(x0, y0, 0.0));
    volume->setName(selection.component >= 0 ? field.name + "[" + std::to_string(selection.component) + "]" : field.name);

    // Scanlines: every face crossing a row's y adds its x to the cells on both sides; between the
    // sorted crossings of one cell lie its samples (even-odd rule, half-open in y and x).
    auto out = volume->mutableValues<float>();
    std::fill(out.begin(), out.end(), std::numeric_limits<float>::quiet_NaN());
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
            if (mesh.c0[f] != 0) crossings.emplace_back(mesh.c0[f], x);
            if (mesh.c1[f] != 0) crossings.emplace_back(mesh.c1[f], x);
        }
        std::sort(crossings.begin(), crossings.end());
        for (std::size_t k = 0; k + 1 < crossings.size();) {
            if (crossings[k + 1].first != crossings[k].first) {
                ++k;  // an odd crossing (a degenerate cell): skipped
                continue;
            }
            const double value = values[static_cast<std::size_t>(crossings[k].first)];
            const double from = crossings[k].second, to = crossings[k + 1].second;
            const auto i0 = static_cast<std::int64_t>(std::ceil((from - x0) / spacing));
            const auto i1 = static_cast<std::int64_t>(std::ceil((to - x0) / spacing));  // exclusive
            for (std::int64_t i = std::max<std::int64_t>(i0, 0); i < std::min<std::int64_t>(i1, static_cast<std::int64_t>(dims[0])); ++i) {
                const float v = static_cast<float>(value);
                out[volume->linearIndex(static_cast<std::uint64_t>(i), j, 0)] = v;
                out[volume->linearIndex(static_cast<std::uint64_t>(i), j, 1)] = v;
            }
            k += 2;
        }
        reportProgress(options.progress, 0.3 + 0.7 * static_cast<double>(j + 1) / static_cast<double>(dims[1]), "rasterising");
    }
    return volume;
}

class FluentImporter final : public VolumeImporter {
public:
    std::string_view format() const noexcept override { return "fluent-cff"; }
    std::string_view displayName() const noexcept override { return "ANSYS Fluent CFF"; }
    std::span<const std::string_view> extensions() const noexcept override { return {}; }
    std::string_view selector() const noexcept override { return "array"; }
    std::string_view library() const noexcept override { return "the HDF5 library"; }
    bool sniff(std::string_view head) const noexcept override { return detail::hdf5Importer().sniff(head); }
    bool recognises(const fs::path& file, std::string_view head) const noexcept override {
        return sniff(head) && isFluentCff(file);
    }
    std::string_view signatureDescription() const noexcept override { return "is not a Fluent CFF (HDF5) file"; }
    std::shared_ptr<Volume> read(const fs::path& file, const VolumeReadOptions& options) const override {
        if (options.timeStep && *options.timeStep != 0) {
            throw FileError(file, "a Fluent data file has one time step; step " + std::to_string(*options.timeStep) + " does not exist");
        }
        return readFluentCff(file, {.field = options.grid, .spacing = 0.0, .progress = options.progress});
    }
    VolumeFileContents contents(const fs::path& file) const override {
        VolumeFileContents c;
        c.arrays = listFluentFields(file);
        return c;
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
        const FluentPair pair = openPair(file);
        return fieldInfos(pair.dataPath, pair.dataFile.get());
    });
}

const VolumeImporter& detail::fluentImporter() {
    static const FluentImporter importer;
    return importer;
}

}  // namespace bauvox::importers
