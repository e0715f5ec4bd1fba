#include "bauvox/importers/Hdf5File.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <exception>
#include <map>
#include <set>
#include <string>

#include "Hdf5Support.hpp"
#include "Importers.hpp"
#include "bauvox/core/AtomicFile.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "io/Allocate.hpp"
#include "io/TextParsing.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

/// What an attribute may hold in HDF5's earliest object-header format (64 KiB, less its header).
constexpr std::size_t kCompactAttributeBytes = 60000;


constexpr int kMaxDepth = 64;
constexpr std::size_t kMaxObjects = 100000;
constexpr std::size_t kShownNumbers = 16;
constexpr std::size_t kShownText = 200;
using namespace hdf5;

std::vector<Hdf5Attribute> readAttributes(hid_t object) {
    std::vector<Hdf5Attribute> out;
    // The attribute count first: most objects have none, and an object header too corrupt to
    // describe is listed without attributes rather than failing the whole tree.
    H5O_info_t info;
    if (H5Oget_info(object, &info) < 0) {
        H5Eclear2(H5E_DEFAULT);
        return out;
    }
    if (info.num_attrs == 0) return out;
    H5Aiterate2(
        object, H5_INDEX_NAME, H5_ITER_INC, nullptr,
        [](hid_t loc, const char* name, const H5A_info_t*, void* data) -> herr_t {
          // Nothing may throw through libhdf5's C frames: an attribute that fails is left out.
          try {
            auto* list = static_cast<std::vector<Hdf5Attribute>*>(data);
            if (list->size() >= 1000) return 1;
            Hdf5Attribute a;
            a.name = name;
            const Hid attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
            if (!attr.valid()) return 0;
            const Hid type(H5Aget_type(attr.get()), H5Tclose);
            const Hid space(H5Aget_space(attr.get()), H5Sclose);
            if (!type.valid() || !space.valid()) return 0;
            bool numeric = false;
            a.type = typeName(type.get(), &numeric);
            a.shape = shapeOf(space.get());
            const hssize_t points = H5Sget_simple_extent_npoints(space.get());
            if (numeric && points > 0 && static_cast<hsize_t>(points) <= kMaxAttributeElements) {
                std::vector<double> values(static_cast<std::size_t>(points));
                if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, values.data()) >= 0) {
                    values.resize(std::min(values.size(), kShownNumbers));
                    a.numbers = std::move(values);
                }
            } else if (a.type == "string") {
                a.text = readString(attr.get(), type.get(), space.get());
                if (a.text.size() > kShownText) a.text = a.text.substr(0, kShownText) + "...";
            }
            H5Eclear2(H5E_DEFAULT);
            list->push_back(std::move(a));
            return 0;
          } catch (...) {
            return -1;
          }
        },
        &out);
    H5Eclear2(H5E_DEFAULT);
    return out;
}

std::string childPath(const std::string& parent, const std::string& name) {
    return parent == "/" ? "/" + name : parent + "/" + name;
}

struct Walker {
    fs::path file;
    Hdf5Tree tree;
    std::size_t objects = 0;
};

void describeDataset(Walker& w, hid_t dataset, const std::string& path) {
    Hdf5Dataset d;
    d.path = path;
    const Hid space(H5Dget_space(dataset), H5Sclose);
    const Hid type(H5Dget_type(dataset), H5Tclose);
    if (space.valid()) d.shape = shapeOf(space.get());
    if (type.valid()) d.type = typeName(type.get(), &d.numeric);
    const Hid dcpl(H5Dget_create_plist(dataset), H5Pclose);
    if (dcpl.valid()) {
        switch (H5Pget_layout(dcpl.get())) {
            case H5D_CONTIGUOUS: d.layout = "contiguous"; break;
            case H5D_CHUNKED: {
                d.layout = "chunked";
                std::vector<hsize_t> chunk(std::max<std::size_t>(d.shape.size(), 1));
                const int rank = H5Pget_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
                if (rank > 0) d.chunk.assign(chunk.begin(), chunk.begin() + std::min<int>(rank, static_cast<int>(chunk.size())));
                const int filters = H5Pget_nfilters(dcpl.get());
                for (int f = 0; f < filters && f < 32; ++f) {
                    unsigned flags = 0, config = 0;
                    std::size_t elements = 0;
                    char name[128] = {};
                    H5Pget_filter2(dcpl.get(), static_cast<unsigned>(f), &flags, &elements, nullptr, sizeof name, name, &config);
                    d.filters.emplace_back(name);
                }
                break;
            }
            case H5D_COMPACT: d.layout = "compact"; break;
            case H5D_VIRTUAL: d.layout = "virtual"; break;
            case H5D_LAYOUT_ERROR:
            case H5D_NLAYOUTS: d.layout = "unknown"; break;
        }
    }
    d.attributes = readAttributes(dataset);
    H5Eclear2(H5E_DEFAULT);
    w.tree.datasets.push_back(std::move(d));
}

