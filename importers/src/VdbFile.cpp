#include "bauvox/importers/VdbFile.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <set>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include "bauvox/core/Error.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

// Metadata keys of bauvox's own grids (documented in docs/formats.md).
constexpr const char* kMetaFormat = "bauvox_format";
constexpr const char* kMetaScalarType = "bauvox_scalar_type";
constexpr const char* kMetaIndexMin = "bauvox_index_min";
constexpr const char* kMetaDims = "bauvox_dims";
constexpr const char* kMetaLocalToBuilding = "local_to_building";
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
        default: return f(openvdb::Int32Grid::create(0));
    }
}

template <class GridPtr> void fillGrid(GridPtr& grid, const Volume& volume, std::size_t step) {
    using GridT = typename GridPtr::element_type;
    using ValueT = typename GridT::ValueType;
    const Dims3& d = volume.dims();
    const openvdb::CoordBBox box(openvdb::Coord(0, 0, 0),
                                 openvdb::Coord(static_cast<int>(d[0] - 1), static_cast<int>(d[1] - 1),
                                                static_cast<int>(d[2] - 1)));
    // Convert to the grid's value type in x-fastest order (bauvox's layout is OpenVDB's LayoutXYZ).
    std::vector<ValueT> values(static_cast<std::size_t>(volume.voxelCount()));
    visitScalarType(volume.scalarType(), [&]<class T>(T) {
        const auto src = volume.values<T>(step);
        for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<ValueT>(src[i]);
    });
    openvdb::tools::Dense<ValueT, openvdb::tools::LayoutXYZ> dense(box, values.data());
    // Tolerance 0: only voxels equal to the background (0) become inactive; they read back as 0.
    openvdb::tools::copyFromDense(dense, *grid, ValueT(0));
    if constexpr (std::is_floating_point_v<ValueT>) {
        // copyFromDense's approximate comparison counts NaN ("no data") as background; store it explicitly.
        auto accessor = grid->getAccessor();
        for (std::size_t i = 0; i < values.size(); ++i) {
            if (std::isnan(values[i])) {
                const auto x = static_cast<int>(i % d[0]), y = static_cast<int>((i / d[0]) % d[1]),
                           z = static_cast<int>(i / (d[0] * d[1]));
                accessor.setValueOn(openvdb::Coord(x, y, z), values[i]);
            }
        }
    }
}

template <class GridT, class T>
void copyGridToVolume(const GridT& grid, const openvdb::CoordBBox& box, Volume& volume, std::size_t step) {
    using ValueT = typename GridT::ValueType;
    const auto out = volume.mutableValues<T>(step);
    if constexpr (std::is_same_v<ValueT, T>) {
        openvdb::tools::Dense<ValueT, openvdb::tools::LayoutXYZ> dense(box, out.data());
        openvdb::tools::copyToDense(grid, dense);
    } else {
        openvdb::tools::Dense<ValueT, openvdb::tools::LayoutXYZ> dense(box);
        openvdb::tools::copyToDense(grid, dense);
        const ValueT* src = dense.data();
        for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<T>(src[i]);
    }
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
                  std::size_t step) {
    const bool ok = visitScalarType(volume.scalarType(), [&]<class T>(T) {
        if (grid.isType<openvdb::FloatGrid>()) copyGridToVolume<openvdb::FloatGrid, T>(static_cast<const openvdb::FloatGrid&>(grid), box, volume, step);
        else if (grid.isType<openvdb::DoubleGrid>()) copyGridToVolume<openvdb::DoubleGrid, T>(static_cast<const openvdb::DoubleGrid&>(grid), box, volume, step);
        else if (grid.isType<openvdb::Int32Grid>()) copyGridToVolume<openvdb::Int32Grid, T>(static_cast<const openvdb::Int32Grid&>(grid), box, volume, step);
        else if (grid.isType<openvdb::Int64Grid>()) copyGridToVolume<openvdb::Int64Grid, T>(static_cast<const openvdb::Int64Grid&>(grid), box, volume, step);
        else if (grid.isType<openvdb::BoolGrid>()) copyGridToVolume<openvdb::BoolGrid, T>(static_cast<const openvdb::BoolGrid&>(grid), box, volume, step);
        else return false;
        return true;
    });
    if (!ok) throw FileError(file, "grid \"" + grid.getName() + "\" has unsupported value type " + grid.valueType());
}

}  // namespace

