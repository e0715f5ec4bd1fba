#include "bauvox/importers/VdbFile.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <set>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include "Importers.hpp"
#include "bauvox/core/AtomicFile.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

// Metadata keys of bauvox's own grids (documented in docs/formats.md).
constexpr const char* kMetaFormat = "bauvox_format";
/// OpenVDB's messages name the class and what failed: room for them.
constexpr std::size_t kOpenVdbMessageCharacters = 300;
constexpr const char* kMetaScalarType = "bauvox_scalar_type";
constexpr const char* kMetaIndexMin = "bauvox_index_min";
constexpr const char* kMetaDims = "bauvox_dims";
constexpr const char* kMetaLocalToBuilding = "local_to_building";
// The grid transform, as OpenVDB stores and rebuilds it, can differ from the volume's spacing and
// origin in the last bits; these keep them exactly.
constexpr const char* kMetaSpacing = "bauvox_spacing";
constexpr const char* kMetaOrigin = "bauvox_origin";
constexpr const char* kMetaDirection = "bauvox_direction";
constexpr const char* kMetaUnit = "unit";
constexpr const char* kMetaValueRange = "value_range";
constexpr const char* kMetaSourceFile = "source_file";
constexpr const char* kMetaTimeStep = "time_step";
constexpr const char* kMetaTime = "time";

void initialiseOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

std::string stepGridName(const std::string& name, std::size_t step) {
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, ".t%04zu", step);
    return name + suffix;
}

// glm's column-major dmat4 and OpenVDB's row-vector Mat4d have the same element order:
// glm m[i][j] == vdb m(i, j), translation in [3][0..2] for both.
openvdb::Mat4d toVdb(const glm::dmat4& m) {
    openvdb::Mat4d out;
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) out(i, j) = m[i][j];
    }
    return out;
}

glm::dmat4 fromVdb(const openvdb::Mat4d& m) {
    glm::dmat4 out;
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) out[i][j] = m(i, j);
    }
    return out;
}

template <class T> std::optional<T> meta(const openvdb::GridBase& grid, const char* key) {
    const auto value = grid.getMetadata<openvdb::TypedMetadata<T>>(key);
    if (!value) return std::nullopt;
    return value->value();
}

/// The VDB grid type that stores a bauvox scalar type losslessly.
template <class F> void withGridTypeFor(ScalarType type, F&& f) {
    switch (type) {
        case ScalarType::Float32: return f(openvdb::FloatGrid::create(0.0f));
        case ScalarType::Float64: return f(openvdb::DoubleGrid::create(0.0));
        case ScalarType::UInt32: return f(openvdb::Int64Grid::create(0));
        case ScalarType::UInt8:
        case ScalarType::Int8:
        case ScalarType::UInt16:
        case ScalarType::Int16:
        case ScalarType::Int32: return f(openvdb::Int32Grid::create(0));
    }
}

/// z-slabs of at most about 16 MiB (in the larger of the two value types), a multiple of a leaf
/// node's 8 voxels thick so that no leaf straddles two slabs, cover the box.
template <class F> void forEachSlab(const openvdb::CoordBBox& box, std::size_t bytesPerVoxel, F&& f) {
    const openvdb::Coord extent = box.dim();
    const std::uint64_t sliceBytes = static_cast<std::uint64_t>(extent[0]) * static_cast<std::uint64_t>(extent[1]) * bytesPerVoxel;
    std::uint64_t thickness = std::max<std::uint64_t>(1, (std::uint64_t{16} << 20) / std::max<std::uint64_t>(sliceBytes, 1));
    thickness = std::max<std::uint64_t>(8, thickness / 8 * 8);
    for (std::int64_t z0 = box.min()[2]; z0 <= box.max()[2]; z0 += static_cast<std::int64_t>(thickness)) {
        const std::int64_t z1 = std::min<std::int64_t>(box.max()[2], z0 + static_cast<std::int64_t>(thickness) - 1);
        f(openvdb::CoordBBox(openvdb::Coord(box.min()[0], box.min()[1], static_cast<int>(z0)),
                             openvdb::Coord(box.max()[0], box.max()[1], static_cast<int>(z1))));
    }
}