void walkGroup(Walker& w, hid_t group, const std::string& path, int depth) {
    w.tree.groups.push_back({path, readAttributes(group)});
    if (depth >= kMaxDepth) return;
    struct Context {
        Walker* walker;
        const std::string* path;
        int depth;
        // C++ exceptions must not unwind through libhdf5's C frames: kept here, rethrown below.
        std::exception_ptr error;
    } ctx{&w, &path, depth, nullptr};
    const herr_t status = H5Literate(
        group, H5_INDEX_NAME, H5_ITER_INC, nullptr,
        [](hid_t g, const char* name, const H5L_info_t* info, void* data) -> herr_t {
            auto* c = static_cast<Context*>(data);
            try {
                if (info->type != H5L_TYPE_HARD) return 0;  // soft and external links are not followed
                if (++c->walker->objects > kMaxObjects) return 1;
                const Hid object(H5Oopen(g, name, H5P_DEFAULT), H5Oclose);
                if (!object.valid()) {
                    H5Eclear2(H5E_DEFAULT);
                    return 0;
                }
                const std::string childName = childPath(*c->path, name);
                const H5I_type_t type = H5Iget_type(object.get());
                if (type == H5I_GROUP) walkGroup(*c->walker, object.get(), childName, c->depth + 1);
                else if (type == H5I_DATASET) describeDataset(*c->walker, object.get(), childName);
                return 0;
            } catch (...) {
                c->error = std::current_exception();
                return -1;
            }
        },
        &ctx);
    if (ctx.error) std::rethrow_exception(ctx.error);
    if (status < 0) throw FileError(w.file, "cannot list group " + escapeForMessage(path) + ": " + hdf5Error());
}