std::vector<VdbGridInfo> listVdbGrids(const fs::path& file) {
    initialiseOpenVdb();
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw FileError(file, "no such file");
    std::vector<VdbGridInfo> out;
    try {
        openvdb::io::File vdb(file.string());
        vdb.open(false);
        const auto grids = vdb.readAllGridMetadata();
        vdb.close();
        for (const auto& grid : *grids) {
            VdbGridInfo info;
            info.name = grid->getName();
            info.valueType = grid->valueType();
            if (auto count = meta<openvdb::Int64>(*grid, openvdb::GridBase::META_FILE_VOXEL_COUNT)) {
                info.activeVoxelCount = static_cast<std::uint64_t>(*count);
            }
            const auto lo = meta<openvdb::Vec3i>(*grid, openvdb::GridBase::META_FILE_BBOX_MIN);
            const auto hi = meta<openvdb::Vec3i>(*grid, openvdb::GridBase::META_FILE_BBOX_MAX);
            if (lo && hi) info.indexBox = {(*lo)[0], (*lo)[1], (*lo)[2], (*hi)[0], (*hi)[1], (*hi)[2]};
            const openvdb::Vec3d vs = grid->voxelSize();
            info.voxelSize = {vs[0], vs[1], vs[2]};
            if (auto step = meta<openvdb::Int32>(*grid, kMetaTimeStep)) info.timeStep = *step;
            out.push_back(std::move(info));
        }
    } catch (const openvdb::Exception& e) {
        throw FileError(file, std::string("cannot read OpenVDB file: ") + e.what());
    }
    return out;
}