template <class GridPtr> void fillGrid(GridPtr& grid, const Volume& volume, std::size_t step) {
    using GridT = typename GridPtr::element_type;
    using ValueT = typename GridT::ValueType;
    const Dims3& d = volume.dims();
    const openvdb::CoordBBox box(openvdb::Coord(0, 0, 0),
                                 openvdb::Coord(static_cast<int>(d[0] - 1), static_cast<int>(d[1] - 1),
                                                static_cast<int>(d[2] - 1)));
    visitScalarType(volume.scalarType(), [&]<class T>(T) {
        const auto src = volume.values<T>(step);
        const std::size_t slice = static_cast<std::size_t>(d[0] * d[1]);
        std::vector<ValueT> converted;
        forEachSlab(box, std::max(sizeof(T), sizeof(ValueT)), [&](const openvdb::CoordBBox& slab) {
            // bauvox's layout is OpenVDB's LayoutXYZ (x fastest), so a z-slab is one contiguous run.
            const std::size_t first = static_cast<std::size_t>(slab.min()[2]) * slice;
            const std::size_t count = static_cast<std::size_t>(slab.dim()[2]) * slice;
            ValueT* values = nullptr;
            if constexpr (std::is_same_v<T, ValueT>) {
                // Dense only reads here (copyFromDense); the cast lets it wrap the volume's own data.
                values = const_cast<ValueT*>(src.data() + first);
            } else {
                converted.resize(count);
                for (std::size_t i = 0; i < count; ++i) converted[i] = static_cast<ValueT>(src[first + i]);
                values = converted.data();
            }
            openvdb::tools::Dense<ValueT, openvdb::tools::LayoutXYZ> dense(slab, values);
            // Tolerance 0: only voxels equal to the background (0) become inactive; they read back as 0.
            openvdb::tools::copyFromDense(dense, *grid, ValueT(0));
        });
        if constexpr (std::is_floating_point_v<T>) {
            // copyFromDense's approximate comparison counts NaN ("no data") as background; store it explicitly.
            auto accessor = grid->getAccessor();
            for (std::size_t i = 0; i < src.size(); ++i) {
                if (std::isnan(src[i])) {
                    const auto x = static_cast<int>(i % d[0]), y = static_cast<int>((i / d[0]) % d[1]),
                               z = static_cast<int>(i / (d[0] * d[1]));
                    accessor.setValueOn(openvdb::Coord(x, y, z), static_cast<ValueT>(src[i]));
                }
            }
        }
    });
}

template <class GridT, class T>
void copyGridToVolume(const GridT& grid, const openvdb::CoordBBox& box, Volume& volume, std::size_t step,
                      const ProgressCallback& progress, double from, double to) {
    using ValueT = typename GridT::ValueType;
    const auto out = volume.mutableValues<T>(step);
    const openvdb::Coord extent = box.dim();
    const std::size_t slice = static_cast<std::size_t>(extent[0]) * static_cast<std::size_t>(extent[1]);
    forEachSlab(box, std::max(sizeof(T), sizeof(ValueT)), [&](const openvdb::CoordBBox& slab) {
        const std::size_t first = static_cast<std::size_t>(slab.min()[2] - box.min()[2]) * slice;
        const std::size_t count = static_cast<std::size_t>(slab.dim()[2]) * slice;
        if constexpr (std::is_same_v<ValueT, T>) {
            openvdb::tools::Dense<ValueT, openvdb::tools::LayoutXYZ> dense(slab, out.data() + first);
            openvdb::tools::copyToDense(grid, dense);
        } else {
            openvdb::tools::Dense<ValueT, openvdb::tools::LayoutXYZ> dense(slab);  // one slab, converted below
            openvdb::tools::copyToDense(grid, dense);
            const ValueT* src = dense.data();
            for (std::size_t i = 0; i < count; ++i) out[first + i] = static_cast<T>(src[i]);
        }
        const double done = static_cast<double>(slab.max()[2] - box.min()[2] + 1) / static_cast<double>(extent[2]);
        reportProgress(progress, from + (to - from) * done, "reading grids");
    });
}

/// The ScalarType a grid's voxels are read into.
std::optional<ScalarType> scalarTypeFor(const openvdb::GridBase& grid) {
    if (auto stored = meta<std::string>(grid, kMetaScalarType)) {
        if (auto t = scalarTypeFromName(*stored)) return t;
    }
    if (grid.isType<openvdb::FloatGrid>()) return ScalarType::Float32;
    if (grid.isType<openvdb::DoubleGrid>()) return ScalarType::Float64;
    if (grid.isType<openvdb::Int32Grid>()) return ScalarType::Int32;
    if (grid.isType<openvdb::Int64Grid>()) return ScalarType::Float64;  // int64 does not fit any narrower type
    if (grid.isType<openvdb::BoolGrid>()) return ScalarType::UInt8;
    return std::nullopt;
}

void readGridInto(const fs::path& file, const openvdb::GridBase& grid, const openvdb::CoordBBox& box, Volume& volume,
                  std::size_t step, const ProgressCallback& progress, double from, double to) {
    const bool ok = visitScalarType(volume.scalarType(), [&]<class T>(T) {
        const auto copy = [&]<class GridT>(const GridT*) {
            if (!grid.isType<GridT>()) return false;
            copyGridToVolume<GridT, T>(static_cast<const GridT&>(grid), box, volume, step, progress, from, to);
            return true;
        };
        return copy(static_cast<const openvdb::FloatGrid*>(nullptr)) || copy(static_cast<const openvdb::DoubleGrid*>(nullptr)) ||
               copy(static_cast<const openvdb::Int32Grid*>(nullptr)) || copy(static_cast<const openvdb::Int64Grid*>(nullptr)) ||
               copy(static_cast<const openvdb::BoolGrid*>(nullptr));
    });
    if (!ok) throw FileError(file, "grid " + quoteForMessage(grid.getName()) + " has unsupported value type " + grid.valueType());
}