/// Name = prefix + number: "t0001" -> ("t", 1), "step_3" -> ("step_", 3).
std::optional<std::pair<std::string, std::uint64_t>> numberedName(std::string_view name) {
    std::size_t digits = 0;
    while (digits < name.size() && std::isdigit(static_cast<unsigned char>(name[name.size() - 1 - digits]))) ++digits;
    if (digits == 0 || digits > 18) return std::nullopt;
    const std::string_view prefix = name.substr(0, name.size() - digits);
    for (const char c : prefix) {
        if (std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
    }
    return std::make_pair(std::string(prefix), std::stoull(std::string(name.substr(name.size() - digits))));
}

std::string parentOf(const std::string& path) {
    const auto slash = path.rfind('/');
    return slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
}

std::string leafOf(const std::string& path) {
    const auto slash = path.rfind('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool usableShape(const std::vector<std::uint64_t>& shape) {
    return !shape.empty() && shape.size() <= 4 && std::find(shape.begin(), shape.end(), 0u) == shape.end();
}

void findSeries(Hdf5Tree& tree) {
    for (const Hdf5Group& g : tree.groups) {
        std::map<std::string, std::vector<std::pair<std::uint64_t, const Hdf5Dataset*>>> byPrefix;
        std::vector<std::string> prefixOrder;
        for (const Hdf5Dataset& d : tree.datasets) {
            if (parentOf(d.path) != g.path || !d.numeric || !usableShape(d.shape) || d.shape.size() < 2 || d.shape.size() > 3) continue;
            const auto n = numberedName(leafOf(d.path));
            if (!n) continue;
            if (byPrefix.count(n->first) == 0) prefixOrder.push_back(n->first);
            byPrefix[n->first].push_back({n->second, &d});
        }
        for (const std::string& prefix : prefixOrder) {
            auto& steps = byPrefix[prefix];
            if (steps.size() < 2) continue;
            const bool alike = std::all_of(steps.begin(), steps.end(), [&](const auto& s) {
                return s.second->shape == steps[0].second->shape && s.second->type == steps[0].second->type;
            });
            if (!alike) continue;
            std::sort(steps.begin(), steps.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
            Hdf5Series series{g.path, {}, steps[0].second->shape, steps[0].second->type};
            for (const auto& s : steps) series.steps.push_back(s.second->path);
            tree.series.push_back(std::move(series));
            break;  // one series per group: the group's path names it
        }
    }
}

const Hdf5Series* seriesOf(const Hdf5Tree& tree, const std::string& datasetPath) {
    for (const Hdf5Series& s : tree.series) {
        if (std::find(s.steps.begin(), s.steps.end(), datasetPath) != s.steps.end()) return &s;
    }
    return nullptr;
}

void chooseDefault(Hdf5Tree& tree) {
    std::string flat;
    for (const Hdf5Dataset& d : tree.datasets) {
        if (!d.numeric || !usableShape(d.shape)) continue;
        if (const Hdf5Series* s = seriesOf(tree, d.path)) {
            if (s->shape.size() == 3) {
                tree.defaultVolume = s->group;
                return;
            }
        }
        if (d.shape.size() >= 3) {
            tree.defaultVolume = d.path;
            return;
        }
        if (flat.empty() && d.shape.size() == 2 && d.shape[0] >= 8 && d.shape[1] >= 8) {
            const Hdf5Series* s = seriesOf(tree, d.path);
            flat = s ? s->group : d.path;
        }
    }
    tree.defaultVolume = flat;
}

Hdf5Tree walk(const fs::path& file, hid_t handle) {
    Walker w{file, {}, 0};
    const Hid root = checked(file, H5Gopen2(handle, "/", H5P_DEFAULT), H5Gclose, "open the root group");
    walkGroup(w, root.get(), "/", 0);
    findSeries(w.tree);
    chooseDefault(w.tree);
    return w.tree;
}

/// Looks @p name up on @p path, then on each parent group up to the root.
template <class F> auto nearestAttribute(const fs::path& file, hid_t handle, const std::string& path, F&& lookup)
    -> decltype(lookup(hid_t{})) {
    std::string p = path;
    while (true) {
        const Hid object = checked(file, H5Oopen(handle, p.c_str(), H5P_DEFAULT), H5Oclose, "open " + p);
        if (auto v = lookup(object.get())) return v;
        if (p == "/") return std::nullopt;
        p = parentOf(p);
    }
}

void applyAttributes(const fs::path& file, hid_t handle, const std::string& path, std::size_t rank, Volume& volume,
                     std::size_t fileSteps, std::optional<std::size_t> timeStep) {
    const auto numbers = [&](const char* name, std::size_t count) -> std::optional<std::vector<double>> {
        auto v = nearestAttribute(file, handle, path, [&](hid_t o) { return numericAttribute(o, name); });
        if (!v) return std::nullopt;
        if (v->size() != count) {
            throw FileError(file, "attribute " + quoteForMessage(name) + " of " + escapeForMessage(path) + " (or a parent) has " +
                                      std::to_string(v->size()) + " values, expected " + std::to_string(count));
        }
        for (const double x : *v) {
            if (!std::isfinite(x)) throw FileError(file, "attribute " + quoteForMessage(name) + " of " + escapeForMessage(path) + " is not finite");
        }
        return v;
    };
    glm::dvec3 spacing(1.0), origin(0.0);
    glm::dmat3 direction(1.0);
    const std::size_t spatial = std::min<std::size_t>(rank, 3);
    if (auto s = numbers("spacing", 3)) spacing = {(*s)[0], (*s)[1], (*s)[2]};
    else if (auto d = nearestAttribute(file, handle, path, [&](hid_t o) { return numericAttribute(o, "dx_dy_dz"); })) {
        // gprMax: one value per dataset dimension, slowest first (its arrays are [x][y][z]).
        if (d->size() < spatial) throw FileError(file, "attribute dx_dy_dz has " + std::to_string(d->size()) + " values");
        for (std::size_t a = 0; a < spatial; ++a) spacing[static_cast<int>(a)] = (*d)[spatial - 1 - a];
    } else if (auto e = nearestAttribute(file, handle, path, [&](hid_t o) { return numericAttribute(o, "element_size_um"); })) {
        if (e->size() < spatial) throw FileError(file, "attribute element_size_um has " + std::to_string(e->size()) + " values");
        for (std::size_t a = 0; a < spatial; ++a) spacing[static_cast<int>(a)] = 1e-6 * (*e)[e->size() - 1 - a];
    }
    if (auto o = numbers("origin", 3)) origin = {(*o)[0], (*o)[1], (*o)[2]};
    if (auto d = numbers("direction", 9)) {
        for (int a = 0; a < 3; ++a) {
            direction[a] = glm::dvec3((*d)[static_cast<std::size_t>(3 * a)], (*d)[static_cast<std::size_t>(3 * a + 1)],
                                      (*d)[static_cast<std::size_t>(3 * a + 2)]);
        }
    }
    io::setGeometry(file, volume, spacing, origin, direction);
    if (auto m = numbers("local_to_building", 16)) {
        glm::dmat4 l(1.0);
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) l[c][r] = (*m)[static_cast<std::size_t>(4 * r + c)];
        }
        try {
            volume.setLocalToBuilding(l);
        } catch (const Error& e) {
            throw FileError(file, "attribute local_to_building of " + escapeForMessage(path) + ": " + e.what());
        }
    }
    if (auto u = nearestAttribute(file, handle, path, [&](hid_t o) { return stringAttribute(o, "unit"); })) volume.setUnit(*u);
    if (auto t = nearestAttribute(file, handle, path, [&](hid_t o) { return numericAttribute(o, "times"); })) {
        if (t->size() == fileSteps) {
            if (timeStep) volume.setTimes({(*t)[*timeStep]});
            else if (fileSteps > 1) volume.setTimes(*t);
        }
    }
}

/// Reads @p dataset (or one step of a 4-D one) into volume step @p step, in z-slabs of about 16 MiB.
void readDatasetInto(const fs::path& file, hid_t dataset, const std::string& path, hid_t memType,
                     const std::vector<std::uint64_t>& shape, std::optional<std::uint64_t> fileStep, Volume& volume,
                     std::size_t step, const ProgressCallback& progress, double from, double to) {
    const Hid fileSpace = checked(file, H5Dget_space(dataset), H5Sclose, "get the dataspace of " + escapeForMessage(path));
    const std::size_t rank = shape.size();
    const std::size_t first = fileStep ? 1 : 0;  // the leading time dimension of a 4-D dataset
    std::vector<hsize_t> start(rank, 0), count(shape.begin(), shape.end());
    if (fileStep) {
        start[0] = *fileStep;
        count[0] = 1;
    }
    // Slabs along the slowest spatial dimension.
    const std::uint64_t slowest = shape[first];
    std::uint64_t perUnit = scalarSize(volume.scalarType());
    for (std::size_t a = first + 1; a < rank; ++a) perUnit *= shape[a];
    const std::uint64_t unitsPerSlab = std::max<std::uint64_t>(1, (std::uint64_t{16} << 20) / std::max<std::uint64_t>(perUnit, 1));
    std::byte* dst = volume.mutableBytes(step).data();
    for (std::uint64_t s0 = 0; s0 < slowest; s0 += unitsPerSlab) {
        const std::uint64_t n = std::min(unitsPerSlab, slowest - s0);
        start[first] = s0;
        count[first] = n;
        check(file, H5Sselect_hyperslab(fileSpace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
              "select part of " + escapeForMessage(path));
        const Hid memSpace = checked(file, H5Screate_simple(static_cast<int>(rank), count.data(), nullptr), H5Sclose, "create a dataspace");
        check(file, H5Dread(dataset, memType, memSpace.get(), fileSpace.get(), H5P_DEFAULT, dst + s0 * perUnit),
              "read dataset " + escapeForMessage(path));
        reportProgress(progress, from + (to - from) * static_cast<double>(s0 + n) / static_cast<double>(slowest), "reading");
    }
}

Dims3 volumeDims(const std::vector<std::uint64_t>& spatial) {
    switch (spatial.size()) {
        case 1: return {spatial[0], 1, 1};
        case 2: return {spatial[1], spatial[0], 1};
        default: return {spatial[2], spatial[1], spatial[0]};
    }
}

std::string normalisePath(std::string p) {
    if (p.empty() || p[0] != '/') p = "/" + p;
    while (p.size() > 1 && p.back() == '/') p.pop_back();
    return p;
}

std::string listForMessage(const Hdf5Tree& tree) {
    std::string names;
    std::size_t shown = 0;
    for (const Hdf5Dataset& d : tree.datasets) {
        if (!d.numeric) continue;
        if (shown++ == 12) {
            names += ", ...";
            break;
        }
        names += (names.empty() ? "" : ", ") + escapeForMessage(d.path);
    }
    return names.empty() ? "no numeric datasets" : "datasets: " + names;
}

std::shared_ptr<Volume> read(const fs::path& file, const Hdf5ReadOptions& options) {
    const Hid handle = openFile(file);
    reportProgress(options.progress, 0.0, "reading");
    const Hdf5Tree tree = walk(file, handle.get());
    std::string path = options.dataset.empty() ? tree.defaultVolume : normalisePath(options.dataset);
    if (path.empty()) {
        throw FileError(file, "holds no dataset that reads as a volume by default (3-D, 4-D, a numbered series, or 2-D of at "
                              "least 8 x 8); choose one with --dataset (" + listForMessage(tree) + ")");
    }
    // The dataset paths making up the volume, one per time step (a 4-D dataset: itself).
    std::vector<std::string> stepPaths;
    std::vector<std::uint64_t> shape;
    std::string geometryPath = path;
    const auto series = std::find_if(tree.series.begin(), tree.series.end(), [&](const Hdf5Series& s) { return s.group == path; });
    const auto dataset = std::find_if(tree.datasets.begin(), tree.datasets.end(), [&](const Hdf5Dataset& d) { return d.path == path; });
    if (dataset != tree.datasets.end()) {
        if (!dataset->numeric) throw FileError(file, "dataset " + escapeForMessage(path) + " has type " + dataset->type + ", not a number type bauvox reads");
        if (!usableShape(dataset->shape)) {
            std::string s;
            for (const auto d : dataset->shape) s += (s.empty() ? "" : " x ") + std::to_string(d);
            throw FileError(file, "dataset " + escapeForMessage(path) + " has shape (" + (s.empty() ? "scalar" : s) +
                                      "); bauvox reads 1-D to 4-D datasets without empty dimensions");
        }
        stepPaths = {path};
        shape = dataset->shape;
    } else if (series != tree.series.end()) {
        stepPaths = series->steps;
        shape = series->shape;
    } else if (std::any_of(tree.groups.begin(), tree.groups.end(), [&](const Hdf5Group& g) { return g.path == path; })) {
        throw FileError(file, escapeForMessage(path) + " is a group, not a dataset or a numbered series (" + listForMessage(tree) + ")");
    } else {
        throw FileError(file, "no dataset " + escapeForMessage(path) + " (" + listForMessage(tree) + ")");
    }
    const bool fourD = shape.size() == 4;
    const std::size_t fileSteps = fourD ? static_cast<std::size_t>(shape[0]) : stepPaths.size();
    if (options.timeStep && *options.timeStep >= fileSteps) {
        throw FileError(file, escapeForMessage(path) + " has " + std::to_string(fileSteps) + " time step(s); step " +
                                  std::to_string(*options.timeStep) + " does not exist");
    }
    const std::vector<std::uint64_t> spatial(shape.begin() + (fourD ? 1 : 0), shape.end());
    const std::size_t steps = options.timeStep ? 1 : fileSteps;

    const Hid first = checked(file, H5Dopen2(handle.get(), stepPaths[0].c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + stepPaths[0]);
    const Hid firstType = checked(file, H5Dget_type(first.get()), H5Tclose, "get the type of " + stepPaths[0]);
    const auto [memType, scalarType] = memoryType(firstType.get());
    auto volume = io::allocateVolume(file, volumeDims(spatial), scalarType, steps);
    volume->setName(leafOf(path) == "" ? file.stem().string() : leafOf(path));
    applyAttributes(file, handle.get(), geometryPath, spatial.size(), *volume, fileSteps, options.timeStep);

    std::vector<double> times;
    for (std::size_t k = 0; k < steps; ++k) {
        const std::size_t fileStep = options.timeStep ? *options.timeStep : k;
        const double from = static_cast<double>(k) / static_cast<double>(steps), to = static_cast<double>(k + 1) / static_cast<double>(steps);
        if (fourD) {
            readDatasetInto(file, first.get(), path, memType, shape, fileStep, *volume, k, options.progress, from, to);
        } else {
            const std::string& stepPath = stepPaths[fileStep];
            const Hid d = checked(file, H5Dopen2(handle.get(), stepPath.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + stepPath);
            readDatasetInto(file, d.get(), stepPath, memType, shape, std::nullopt, *volume, k, options.progress, from, to);
            if (stepPaths.size() > 1) {
                if (auto t = numericAttribute(d.get(), "time"); t && t->size() == 1) times.push_back((*t)[0]);
            }
        }
    }
    if (!times.empty() && times.size() == steps && volume->times().empty()) volume->setTimes(times);
    return volume;
}

}  // namespace

Hdf5Tree listHdf5(const fs::path& file) {
    return io::namingLimits(file, [&] {
        const Hid handle = openFile(file);
        return walk(file, handle.get());
    });
}

std::shared_ptr<Volume> readHdf5(const fs::path& file, const Hdf5ReadOptions& options) {
    return io::namingLimits(file, [&] { return read(file, options); });
}

namespace {

hid_t nativeType(ScalarType t) {
    switch (t) {
        case ScalarType::UInt8: return H5T_NATIVE_UINT8;
        case ScalarType::Int8: return H5T_NATIVE_INT8;
        case ScalarType::UInt16: return H5T_NATIVE_UINT16;
        case ScalarType::Int16: return H5T_NATIVE_INT16;
        case ScalarType::UInt32: return H5T_NATIVE_UINT32;
        case ScalarType::Int32: return H5T_NATIVE_INT32;
        case ScalarType::Float32: return H5T_NATIVE_FLOAT;
        case ScalarType::Float64: break;
    }
    return H5T_NATIVE_DOUBLE;
}

void writeNumbers(const fs::path& file, hid_t object, const char* name, std::span<const double> values) {
    const hsize_t n = values.size();
    const Hid space = checked(file, H5Screate_simple(1, &n, nullptr), H5Sclose, "create a dataspace");
    const Hid attr = checked(file, H5Acreate2(object, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                             std::string("create attribute ") + name);
    check(file, H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, values.data()), std::string("write attribute ") + name);
}

void writeText(const fs::path& file, hid_t object, const char* name, const std::string& text) {
    const Hid type = checked(file, H5Tcopy(H5T_C_S1), H5Tclose, "create a string type");
    check(file, H5Tset_size(type.get(), std::max<std::size_t>(text.size(), 1)), "size a string type");
    check(file, H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "pad a string type");
    const Hid space = checked(file, H5Screate(H5S_SCALAR), H5Sclose, "create a dataspace");
    const Hid attr = checked(file, H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                             std::string("create attribute ") + name);
    std::string padded = text;
    if (padded.empty()) padded.push_back('\0');
    check(file, H5Awrite(attr.get(), type.get(), padded.data()), std::string("write attribute ") + name);
}

void writeVolumeAttributes(const fs::path& file, hid_t object, const Volume& v, const std::string& sourceFile) {
    const glm::dvec3 s = v.spacing(), o = v.origin();
    writeNumbers(file, object, "spacing", std::array{s.x, s.y, s.z});
    writeNumbers(file, object, "origin", std::array{o.x, o.y, o.z});
    std::array<double, 9> d{};
    for (int a = 0; a < 3; ++a) {
        for (int r = 0; r < 3; ++r) d[static_cast<std::size_t>(3 * a + r)] = v.direction()[a][r];
    }
    writeNumbers(file, object, "direction", d);
    std::array<double, 16> m{};
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) m[static_cast<std::size_t>(4 * r + c)] = v.localToBuilding()[c][r];
    }
    writeNumbers(file, object, "local_to_building", m);
    writeText(file, object, "bauvox_scalar_type", std::string(scalarTypeName(v.scalarType())));
    if (!v.unit().empty()) writeText(file, object, "unit", v.unit());
    if (!sourceFile.empty()) writeText(file, object, "source_file", sourceFile);
    const ValueRange range = v.valueRange();
    if (range.valid()) writeNumbers(file, object, "value_range", std::array{range.min, range.max});
    if (!v.times().empty()) writeNumbers(file, object, "times", v.times());
}

void writeStep(const fs::path& file, hid_t location, const char* name, const Volume& v, std::size_t step,
               const std::string& sourceFile, const ProgressCallback& progress, double from, double to) {
    const Dims3& d = v.dims();
    const std::array<hsize_t, 3> shape{d[2], d[1], d[0]};
    const Hid space = checked(file, H5Screate_simple(3, shape.data(), nullptr), H5Sclose, "create a dataspace");
    const Hid dcpl = checked(file, H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create dataset properties");
    const std::array<hsize_t, 3> chunk{std::min<hsize_t>(shape[0], 16), std::min<hsize_t>(shape[1], 64), std::min<hsize_t>(shape[2], 64)};
    check(file, H5Pset_chunk(dcpl.get(), 3, chunk.data()), "set the chunk size");
    if (H5Zfilter_avail(H5Z_FILTER_SHUFFLE) > 0) check(file, H5Pset_shuffle(dcpl.get()), "enable the shuffle filter");
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) check(file, H5Pset_deflate(dcpl.get(), 4), "enable deflate compression");
    const hid_t type = nativeType(v.scalarType());
    const Hid dataset = checked(file, H5Dcreate2(location, name, type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                                H5Dclose, std::string("create dataset ") + name);
    const std::byte* src = v.bytes(step).data();
    const std::uint64_t slice = d[0] * d[1] * scalarSize(v.scalarType());
    const std::uint64_t slabs = std::max<std::uint64_t>(chunk[0], (std::uint64_t{16} << 20) / std::max<std::uint64_t>(slice, 1) / chunk[0] * chunk[0]);
    for (std::uint64_t z = 0; z < d[2]; z += slabs) {
        const std::uint64_t n = std::min(slabs, d[2] - z);
        const std::array<hsize_t, 3> start{z, 0, 0}, count{n, shape[1], shape[2]};
        check(file, H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), "select a slab");
        const Hid mem = checked(file, H5Screate_simple(3, count.data(), nullptr), H5Sclose, "create a dataspace");
        check(file, H5Dwrite(dataset.get(), type, mem.get(), space.get(), H5P_DEFAULT, src + z * slice), std::string("write dataset ") + name);
        reportProgress(progress, from + (to - from) * static_cast<double>(z + n) / static_cast<double>(d[2]), "writing");
    }
    if (v.timeStepCount() > 1 && !v.times().empty()) writeNumbers(file, dataset.get(), "time", std::array{v.times()[step]});
    if (v.timeStepCount() == 1) writeVolumeAttributes(file, dataset.get(), v, sourceFile);
}

}  // namespace

void writeHdf5(const fs::path& file, std::span<const Volume* const> volumes, const std::string& sourceFile,
               const ProgressCallback& progress) {
    silenceHdf5();
    std::set<std::string> names;
    std::size_t total = 0;
    for (const Volume* v : volumes) {
        if (v->name().empty()) throw FileError(file, "every volume written to an .h5 file needs a name");
        if (v->name().find('/') != std::string::npos || v->name() == "." || v->name() == "..") {
            throw FileError(file, "volume name " + quoteForMessage(v->name()) + " cannot be an HDF5 dataset name");
        }
        if (!names.insert(v->name()).second) throw FileError(file, "two volumes are named " + quoteForMessage(v->name()));
        total += v->timeStepCount();
    }
    writePathAtomically(file, [&](const fs::path& temporary) {
        const Hid fapl = noLockingAccess(file);
        // HDF5 1.8 object headers keep large attributes in dense storage: the times of an annual
        // series (8760 doubles) exceed the 64 KiB that the 1.0 format allows. Only then: the
        // earliest format stays the default, which every HDF5 reader opens.
        const bool largeAttributes = std::any_of(volumes.begin(), volumes.end(), [](const Volume* v) {
            return v->times().size() * sizeof(double) > kCompactAttributeBytes;
        });
        if (largeAttributes) {
            check(file, H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST), "set the file format version");
        }
        const Hid out = checked(file, H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose,
                                "create the file");
        const Hid root = checked(file, H5Gopen2(out.get(), "/", H5P_DEFAULT), H5Gclose, "open the root group");
        writeNumbers(file, root.get(), "bauvox_format", std::array{1.0});
        std::size_t done = 0;
        for (const Volume* v : volumes) {
            if (v->timeStepCount() == 1) {
                writeStep(file, out.get(), v->name().c_str(), *v, 0, sourceFile, progress,
                          static_cast<double>(done) / static_cast<double>(total), static_cast<double>(done + 1) / static_cast<double>(total));
                ++done;
                continue;
            }
            const Hid group = checked(file, H5Gcreate2(out.get(), v->name().c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                                      H5Gclose, "create group " + v->name());
            writeVolumeAttributes(file, group.get(), *v, sourceFile);
            for (std::size_t s = 0; s < v->timeStepCount(); ++s) {
                char stepName[32];
                std::snprintf(stepName, sizeof stepName, "t%04zu", s);
                writeStep(file, group.get(), stepName, *v, s, {}, progress, static_cast<double>(done) / static_cast<double>(total),
                          static_cast<double>(done + 1) / static_cast<double>(total));
                ++done;
            }
        }
        check(file, H5Fflush(out.get(), H5F_SCOPE_GLOBAL), "flush the file");
    });
}

namespace {

class Hdf5Importer final : public VolumeImporter {
public:
    std::string_view format() const noexcept override { return "hdf5"; }
    std::string_view displayName() const noexcept override { return "HDF5"; }
    std::span<const std::string_view> extensions() const noexcept override { return kExtensions; }
    std::string_view selector() const noexcept override { return "dataset"; }
    std::string_view library() const noexcept override { return "the HDF5 library"; }
    bool sniff(std::string_view head) const noexcept override {
        // The signature sits at 0, 512, 1024, 2048, ... (after a user block); the head shows the first ones.
        static constexpr std::string_view kSignature("\x89HDF\r\n\x1a\n", 8);
        for (std::size_t at = 0; at + kSignature.size() <= head.size(); at = at == 0 ? 512 : at * 2) {
            if (head.substr(at, kSignature.size()) == kSignature) return true;
        }
        return false;
    }
    std::string_view signatureDescription() const noexcept override { return "has no HDF5 signature"; }
    std::shared_ptr<Volume> read(const fs::path& file, const VolumeReadOptions& options) const override {
        return readHdf5(file, {.dataset = options.grid, .timeStep = options.timeStep, .progress = options.progress});
    }
    VolumeFileContents contents(const fs::path& file) const override {
        VolumeFileContents c;
        c.hdf5 = listHdf5(file);
        c.hasDefaultVolume = !c.hdf5->defaultVolume.empty();
        return c;
    }

private:
    static constexpr std::array<std::string_view, 4> kExtensions{".h5", ".hdf5", ".hdf", ".he5"};
};

}  // namespace

const VolumeImporter& detail::hdf5Importer() {
    static const Hdf5Importer importer;
    return importer;
}

}  // namespace bauvox::importers