std::shared_ptr<Volume> readVdb(const fs::path& file, const std::string& gridName, const ProgressCallback& progress) {
    initialiseOpenVdb();
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw FileError(file, "no such file");
    reportProgress(progress, 0.0, "reading grids");
    try {
        openvdb::io::File vdb(file.string());
        vdb.open(false);
        const auto metadata = vdb.readAllGridMetadata();
        if (metadata->empty()) throw FileError(file, "contains no grids");

        // Which grids form the volume: the grid named `name`, or the steps `<name>.tNNNN` of a time
        // series. Without a name: the first grid, or the whole series the first grid belongs to.
        std::string name = gridName;
        if (name.empty()) {
            const auto& first = *(*metadata)[0];
            const auto step = meta<openvdb::Int32>(first, kMetaTimeStep);
            name = first.getName();
            if (step && *step >= 0) {
                const std::string suffix = stepGridName("", static_cast<std::size_t>(*step));
                if (name.size() > suffix.size() && name.ends_with(suffix)) name.resize(name.size() - suffix.size());
            }
        }
        std::vector<std::string> gridNames;
        std::map<int, std::string> steps;
        for (const auto& g : *metadata) {
            if (g->getName() == name) gridNames = {name};
            const auto step = meta<openvdb::Int32>(*g, kMetaTimeStep);
            if (step && *step >= 0 && g->getName() == stepGridName(name, static_cast<std::size_t>(*step))) {
                steps[*step] = g->getName();
            }
        }
        if (gridNames.empty() && !steps.empty()) {
            if (steps.begin()->first != 0 || steps.rbegin()->first != static_cast<int>(steps.size()) - 1) {
                throw FileError(file, "time series \"" + name + "\" has missing steps");
            }
            for (const auto& [step, n] : steps) gridNames.push_back(n);
        }
        if (gridNames.empty()) {
            std::string known;
            for (const auto& g : *metadata) known += (known.empty() ? "" : ", ") + g->getName();
            throw FileError(file, "no grid named \"" + name + "\" (grids: " + known + ")");
        }

        std::shared_ptr<Volume> volume;
        std::vector<double> times;
        openvdb::CoordBBox box;
        for (std::size_t s = 0; s < gridNames.size(); ++s) {
            const openvdb::GridBase::Ptr grid = vdb.readGrid(gridNames[s]);
            if (s == 0) {
                const auto type = scalarTypeFor(*grid);
                if (!type) throw FileError(file, "grid \"" + gridNames[s] + "\" has unsupported value type " + grid->valueType());
                const auto indexMin = meta<openvdb::Vec3i>(*grid, kMetaIndexMin);
                const auto dims = meta<openvdb::Vec3i>(*grid, kMetaDims);
                if (indexMin && dims) {
                    if ((*dims)[0] <= 0 || (*dims)[1] <= 0 || (*dims)[2] <= 0) {
                        throw FileError(file, "grid \"" + gridNames[s] + "\" has invalid bauvox_dims");
                    }
                    box = openvdb::CoordBBox(openvdb::Coord(*indexMin), openvdb::Coord(*indexMin + *dims - openvdb::Vec3i(1)));
                } else {
                    box = grid->evalActiveVoxelBoundingBox();
                }
                if (box.empty()) throw FileError(file, "grid \"" + gridNames[s] + "\" has no active voxels");
                const openvdb::Coord extent = box.dim();
                const Dims3 d{static_cast<std::uint64_t>(extent[0]), static_cast<std::uint64_t>(extent[1]),
                              static_cast<std::uint64_t>(extent[2])};
                try {
                    volume = std::make_shared<Volume>(d, *type, gridNames.size());
                } catch (const LimitError& e) {
                    throw FileError(file, e.what());
                }
                // Index -> local: the grid transform, shifted so that volume index 0 is box.min().
                const auto map = grid->transform().baseMap()->getAffineMap();
                if (!grid->transform().isLinear() || !map) {
                    throw FileError(file, "grid \"" + gridNames[s] + "\" has a non-linear (frustum) transform");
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
                try {
                    volume->setSpacing(spacing);
                    volume->setDirection(direction);
                    volume->setOrigin(glm::dvec3(indexToLocal * glm::dvec4(minIndex, 1.0)));
                    if (auto m = meta<openvdb::Mat4d>(*grid, kMetaLocalToBuilding)) volume->setLocalToBuilding(fromVdb(*m));
                } catch (const FileError&) {
                    throw;
                } catch (const Error& e) {
                    throw FileError(file, "grid \"" + gridNames[s] + "\": " + e.what());
                }
                volume->setName(name);
                if (auto unit = meta<std::string>(*grid, kMetaUnit)) volume->setUnit(*unit);
            }
            if (auto t = meta<double>(*grid, kMetaTime)) times.push_back(*t);
            readGridInto(file, *grid, box, *volume, s);
            reportProgress(progress, static_cast<double>(s + 1) / static_cast<double>(gridNames.size()), "reading grids");
        }
        vdb.close();
        if (times.size() == gridNames.size() && gridNames.size() > 1) volume->setTimes(std::move(times));
        return volume;
    } catch (const openvdb::Exception& e) {
        throw FileError(file, std::string("cannot read OpenVDB file: ") + e.what());
    }
}

void writeVdb(const fs::path& file, std::span<const Volume* const> volumes, const std::string& sourceFile,
              const ProgressCallback& progress) {
    initialiseOpenVdb();
    std::set<std::string> names;
    for (const Volume* v : volumes) {
        if (v->name().empty()) throw FileError(file, "every volume written to a .vdb needs a name");
        if (!names.insert(v->name()).second) throw FileError(file, "two volumes are named \"" + v->name() + "\"");
        for (std::uint64_t d : v->dims()) {
            if (d > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
                throw FileError(file, "volume \"" + v->name() + "\" is too large for OpenVDB's 32-bit index space");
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
    fs::path temporary = file;
    temporary += ".part";
    try {
        openvdb::io::File out(temporary.string());
        out.setCompression(openvdb::io::COMPRESS_ACTIVE_MASK |
                           (openvdb::io::Archive::hasBloscCompression() ? openvdb::io::COMPRESS_BLOSC
                                                                         : openvdb::io::COMPRESS_ZIP));
        out.write(grids);
        out.close();
    } catch (const openvdb::Exception& e) {
        fs::remove(temporary);
        throw FileError(file, std::string("cannot write OpenVDB file: ") + e.what());
    }
    std::error_code ec;
    fs::rename(temporary, file, ec);
    if (ec) {
        fs::remove(temporary);
        throw FileError(file, "cannot move the written file into place: " + ec.message());
    }
    reportProgress(progress, 1.0, "writing");
}

}  // namespace bauvox::importers