/// Runs @p body, turning what OpenVDB throws on a bad file (its own exceptions, stream failures,
/// absurd allocations from a corrupt header) into a FileError naming @p file.
template <class F> auto guardOpenVdb(const fs::path& file, const char* doing, F&& body) {
    try {
        return body();
    } catch (const Error&) {
        throw;
    } catch (const openvdb::Exception& e) {
        // OpenVDB quotes what it read (a grid type name), raw.
        throw FileError(file, std::string(doing) + ": " + escapeForMessage(e.what(), kOpenVdbMessageCharacters));
    } catch (const std::bad_alloc&) {
        throw FileError(file, std::string(doing) + ": out of memory (a corrupt size in the file?)");
    } catch (const std::exception& e) {
        throw FileError(file, std::string(doing) + ": " + escapeForMessage(e.what(), kOpenVdbMessageCharacters));
    }
}

void requireRegularFile(const fs::path& file) {
    std::error_code ec;
    if (!fs::exists(file, ec)) throw FileError(file, "no such file");
    if (!fs::is_regular_file(file, ec)) throw FileError(file, "is not a regular file");
    if (fs::file_size(file, ec) == 0) throw FileError(file, "file is empty");
}

/// The volume's geometry from the grid transform: spacing, direction and the origin of @p box.min().
/// @p volume is a Volume or a BrickedVolume.
template <class Target>
void applyTransform(const fs::path& file, const openvdb::GridBase& grid, const openvdb::CoordBBox& box, Target& volume) {
    const auto map = grid.transform().baseMap()->getAffineMap();
    if (!grid.transform().isLinear() || !map) {
        throw FileError(file, "grid " + quoteForMessage(grid.getName()) + " has a non-linear (frustum) transform");
    }
    const glm::dmat4 indexToLocal = fromVdb(map->getMat4());
    const glm::dvec3 minIndex(box.min()[0], box.min()[1], box.min()[2]);
    glm::dvec3 spacing;
    glm::dmat3 direction;
    for (int c = 0; c < 3; ++c) {
        const glm::dvec3 axis(indexToLocal[c]);
        spacing[c] = glm::length(axis);
        direction[c] = spacing[c] > 0 ? axis / spacing[c] : axis;
    }
    glm::dvec3 origin(indexToLocal * glm::dvec4(minIndex, 1.0));
    const auto exactSpacing = meta<openvdb::Vec3d>(grid, kMetaSpacing);
    const auto exactOrigin = meta<openvdb::Vec3d>(grid, kMetaOrigin);
    const auto exactDirection = meta<openvdb::Mat4d>(grid, kMetaDirection);
    if (exactSpacing && exactOrigin && exactDirection) {
        spacing = {(*exactSpacing)[0], (*exactSpacing)[1], (*exactSpacing)[2]};
        origin = {(*exactOrigin)[0], (*exactOrigin)[1], (*exactOrigin)[2]};
        direction = glm::dmat3(fromVdb(*exactDirection));
    }
    try {
        volume.setSpacing(spacing);
        volume.setDirection(direction);
        volume.setOrigin(origin);
        if (auto m = meta<openvdb::Mat4d>(grid, kMetaLocalToBuilding)) volume.setLocalToBuilding(fromVdb(*m));
    } catch (const FileError&) {
        throw;
    } catch (const Error& e) {
        throw FileError(file, "grid " + quoteForMessage(grid.getName()) + ": " + e.what());
    }
}

/// The index box a grid's volume spans: bauvox's own recorded box, else the active voxels' box.
openvdb::CoordBBox volumeBox(const fs::path& file, const openvdb::GridBase& grid) {
    const auto indexMin = meta<openvdb::Vec3i>(grid, kMetaIndexMin);
    const auto dims = meta<openvdb::Vec3i>(grid, kMetaDims);
    openvdb::CoordBBox box;
    if (indexMin && dims) {
        for (int c = 0; c < 3; ++c) {
            const std::int64_t end = static_cast<std::int64_t>((*indexMin)[c]) + (*dims)[c] - 1;
            if ((*dims)[c] <= 0 || end > std::numeric_limits<int>::max()) {
                throw FileError(file, "grid " + quoteForMessage(grid.getName()) + " has invalid bauvox_dims");
            }
        }
        box = openvdb::CoordBBox(openvdb::Coord(*indexMin), openvdb::Coord(*indexMin + *dims - openvdb::Vec3i(1)));
    } else {
        box = grid.evalActiveVoxelBoundingBox();
    }
    if (box.empty()) throw FileError(file, "grid " + quoteForMessage(grid.getName()) + " has no active voxels");
    return box;
}

/// The grids that form the volume asked for: the grid named `name`, or the steps `<name>.tNNNN` of a
/// time series. Without a name: the first grid, or the whole series the first grid belongs to.
struct SelectedGrids {
    std::string name;
    std::vector<std::string> gridNames;
};

