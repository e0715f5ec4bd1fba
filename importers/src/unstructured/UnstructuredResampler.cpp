#include "bauvox/importers/UnstructuredResampler.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "CellGeometry.hpp"
#include "io/FormatText.hpp"

namespace bauvox::importers {

std::string_view cellInterpolationName(CellInterpolation interpolation) noexcept {
    switch (interpolation) {
    case CellInterpolation::Cell: return "cell";
    case CellInterpolation::Point: return "point";
    }
    return "cell";
}

std::optional<CellInterpolation> cellInterpolationFromName(std::string_view name) noexcept {
    if (name == "cell") return CellInterpolation::Cell;
    if (name == "point") return CellInterpolation::Point;
    return std::nullopt;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The widest automatic spacing, in median cell sizes: graded CFD meshes (fine cells at walls, a
/// coarse far field) stay well under it; wider means bounds far beyond the cells.
constexpr double kMaxAutoSpacingInCells = 256.0;

/// `name` or `name[k]`.
struct FieldChoice {
    const UnstructuredField* field = nullptr;
    int component = -1;
    std::string label;
};

FieldChoice chooseField(const UnstructuredMesh& mesh, std::string_view text, std::optional<CellInterpolation> interpolation) {
    if (mesh.fields.empty()) throw Error("the mesh has no fields");
    FieldChoice choice;
    std::string name(text);
    if (!text.empty() && text.back() == ']') {
        const std::size_t open = text.rfind('[');
        if (open == std::string_view::npos || open + 2 > text.size() - 1) throw Error("field \"" + name + "\": expected name or name[k]");
        int k = 0;
        for (std::size_t i = open + 1; i + 1 < text.size(); ++i) {
            const char c = text[i];
            if (c < '0' || c > '9' || k > 1000) throw Error("field \"" + name + "\": the component must be a small number");
            k = 10 * k + (c - '0');
        }
        choice.component = k;
        name = std::string(text.substr(0, open));
    }
    if (name.empty()) {
        choice.field = &mesh.fields.front();
    } else {
        // A name held by a cell and a point field: the one the interpolation reads directly.
        const FieldLocation preferred = interpolation == CellInterpolation::Point ? FieldLocation::Point : FieldLocation::Cell;
        for (const UnstructuredField& f : mesh.fields) {
            if (f.name != name) continue;
            if (!choice.field || f.location == preferred) choice.field = &f;
        }
        if (!choice.field) {
            std::string list;
            for (const UnstructuredField& f : mesh.fields) list += (list.empty() ? "" : ", ") + f.name;
            throw Error("no field \"" + name + "\" (fields: " + list + ")");
        }
    }
    if (choice.component >= choice.field->components) {
        throw Error("field \"" + choice.field->name + "\" has " + std::to_string(choice.field->components) + " components; there is no component " +
                    std::to_string(choice.component));
    }
    choice.label = choice.component >= 0 ? choice.field->name + "[" + std::to_string(choice.component) + "]" : choice.field->name;
    return choice;
}

/// One value per tuple (a component, or the magnitude of a vector) of one step.
std::vector<double> reduceStep(const FieldChoice& choice, std::size_t step, std::uint64_t tuples) {
    const UnstructuredField& f = *choice.field;
    const std::vector<float>& values = f.steps[step];
    if (values.empty()) throw Error("field \"" + f.name + "\" has no values at time step " + std::to_string(step));
    checkAllocation(checkedMultiply(tuples, sizeof(double), "field values"), "field \"" + f.name + "\" values");
    std::vector<double> out(static_cast<std::size_t>(tuples));
    const std::size_t n = static_cast<std::size_t>(f.components);
    for (std::size_t t = 0; t < out.size(); ++t) {
        const float* v = values.data() + t * n;
        if (choice.component >= 0) {
            out[t] = v[choice.component];
        } else if (n == 1) {
            out[t] = v[0];
        } else {
            double sum = 0.0;
            for (std::size_t c = 0; c < n; ++c) sum += static_cast<double>(v[c]) * v[c];
            out[t] = std::sqrt(sum);
        }
    }
    return out;
}

/// The values the chosen interpolation needs, per step: per cell (Cell) or per point (Point).
std::vector<std::vector<double>> prepareValues(const UnstructuredMesh& mesh, const FieldChoice& choice, std::span<const std::size_t> steps,
                                               CellInterpolation interpolation) {
    const bool pointField = choice.field->location == FieldLocation::Point;
    const std::uint64_t tuples = pointField ? mesh.points.size() : mesh.cellCount();
    const std::uint64_t cells = mesh.cellCount();
    std::vector<std::vector<double>> out;
    std::vector<std::uint32_t> usage;
    if (!pointField && interpolation == CellInterpolation::Point) {
        usage.assign(mesh.points.size(), 0);
        for (const std::uint64_t id : mesh.cellPoints) ++usage[id];
    }
    for (const std::size_t step : steps) {
        std::vector<double> values = reduceStep(choice, step, tuples);
        if (pointField && interpolation == CellInterpolation::Cell) {
            std::vector<double> perCell(static_cast<std::size_t>(cells), 0.0);
            for (std::uint64_t c = 0; c < cells; ++c) {
                double sum = 0.0;
                for (std::uint64_t i = mesh.cellOffsets[c]; i < mesh.cellOffsets[c + 1]; ++i) sum += values[mesh.cellPoints[i]];
                perCell[c] = sum / static_cast<double>(mesh.cellOffsets[c + 1] - mesh.cellOffsets[c]);
            }
            values = std::move(perCell);
        } else if (!pointField && interpolation == CellInterpolation::Point) {
            std::vector<double> perPoint(mesh.points.size(), 0.0);
            for (std::uint64_t c = 0; c < cells; ++c) {
                for (std::uint64_t i = mesh.cellOffsets[c]; i < mesh.cellOffsets[c + 1]; ++i) perPoint[mesh.cellPoints[i]] += values[c];
            }
            for (std::size_t p = 0; p < perPoint.size(); ++p) perPoint[p] = usage[p] ? perPoint[p] / usage[p] : kNaN;
            values = std::move(perPoint);
        }
        out.push_back(std::move(values));
    }
    return out;
}

std::vector<std::size_t> selectedSteps(const UnstructuredMesh& mesh, const UnstructuredResampleOptions& options) {
    std::vector<std::size_t> steps;
    if (options.timeStep) {
        if (*options.timeStep >= mesh.times.size()) {
            throw Error("time step " + std::to_string(*options.timeStep) + " does not exist (the mesh has " + std::to_string(mesh.times.size()) + ")");
        }
        steps.push_back(*options.timeStep);
    } else {
        for (std::size_t s = 0; s < mesh.times.size(); ++s) steps.push_back(s);
    }
    return steps;
}

void requireValid(const UnstructuredMesh& mesh) {
    if (mesh.cellCount() == 0) throw Error("the mesh has no cells");
    if (const auto problem = mesh.validate()) throw Error("invalid mesh: " + *problem);
}

/// Everything both entry points share: the validated mesh, the chosen field, the steps and their
/// prepared values, and the cells' geometry.
struct Prepared {
    FieldChoice choice;
    CellInterpolation interpolation;
    std::vector<std::size_t> steps;
    std::vector<std::vector<double>> values;
    detail::CellGeometry geometry;
};

Prepared prepare(const UnstructuredMesh& mesh, const UnstructuredResampleOptions& options) {
    requireValid(mesh);
    const FieldChoice choice = chooseField(mesh, options.field, options.interpolation);
    const CellInterpolation interpolation = options.interpolation.value_or(
        choice.field->location == FieldLocation::Point ? CellInterpolation::Point : CellInterpolation::Cell);
    Prepared p{choice, interpolation, selectedSteps(mesh, options), {}, detail::CellGeometry(mesh)};
    p.values = prepareValues(mesh, p.choice, p.steps, interpolation);
    return p;
}

/// The value of step @p s at a located sample.
double evaluate(const Prepared& p, std::size_t s, std::uint64_t cell, const detail::PointWeights& weights) {
    const std::vector<double>& v = p.values[s];
    if (p.interpolation == CellInterpolation::Cell) return v[cell];
    double sum = 0.0;
    for (std::size_t i = 0; i < weights.count; ++i) sum += weights.weight[i] * v[weights.point[i]];
    return sum;
}

}  // namespace

double medianCellSize(const UnstructuredMesh& mesh) {
    const std::uint64_t cells = mesh.cellCount();
    if (cells == 0) return 0.0;
    const std::uint64_t stride = std::max<std::uint64_t>(1, cells / 100000);
    std::vector<double> sizes;
    for (std::uint64_t c = 0; c < cells; c += stride) {
        Box3 box;
        for (std::uint64_t i = mesh.cellOffsets[c]; i < mesh.cellOffsets[c + 1]; ++i) box.extend(mesh.points[mesh.cellPoints[i]]);
        const glm::dvec3 e = box.size();
        sizes.push_back(std::max({e.x, e.y, e.z}));
    }
    auto mid = sizes.begin() + static_cast<std::ptrdiff_t>(sizes.size() / 2);
    std::nth_element(sizes.begin(), mid, sizes.end());
    return *mid;
}

UnstructuredResampleResult resampleUnstructured(const UnstructuredMesh& mesh, const UnstructuredResampleOptions& options) {
    reportProgress(options.progress, 0.0, "resampling");
    const Prepared prep = prepare(mesh, options);
    const Box3 box = options.box.value_or(mesh.bounds());
    if (box.empty()) throw Error("the resampling box is empty");
    if (options.box && !box.intersects(mesh.bounds())) {
        // A room in building coordinates over a simulation in its own: a grid of nothing but NaN.
        throw Error("the resampling box " + boxForMessage(box) + " does not overlap the mesh (" + boxForMessage(mesh.bounds()) +
                    "): are both in the same coordinates?");
    }
    const glm::dvec3 extent = box.size();
    const double longest = std::max({extent.x, extent.y, extent.z});
    double h = options.spacing;
    if (h < 0.0 || !std::isfinite(h)) throw Error("the spacing must be positive");
    if (h == 0.0) {
        if (options.samplesAlongLongestAxis == 1) throw Error("at least 2 samples are needed along the longest axis");
        if (options.samplesAlongLongestAxis >= 2) {
            h = longest / static_cast<double>(options.samplesAlongLongestAxis - 1);
        } else {
            const double median = medianCellSize(mesh);
            h = 0.5 * median;
            // Widen until the grid fits the automatic cap (each step shrinks it by about 2^3/1.26^3 = 2).
            auto voxels = [&](double s) {
                double n = 1.0;
                for (int a = 0; a < 3; ++a) n *= std::floor(extent[a] / s + 1e-9) + 1.0;
                return n;
            };
            while (h > 0.0 && voxels(h) > static_cast<double>(options.maxAutoVoxels)) h *= 1.26;
            // Graded CFD meshes widen a few times; a spacing of many median cells means bounds far
            // beyond the cells (an outlying or damaged point): such a grid would lose the cells and
            // spend its time testing millions of samples against a few huge slivers.
            if (h > kMaxAutoSpacingInCells * median && !options.box) {
                throw Error(formatText("the mesh's bounds %s are %.3g median cell sizes (%.6g) across: a grid under the automatic "
                                   "limit of %llu samples would need a spacing of %.6g, %.0f median cells, and miss the cells "
                                   "(a point far from the others?); give the spacing and the box to sample",
                                   boxForMessage(box).c_str(), longest / median, median,
                                   static_cast<unsigned long long>(options.maxAutoVoxels), h, h / median));
            }
        }
        if (!(h > 0.0)) throw Error("cannot choose a spacing: the cells have no extent (give one)");
    }
    Dims3 dims{};
    for (int a = 0; a < 3; ++a) {
        const double n = std::floor(extent[a] / h + 1e-9) + 1.0;
        if (!(n < 9.0e18)) throw LimitError("resampling grid: " + std::to_string(n) + " samples along an axis");
        dims[static_cast<std::size_t>(a)] = static_cast<std::uint64_t>(n);
    }
    checkAllocation(checkedByteCount(dims, ScalarType::Float32, prep.steps.size()), "resampled volume " + std::to_string(dims[0]) + " x " +
                                                                                        std::to_string(dims[1]) + " x " + std::to_string(dims[2]) +
                                                                                        " of float32");
    auto volume = std::make_shared<Volume>(dims, ScalarType::Float32, prep.steps.size());
    for (std::size_t s = 0; s < prep.steps.size(); ++s) std::ranges::fill(volume->mutableValues<float>(s), std::numeric_limits<float>::quiet_NaN());

    // Bucket the cells by the slab of slices (across the grid's longest axis, so flat grids still
    // split) their boxes meet, in id order: a slab's samples are written by one thread only, and
    // the first (lowest-id) cell containing a sample wins.
    unsigned threadCount = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
    const std::size_t slabAxis = dims[0] >= dims[1] && dims[0] >= dims[2] ? 0 : dims[1] >= dims[2] ? 1 : 2;
    const std::uint64_t slabCount = std::min<std::uint64_t>(dims[slabAxis], std::uint64_t{8} * threadCount + 8);
    const std::uint64_t slabDepth = (dims[slabAxis] + slabCount - 1) / slabCount;
    const glm::dvec3 origin = box.min;
    auto indexRange = [&](double lo, double hi, std::size_t axis) {
        const double a = std::ceil((lo - origin[static_cast<int>(axis)]) / h - 1e-9);
        const double b = std::floor((hi - origin[static_cast<int>(axis)]) / h + 1e-9);
        const double maxIndex = static_cast<double>(dims[axis] - 1);
        return std::pair<std::int64_t, std::int64_t>{static_cast<std::int64_t>(std::max(a, 0.0)), static_cast<std::int64_t>(std::min(b, maxIndex))};
    };
    const std::uint64_t cells = mesh.cellCount();
    std::vector<std::vector<std::uint64_t>> slabs(static_cast<std::size_t>(slabCount));
    std::uint64_t bucketed = 0;
    for (std::uint64_t c = 0; c < cells; ++c) {
        const Box3& b = prep.geometry.bounds(c);
        const int a = static_cast<int>(slabAxis);
        const auto [s0, s1] = indexRange(b.min[a], b.max[a], slabAxis);
        if (s0 > s1) continue;
        for (std::uint64_t s = static_cast<std::uint64_t>(s0) / slabDepth; s <= static_cast<std::uint64_t>(s1) / slabDepth; ++s) {
            slabs[static_cast<std::size_t>(s)].push_back(c);
            if ((++bucketed & 0xFFFFF) == 0) checkAllocation(checkedMultiply(bucketed, sizeof(std::uint64_t), "cell buckets"), "cell buckets");
        }
        if ((c & 0xFFFF) == 0) reportProgress(options.progress, 0.05 * static_cast<double>(c) / static_cast<double>(cells), "resampling");
    }

    std::vector<float*> outputs;
    for (std::size_t s = 0; s < prep.steps.size(); ++s) outputs.push_back(volume->mutableValues<float>(s).data());
    float* firstStep = outputs.front();
    std::atomic<std::uint64_t> nextSlab{0}, slabsDone{0}, filled{0};
    std::atomic<bool> stop{false};
    std::exception_ptr failure;
    std::mutex failureMutex;
    auto work = [&] {
        try {
            detail::PointWeights weights;
            std::uint64_t localFilled = 0;
            while (!stop.load(std::memory_order_relaxed)) {
                const std::uint64_t slab = nextSlab.fetch_add(1);
                if (slab >= slabCount) break;
                const std::int64_t slabLo = static_cast<std::int64_t>(slab * slabDepth);
                const std::int64_t slabHi = static_cast<std::int64_t>(std::min(dims[slabAxis], (slab + 1) * slabDepth)) - 1;
                for (const std::uint64_t c : slabs[static_cast<std::size_t>(slab)]) {
                    if (stop.load(std::memory_order_relaxed)) break;
                    const Box3& b = prep.geometry.bounds(c);
                    std::array<std::pair<std::int64_t, std::int64_t>, 3> range{
                        indexRange(b.min.x, b.max.x, 0), indexRange(b.min.y, b.max.y, 1), indexRange(b.min.z, b.max.z, 2)};
                    range[slabAxis] = {std::max(range[slabAxis].first, slabLo), std::min(range[slabAxis].second, slabHi)};
                    const auto [x0, x1] = range[0];
                    const auto [y0, y1] = range[1];
                    const auto [z0, z1] = range[2];
                    for (std::int64_t k = z0; k <= z1; ++k) {
                        for (std::int64_t j = y0; j <= y1; ++j) {
                            for (std::int64_t i = x0; i <= x1; ++i) {
                                const std::uint64_t index = volume->linearIndex(static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j), static_cast<std::uint64_t>(k));
                                if (!std::isnan(firstStep[index])) continue;
                                const glm::dvec3 p = origin + h * glm::dvec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
                                if (!prep.geometry.locate(c, p, weights)) continue;
                                for (std::size_t s = 0; s < outputs.size(); ++s) {
                                    outputs[s][index] = static_cast<float>(evaluate(prep, s, c, weights));
                                }
                                // A NaN value would be taken for "unset" and overwritten by a later cell: harmless.
                                ++localFilled;
                            }
                        }
                    }
                }
                slabsDone.fetch_add(1);
            }
            filled.fetch_add(localFilled);
        } catch (...) {
            const std::lock_guard lock(failureMutex);
            if (!failure) failure = std::current_exception();
            stop = true;
        }
    };
    threadCount = static_cast<unsigned>(std::min<std::uint64_t>(threadCount, slabCount));
    std::vector<std::thread> workers;
    for (unsigned t = 0; t < threadCount; ++t) workers.emplace_back(work);
    bool cancelled = false;
    auto lastReport = std::chrono::steady_clock::now();
    while (slabsDone.load() < slabCount && !stop.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        if (std::chrono::steady_clock::now() - lastReport < std::chrono::milliseconds(100)) continue;
        lastReport = std::chrono::steady_clock::now();
        if (options.progress && !options.progress(0.05 + 0.95 * static_cast<double>(slabsDone.load()) / static_cast<double>(slabCount), "resampling")) {
            cancelled = true;
            stop = true;
        }
    }
    for (std::thread& t : workers) t.join();
    if (failure) std::rethrow_exception(failure);
    if (cancelled) throw Cancelled();
    if (filled.load() == 0) {
        // A volume of nothing but NaN would draw nothing and look like a rendering fault.
        throw Error(formatText("no sample of the %llu x %llu x %llu grid (spacing %.6g over %s) lies inside a cell: the cells are "
                           "thinner than the spacing or lie between the samples; give a finer spacing",
                           static_cast<unsigned long long>(dims[0]), static_cast<unsigned long long>(dims[1]),
                           static_cast<unsigned long long>(dims[2]), h, boxForMessage(box).c_str()));
    }

    volume->setSpacing(glm::dvec3(h));
    volume->setOrigin(origin);
    volume->setName(prep.choice.label);
    std::vector<double> times;
    for (const std::size_t s : prep.steps) times.push_back(mesh.times[s]);
    volume->setTimes(std::move(times));
    reportProgress(options.progress, 1.0, "resampling");
    return {volume, prep.choice.label, prep.choice.field->location, prep.interpolation, h, filled.load()};
}

UnstructuredResampleResult resampleUnstructuredFile(const std::filesystem::path& file, const UnstructuredMesh& mesh,
                                                    const UnstructuredResampleOptions& options,
                                                    const std::function<std::string(const std::string&)>& describeProblem) {
    try {
        return resampleUnstructured(mesh, options);
    } catch (const LimitError&) {
        throw;
    } catch (const Cancelled&) {
        throw;
    } catch (const FileError&) {
        throw;
    } catch (const Error& e) {
        throw FileError(file, describeProblem ? describeProblem(e.what()) : std::string(e.what()));
    }
}

std::vector<double> sampleUnstructured(const UnstructuredMesh& mesh, std::span<const glm::dvec3> positions, const UnstructuredResampleOptions& options) {
    const Prepared prep = prepare(mesh, options);
    std::vector<double> out;
    detail::PointWeights weights;
    for (const glm::dvec3& p : positions) {
        double value = kNaN;
        for (std::uint64_t c = 0; c < mesh.cellCount(); ++c) {
            if (!prep.geometry.bounds(c).contains(p)) continue;
            if (!prep.geometry.locate(c, p, weights)) continue;
            value = evaluate(prep, 0, c, weights);
            break;
        }
        out.push_back(value);
    }
    return out;
}

}  // namespace bauvox::importers