SelectedGrids selectGrids(const fs::path& file, const openvdb::GridPtrVec& metadata, const VdbReadOptions& options) {
    if (metadata.empty()) throw FileError(file, "contains no grids");
    std::string name = options.grid;
    if (name.empty()) {
        const auto& first = *metadata[0];
        const auto step = meta<openvdb::Int32>(first, kMetaTimeStep);
        name = first.getName();
        if (step && *step >= 0) {
            const std::string suffix = stepGridName("", static_cast<std::size_t>(*step));
            if (name.size() > suffix.size() && name.ends_with(suffix)) name.resize(name.size() - suffix.size());
        }
    }
    std::vector<std::string> gridNames;
    std::map<int, std::string> steps;
    for (const auto& g : metadata) {
        if (g->getName() == name) gridNames = {name};
        const auto step = meta<openvdb::Int32>(*g, kMetaTimeStep);
        if (step && *step >= 0 && g->getName() == stepGridName(name, static_cast<std::size_t>(*step))) {
            steps[*step] = g->getName();
        }
    }
    if (gridNames.empty() && !steps.empty()) {
        if (steps.begin()->first != 0 || steps.rbegin()->first != static_cast<int>(steps.size()) - 1) {
            throw FileError(file, "time series " + quoteForMessage(name) + " has missing steps");
        }
        for (const auto& [step, n] : steps) gridNames.push_back(n);
    }
    if (gridNames.empty()) {
        std::string known;
        for (const auto& g : metadata) known += (known.empty() ? "" : ", ") + escapeForMessage(g->getName());
        throw FileError(file, "no grid named " + quoteForMessage(name) + " (grids: " + known + ")");
    }
    if (options.timeStep) {
        if (*options.timeStep >= gridNames.size()) {
            throw FileError(file, "grid " + quoteForMessage(name) + " has " + std::to_string(gridNames.size()) +
                                      " time step(s); step " + std::to_string(*options.timeStep) + " does not exist");
        }
        gridNames = {gridNames[*options.timeStep]};
    }

    return {std::move(name), std::move(gridNames)};
}

}  // namespace

std::vector<VdbGridInfo> listVdbGrids(const fs::path& file) {
    initialiseOpenVdb();
    requireRegularFile(file);
    return guardOpenVdb(file, "cannot read OpenVDB file", [&] {
        std::vector<VdbGridInfo> out;
        openvdb::io::File vdb(file.string());
        vdb.open(false);
        const auto grids = vdb.readAllGridMetadata();
        for (const auto& grid : *grids) {
            VdbGridInfo info;
            info.name = grid->getName();
            info.valueType = grid->valueType();
            const auto count = meta<openvdb::Int64>(*grid, openvdb::GridBase::META_FILE_VOXEL_COUNT);
            const auto lo = meta<openvdb::Vec3i>(*grid, openvdb::GridBase::META_FILE_BBOX_MIN);
            const auto hi = meta<openvdb::Vec3i>(*grid, openvdb::GridBase::META_FILE_BBOX_MAX);
            if (count && lo && hi) {
                info.activeVoxelCount = static_cast<std::uint64_t>(*count);
                info.indexBox = {(*lo)[0], (*lo)[1], (*lo)[2], (*hi)[0], (*hi)[1], (*hi)[2]};
            } else {
                // Written without per-grid statistics: read the grid to count.
                const auto full = vdb.readGrid(grid->getName());
                info.activeVoxelCount = full->activeVoxelCount();
                const openvdb::CoordBBox box = full->evalActiveVoxelBoundingBox();
                if (!box.empty()) info.indexBox = {box.min()[0], box.min()[1], box.min()[2], box.max()[0], box.max()[1], box.max()[2]};
            }
            const openvdb::Vec3d vs = grid->voxelSize();
            info.voxelSize = {vs[0], vs[1], vs[2]};
            if (auto step = meta<openvdb::Int32>(*grid, kMetaTimeStep)) info.timeStep = *step;
            out.push_back(std::move(info));
        }
        vdb.close();
        return out;
    });
}

VdbGridShape vdbGridShape(const fs::path& file, const VdbReadOptions& options) {
    initialiseOpenVdb();
    requireRegularFile(file);
    return guardOpenVdb(file, "cannot read OpenVDB file", [&] {
        openvdb::io::File vdb(file.string());
        vdb.open(false);
        const auto metadata = vdb.readAllGridMetadata();
        const SelectedGrids selected = selectGrids(file, *metadata, options);
        openvdb::GridBase::ConstPtr first;
        for (const auto& g : *metadata) {
            if (g->getName() == selected.gridNames.front()) first = g;
        }
        const auto type = scalarTypeFor(*first);
        if (!type) throw FileError(file, "grid " + quoteForMessage(first->getName()) + " has unsupported value type " + first->valueType());
        VdbGridShape shape;
        shape.scalarType = *type;
        shape.timeSteps = selected.gridNames.size();
        const auto count = meta<openvdb::Int64>(*first, openvdb::GridBase::META_FILE_VOXEL_COUNT);
        const auto lo = meta<openvdb::Vec3i>(*first, openvdb::GridBase::META_FILE_BBOX_MIN);
        const auto hi = meta<openvdb::Vec3i>(*first, openvdb::GridBase::META_FILE_BBOX_MAX);
        openvdb::CoordBBox box;
        if (count && lo && hi && *count >= 0) {
            shape.activeVoxels = static_cast<std::uint64_t>(*count);
            // volumeBox on the metadata: bauvox's recorded box, else the file's statistics' active box.
            box = meta<openvdb::Vec3i>(*first, kMetaDims) ? volumeBox(file, *first) : openvdb::CoordBBox(openvdb::Coord(*lo), openvdb::Coord(*hi));
            if (box.empty()) throw FileError(file, "grid " + quoteForMessage(first->getName()) + " has no active voxels");
        } else {
            // Written without per-grid statistics: read the grid to count.
            const openvdb::GridBase::Ptr grid = vdb.readGrid(first->getName());
            shape.activeVoxels = grid->activeVoxelCount();
            box = volumeBox(file, *grid);
        }
        vdb.close();
        const openvdb::Coord extent = box.dim();
        shape.dims = {static_cast<std::uint64_t>(extent[0]), static_cast<std::uint64_t>(extent[1]), static_cast<std::uint64_t>(extent[2])};
        return shape;
    });
}

std::shared_ptr<Volume> readVdb(const fs::path& file, const std::string& gridName, const ProgressCallback& progress) {
    return readVdb(file, VdbReadOptions{.grid = gridName, .timeStep = std::nullopt, .progress = progress});
}

std::shared_ptr<Volume> readVdb(const fs::path& file, const VdbReadOptions& options) {
    initialiseOpenVdb();
    requireRegularFile(file);
    reportProgress(options.progress, 0.0, "reading grids");
    return guardOpenVdb(file, "cannot read OpenVDB file", [&] {
        openvdb::io::File vdb(file.string());
        vdb.open(false);
        const auto metadata = vdb.readAllGridMetadata();

        SelectedGrids selected = selectGrids(file, *metadata, options);
        const std::string& name = selected.name;
        const std::vector<std::string>& gridNames = selected.gridNames;

        std::shared_ptr<Volume> volume;
        std::vector<double> times;
        openvdb::CoordBBox box;
        const double count = static_cast<double>(gridNames.size());
        for (std::size_t s = 0; s < gridNames.size(); ++s) {
            const openvdb::GridBase::Ptr grid = vdb.readGrid(gridNames[s]);
            if (s == 0) {
                const auto type = scalarTypeFor(*grid);
                if (!type) throw FileError(file, "grid " + quoteForMessage(gridNames[s]) + " has unsupported value type " + grid->valueType());
                box = volumeBox(file, *grid);
                const openvdb::Coord extent = box.dim();
                const Dims3 d{static_cast<std::uint64_t>(extent[0]), static_cast<std::uint64_t>(extent[1]),
                              static_cast<std::uint64_t>(extent[2])};
                try {
                    volume = std::make_shared<Volume>(d, *type, gridNames.size());
                } catch (const LimitError& e) {
                    throw FileError(file, "grid " + quoteForMessage(gridNames[s]) + ": active bounding box " + e.what());
                }
                applyTransform(file, *grid, box, *volume);
                volume->setName(name);
                if (auto unit = meta<std::string>(*grid, kMetaUnit)) volume->setUnit(*unit);
            } else if (scalarTypeFor(*grid) != volume->scalarType()) {
                throw FileError(file, "time step grid " + quoteForMessage(gridNames[s]) + " has another value type than step 0");
            }
            if (auto t = meta<double>(*grid, kMetaTime)) times.push_back(*t);
            readGridInto(file, *grid, box, *volume, s, options.progress, static_cast<double>(s) / count,
                         static_cast<double>(s + 1) / count);
        }
        vdb.close();
        if (times.size() == gridNames.size() && (gridNames.size() > 1 || options.timeStep)) volume->setTimes(std::move(times));
        return volume;
    });
}

namespace {

/// What the page table of a sparse read knows of a brick before its voxels are gathered.
enum class BrickSource : std::uint8_t {
    Background,  ///< no leaf or non-background tile reaches its stored voxels: uniform background
    Tile,        ///< its stored voxels lie inside one tile: uniform with the tile's value (already set)
    Nodes,       ///< leaves or tiles reach it: its voxels are gathered from the tree
};

/// On one axis, the bricks whose stored voxels (border included, clamped to [0, n - 1]) meet the
/// voxels [lo, hi] (relative to the volume's first voxel), and whether brick b's lie inside them.
struct AxisBricks {
    std::uint64_t first;
    std::uint64_t last;
};

AxisBricks bricksMeeting(std::int64_t lo, std::int64_t hi, std::uint64_t bricks) {
    // Brick b stores voxels [b B - 1, b B + B].
    const auto b = static_cast<std::int64_t>(kBrickSize);
    const std::int64_t first = lo <= 0 ? 0 : (lo - 1) / b;
    const std::int64_t last = std::min<std::int64_t>(static_cast<std::int64_t>(bricks) - 1, (hi + 1) / b);
    return {static_cast<std::uint64_t>(first), static_cast<std::uint64_t>(std::max(first, last))};
}

bool storedVoxelsInside(std::uint64_t brick, std::int64_t lo, std::int64_t hi, std::uint64_t n) {
    const auto start = std::max<std::int64_t>(0, static_cast<std::int64_t>(brick * kBrickSize) - 1);
    const auto end = std::min<std::int64_t>(static_cast<std::int64_t>(n) - 1, static_cast<std::int64_t>(brick * kBrickSize + kBrickSize));
    return start >= lo && end <= hi;
}

/// Fills @p bricked (type T) from @p grid over @p box, visiting only the tree's leaves and its tiles
/// whose value is not the background; every voxel gets the value copyToDense would give it, so the
/// bricks equal readVdb's dense volume voxel for voxel.
template <class GridT, class T>
void brickTree(const GridT& grid, const openvdb::CoordBBox& box, BrickedVolume& bricked, const ProgressCallback& progress) {
    using TreeT = typename GridT::TreeType;
    using LeafT = typename TreeT::LeafNodeType;
    using ValueT = typename GridT::ValueType;
    const TreeT& tree = grid.tree();
    const Dims3& dims = bricked.dims();
    const Dims3& bricks = bricked.brickGrid();
    const ValueT background = tree.background();
    const auto asBytes = [](const T& v) { return std::as_bytes(std::span<const T, 1>(&v, 1)); };

    // One byte per brick, a quarter of the page table already allowed.
    std::vector<BrickSource> source(bricked.pageTable().size(), BrickSource::Background);
    const openvdb::Coord origin = box.min();
    const auto relative = [&](const openvdb::CoordBBox& node, int a, std::int64_t& lo, std::int64_t& hi) {
        lo = std::max<std::int64_t>(node.min()[a], box.min()[a]) - origin[a];
        hi = std::min<std::int64_t>(node.max()[a], box.max()[a]) - origin[a];
        return lo <= hi;
    };
    const auto mark = [&](const openvdb::CoordBBox& node, const ValueT* tileValue) {
        std::array<std::int64_t, 3> lo{}, hi{};
        for (int a = 0; a < 3; ++a) {
            if (!relative(node, a, lo[static_cast<std::size_t>(a)], hi[static_cast<std::size_t>(a)])) return;
        }
        std::array<AxisBricks, 3> range{};
        for (std::size_t a = 0; a < 3; ++a) range[a] = bricksMeeting(lo[a], hi[a], bricks[a]);
        const T tile = tileValue ? static_cast<T>(*tileValue) : T{};
        for (std::uint64_t bz = range[2].first; bz <= range[2].last; ++bz) {
            const bool insideZ = tileValue && storedVoxelsInside(bz, lo[2], hi[2], dims[2]);
            for (std::uint64_t by = range[1].first; by <= range[1].last; ++by) {
                const bool insideYZ = insideZ && storedVoxelsInside(by, lo[1], hi[1], dims[1]);
                for (std::uint64_t bx = range[0].first; bx <= range[0].last; ++bx) {
                    BrickSource& s = source[bricked.brickIndex(bx, by, bz)];
                    if (insideYZ && storedVoxelsInside(bx, lo[0], hi[0], dims[0])) {
                        // Nothing else reaches voxels inside a tile: the brick is the tile's value.
                        s = BrickSource::Tile;
                        bricked.setUniformBrick(bx, by, bz, asBytes(tile));
                    } else {
                        s = BrickSource::Nodes;
                    }
                }
            }
        }
    };
    for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) mark(leaf->getNodeBoundingBox(), nullptr);
    // Tiles at every level above the leaves (the leaves' voxels are not visited one by one).
    auto tile = tree.cbeginValueAll();
    tile.setMaxDepth(TreeT::ValueAllCIter::LEAF_DEPTH - 1);
    for (; tile; ++tile) {
        if (openvdb::math::isExactlyEqual(*tile, background)) continue;  // background: as if absent
        openvdb::CoordBBox node;
        tile.getBoundingBox(node);
        const ValueT value = *tile;
        mark(node, &value);
    }

    std::uint64_t toGather = 0;
    for (const BrickSource s : source) toGather += s == BrickSource::Nodes ? 1 : 0;
    const T backgroundValue = static_cast<T>(background);
    std::vector<T> block(kStoredBrickVoxels);
    typename GridT::ConstAccessor accessor = grid.getConstAccessor();
    std::uint64_t gathered = 0;
    for (std::uint64_t bz = 0; bz < bricks[2]; ++bz) {
        for (std::uint64_t by = 0; by < bricks[1]; ++by) {
            for (std::uint64_t bx = 0; bx < bricks[0]; ++bx) {
                switch (source[bricked.brickIndex(bx, by, bz)]) {
                    case BrickSource::Tile: continue;
                    case BrickSource::Background: bricked.setUniformBrick(bx, by, bz, asBytes(backgroundValue)); continue;
                    case BrickSource::Nodes: break;
                }
                // The stored voxels' grid coordinates on each axis, clamped to the box (the edge repeats).
                std::array<std::array<int, kStoredBrickSize>, 3> at{};
                const std::array<std::uint64_t, 3> b{bx, by, bz};
                for (std::size_t a = 0; a < 3; ++a) {
                    for (std::size_t i = 0; i < kStoredBrickSize; ++i) {
                        const std::int64_t v = static_cast<std::int64_t>(b[a] * kBrickSize + i) - static_cast<std::int64_t>(kBrickBorder);
                        at[a][i] = static_cast<int>(origin[static_cast<int>(a)] + std::clamp<std::int64_t>(v, 0, static_cast<std::int64_t>(dims[a]) - 1));
                    }
                }
                std::size_t n = 0;
                for (std::size_t k = 0; k < kStoredBrickSize; ++k) {
                    for (std::size_t j = 0; j < kStoredBrickSize; ++j) {
                        // Along the row, one leaf (or one tile value) per run of voxels in the same 8^3 node.
                        std::size_t i = 0;
                        while (i < kStoredBrickSize) {
                            const openvdb::Coord first(at[0][i], at[1][j], at[2][k]);
                            const int leafX = first[0] & ~static_cast<int>(LeafT::DIM - 1);
                            std::size_t end = i + 1;
                            while (end < kStoredBrickSize && (at[0][end] & ~static_cast<int>(LeafT::DIM - 1)) == leafX) ++end;
                            if (const LeafT* leaf = accessor.probeConstLeaf(first)) {
                                if constexpr (std::is_same_v<ValueT, bool>) {
                                    // A bool leaf is a bit mask: no value array to index.
                                    for (; i < end; ++i) {
                                        const openvdb::Coord c(at[0][i], at[1][j], at[2][k]);
                                        block[n++] = static_cast<T>(leaf->getValue(LeafT::coordToOffset(c)));
                                    }
                                } else {
                                    // LeafNode's offset is x * 64 + y * 8 + z (x slowest); the array once, not per voxel.
                                    const ValueT* values = leaf->buffer().data();
                                    const openvdb::Index yz = LeafT::coordToOffset(openvdb::Coord(0, at[1][j], at[2][k]));
                                    for (; i < end; ++i) {
                                        block[n++] = static_cast<T>(values[yz + (static_cast<openvdb::Index>(at[0][i] & (LeafT::DIM - 1)) << (2 * LeafT::LOG2DIM))]);
                                    }
                                }
                            } else {
                                const T value = static_cast<T>(accessor.getValue(first));
                                for (; i < end; ++i) block[n++] = value;
                            }
                        }
                    }
                }
                bricked.setBrick(bx, by, bz, std::as_bytes(std::span<const T>(block)));
                if (++gathered % 256 == 0) reportProgress(progress, static_cast<double>(gathered) / static_cast<double>(toGather), "reading bricks");
            }
        }
    }
}

}  // namespace

std::shared_ptr<BrickedVolume> readVdbBricked(const fs::path& file, const VdbReadOptions& options) {
    initialiseOpenVdb();
    requireRegularFile(file);
    reportProgress(options.progress, 0.0, "reading bricks");
    return guardOpenVdb(file, "cannot read OpenVDB file", [&] {
        openvdb::io::File vdb(file.string());
        vdb.open(false);
        const auto metadata = vdb.readAllGridMetadata();
        const SelectedGrids selected = selectGrids(file, *metadata, options);
        if (selected.gridNames.size() != 1) {
            throw FileError(file, "time series " + quoteForMessage(selected.name) + " has " + std::to_string(selected.gridNames.size()) +
                                      " steps; bricks are read one time step at a time");
        }
        const std::string& gridName = selected.gridNames.front();
        const openvdb::GridBase::Ptr grid = vdb.readGrid(gridName);
        vdb.close();
        const auto type = scalarTypeFor(*grid);
        if (!type) throw FileError(file, "grid " + quoteForMessage(gridName) + " has unsupported value type " + grid->valueType());
        const openvdb::CoordBBox box = volumeBox(file, *grid);
        const openvdb::Coord extent = box.dim();
        const Dims3 d{static_cast<std::uint64_t>(extent[0]), static_cast<std::uint64_t>(extent[1]), static_cast<std::uint64_t>(extent[2])};
        std::shared_ptr<BrickedVolume> bricked;
        const auto limited = [&](auto&& body) {
            try {
                body();
            } catch (const LimitError& e) {
                // e.what() names the bricked volume of the active box and what it needed.
                throw FileError(file, "grid " + quoteForMessage(gridName) + ": bricks of the active bounding box: " + e.what());
            }
        };
        limited([&] { bricked = std::make_shared<BrickedVolume>(d, *type); });
        applyTransform(file, *grid, box, *bricked);
        bricked->setName(selected.name);
        if (auto unit = meta<std::string>(*grid, kMetaUnit)) bricked->setUnit(*unit);
        const bool ok = visitScalarType(*type, [&]<class T>(T) {
            const auto fill = [&]<class GridT>(const GridT*) {
                if (!grid->isType<GridT>()) return false;
                limited([&] { brickTree<GridT, T>(static_cast<const GridT&>(*grid), box, *bricked, options.progress); });
                return true;
            };
            return fill(static_cast<const openvdb::FloatGrid*>(nullptr)) || fill(static_cast<const openvdb::DoubleGrid*>(nullptr)) ||
                   fill(static_cast<const openvdb::Int32Grid*>(nullptr)) || fill(static_cast<const openvdb::Int64Grid*>(nullptr)) ||
                   fill(static_cast<const openvdb::BoolGrid*>(nullptr));
        });
        if (!ok) throw FileError(file, "grid " + quoteForMessage(gridName) + " has unsupported value type " + grid->valueType());
        reportProgress(options.progress, 1.0, "reading bricks");
        return bricked;
    });
}

void writeVdb(const fs::path& file, std::span<const Volume* const> volumes, const std::string& sourceFile,
              const ProgressCallback& progress) {
    initialiseOpenVdb();
    std::set<std::string> names;
    for (const Volume* v : volumes) {
        if (v->name().empty()) throw FileError(file, "every volume written to a .vdb needs a name");
        if (!names.insert(v->name()).second) throw FileError(file, "two volumes are named " + quoteForMessage(v->name()));
        for (std::uint64_t d : v->dims()) {
            if (d > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
                throw FileError(file, "volume " + quoteForMessage(v->name()) + " is too large for OpenVDB's 32-bit index space");
            }
        }
    }
    openvdb::GridPtrVec grids;
    std::size_t done = 0, total = 0;
    for (const Volume* v : volumes) total += v->timeStepCount();
    for (const Volume* v : volumes) {
        const ValueRange range = v->valueRange();
        for (std::size_t step = 0; step < v->timeStepCount(); ++step) {
            withGridTypeFor(v->scalarType(), [&](auto grid) {
                fillGrid(grid, *v, step);
                grid->setTransform(openvdb::math::Transform::createLinearTransform(toVdb(v->indexToLocal())));
                grid->setName(v->timeStepCount() == 1 ? v->name() : stepGridName(v->name(), step));
                grid->setGridClass(openvdb::GRID_FOG_VOLUME);
                grid->insertMeta(kMetaFormat, openvdb::Int32Metadata(1));
                grid->insertMeta(kMetaScalarType, openvdb::StringMetadata(std::string(scalarTypeName(v->scalarType()))));
                grid->insertMeta(kMetaIndexMin, openvdb::Vec3IMetadata(openvdb::Vec3i(0, 0, 0)));
                grid->insertMeta(kMetaDims, openvdb::Vec3IMetadata(openvdb::Vec3i(static_cast<int>(v->dims()[0]),
                                                                                  static_cast<int>(v->dims()[1]),
                                                                                  static_cast<int>(v->dims()[2]))));
                grid->insertMeta(kMetaLocalToBuilding, openvdb::Mat4DMetadata(toVdb(v->localToBuilding())));
                const glm::dvec3 s = v->spacing(), o = v->origin();
                grid->insertMeta(kMetaSpacing, openvdb::Vec3DMetadata(openvdb::Vec3d(s.x, s.y, s.z)));
                grid->insertMeta(kMetaOrigin, openvdb::Vec3DMetadata(openvdb::Vec3d(o.x, o.y, o.z)));
                grid->insertMeta(kMetaDirection, openvdb::Mat4DMetadata(toVdb(glm::dmat4(v->direction()))));
                if (!v->unit().empty()) grid->insertMeta(kMetaUnit, openvdb::StringMetadata(v->unit()));
                if (range.valid()) grid->insertMeta(kMetaValueRange, openvdb::Vec2DMetadata(openvdb::Vec2d(range.min, range.max)));
                if (!sourceFile.empty()) grid->insertMeta(kMetaSourceFile, openvdb::StringMetadata(sourceFile));
                if (v->timeStepCount() > 1) {
                    grid->insertMeta(kMetaTimeStep, openvdb::Int32Metadata(static_cast<int>(step)));
                    if (!v->times().empty()) grid->insertMeta(kMetaTime, openvdb::DoubleMetadata(v->times()[step]));
                }
                grids.push_back(grid);
            });
            reportProgress(progress, 0.8 * static_cast<double>(++done) / static_cast<double>(total), "building grids");
        }
    }
    writePathAtomically(file, [&](const fs::path& temporary) {
        try {
            openvdb::io::File out(temporary.string());
            out.setCompression(openvdb::io::COMPRESS_ACTIVE_MASK |
                               (openvdb::io::Archive::hasBloscCompression() ? openvdb::io::COMPRESS_BLOSC
                                                                             : openvdb::io::COMPRESS_ZIP));
            out.write(grids);
            out.close();
        } catch (const openvdb::Exception& e) {
            throw FileError(file, std::string("cannot write OpenVDB file: ") + e.what());
        }
    });
    reportProgress(progress, 1.0, "writing");
}

}  // namespace bauvox::importers

namespace bauvox::importers {

namespace {

class VdbImporter final : public VolumeImporter {
public:
    std::string_view format() const noexcept override { return "vdb"; }
    std::string_view displayName() const noexcept override { return "OpenVDB"; }
    std::span<const std::string_view> extensions() const noexcept override { return kExtensions; }
    std::string_view selector() const noexcept override { return "grid"; }
    std::string_view library() const noexcept override { return "the OpenVDB library"; }
    bool sniff(std::string_view head) const noexcept override {
        // OpenVDB files start with the 64-bit little-endian magic number 0x56444220 ("VDB ").
        static constexpr std::string_view kMagic("\x20\x42\x44\x56\0\0\0\0", 8);
        return head.starts_with(kMagic);
    }
    std::string_view signatureDescription() const noexcept override { return "has no OpenVDB magic number"; }
    std::shared_ptr<Volume> read(const fs::path& file, const VolumeReadOptions& options) const override {
        return readVdb(file, VdbReadOptions{.grid = options.grid, .timeStep = options.timeStep, .progress = options.progress});
    }
    VolumeFileContents contents(const fs::path& file) const override {
        VolumeFileContents c;
        c.grids = listVdbGrids(file);
        return c;
    }

private:
    static constexpr std::array<std::string_view, 1> kExtensions{".vdb"};
};

}  // namespace

const VolumeImporter& detail::vdbImporter() {
    static const VdbImporter importer;
    return importer;
}

}  // namespace bauvox::importers
