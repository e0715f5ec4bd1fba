#include "io/Resample.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bauvox/core/Error.hpp"

namespace bauvox::importers::io {

AxisPlan planAxis(const std::filesystem::path& file, char axis, std::span<const double> coords, int maxUpsampling) {
    AxisPlan plan;
    if (coords.empty()) throw FileError(file, std::string(1, axis) + " coordinates: none given");
    for (const double c : coords) {
        if (!std::isfinite(c)) throw FileError(file, std::string(1, axis) + " coordinates: not finite");
    }
    plan.origin = coords[0];
    if (coords.size() == 1) return plan;
    double smallest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < coords.size(); ++i) {
        const double step = coords[i] - coords[i - 1];
        if (!(step > 0)) {
            throw FileError(file, std::string(1, axis) + " coordinates are not strictly increasing (at index " +
                                      std::to_string(i) + ": " + std::to_string(coords[i - 1]) + " then " +
                                      std::to_string(coords[i]) + ")");
        }
        smallest = std::min(smallest, step);
    }
    const double extent = coords.back() - coords.front();
    const std::uint64_t intervals = coords.size() - 1;
    const double even = extent / static_cast<double>(intervals);
    bool uniform = true;
    for (std::size_t i = 0; i < coords.size() && uniform; ++i) {
        uniform = std::abs(coords[i] - (coords[0] + even * static_cast<double>(i))) <= 1e-4 * even;
    }
    if (uniform) {
        plan.spacing = even;
        plan.count = coords.size();
        return plan;
    }
    const double wanted = std::ceil(extent / smallest - 1e-9);
    const double cap = static_cast<double>(intervals) * std::max(1, maxUpsampling);
    const std::uint64_t n = static_cast<std::uint64_t>(std::clamp(wanted, 1.0, cap));
    plan.spacing = extent / static_cast<double>(n);
    plan.count = n + 1;
    plan.uniform = false;
    return plan;
}

namespace {

/// For each output sample of one axis: the input cell it falls in and the weight of its upper node.
struct AxisWeights {
    std::vector<std::uint64_t> lower;
    std::vector<double> upperWeight;
};

AxisWeights weightsFor(const std::vector<double>& coords, const AxisPlan& plan) {
    AxisWeights w;
    w.lower.resize(plan.count);
    w.upperWeight.resize(plan.count);
    std::size_t cell = 0;
    for (std::uint64_t i = 0; i < plan.count; ++i) {
        if (coords.size() == 1) {
            w.lower[i] = 0;
            w.upperWeight[i] = 0.0;
            continue;
        }
        const double x = i + 1 == plan.count ? coords.back() : plan.origin + plan.spacing * static_cast<double>(i);
        while (cell + 2 < coords.size() && x > coords[cell + 1]) ++cell;
        const double t = (x - coords[cell]) / (coords[cell + 1] - coords[cell]);
        w.lower[i] = cell;
        w.upperWeight[i] = std::clamp(t, 0.0, 1.0);
    }
    return w;
}

}  // namespace

void resampleRectilinear(const std::array<std::vector<double>, 3>& coords, const std::array<AxisPlan, 3>& plans,
                         std::span<const double> values, Volume& out, const ProgressCallback& progress, double from,
                         double to) {
    const std::array<AxisWeights, 3> w{weightsFor(coords[0], plans[0]), weightsFor(coords[1], plans[1]),
                                       weightsFor(coords[2], plans[2])};
    const std::uint64_t nx = coords[0].size(), ny = coords[1].size(), nz = coords[2].size();
    const auto node = [&](std::uint64_t i, std::uint64_t j, std::uint64_t k) { return values[i + nx * (j + ny * k)]; };
    const Dims3& d = out.dims();
    visitScalarType(out.scalarType(), [&]<class T>(T) {
        if constexpr (std::is_floating_point_v<T>) {
            auto dst = out.mutableValues<T>();
            for (std::uint64_t z = 0; z < d[2]; ++z) {
                const std::uint64_t k0 = w[2].lower[z], k1 = std::min(k0 + 1, nz - 1);
                const double tz = w[2].upperWeight[z];
                for (std::uint64_t y = 0; y < d[1]; ++y) {
                    const std::uint64_t j0 = w[1].lower[y], j1 = std::min(j0 + 1, ny - 1);
                    const double ty = w[1].upperWeight[y];
                    for (std::uint64_t x = 0; x < d[0]; ++x) {
                        const std::uint64_t i0 = w[0].lower[x], i1 = std::min(i0 + 1, nx - 1);
                        const double tx = w[0].upperWeight[x];
                        // Zero-weight corners are skipped, so a NaN node only spreads where it counts.
                        double sum = 0.0;
                        for (int c = 0; c < 8; ++c) {
                            const double wx = (c & 1) ? tx : 1.0 - tx;
                            const double wy = (c & 2) ? ty : 1.0 - ty;
                            const double wz = (c & 4) ? tz : 1.0 - tz;
                            const double weight = wx * wy * wz;
                            if (weight == 0.0) continue;
                            sum += weight * node((c & 1) ? i1 : i0, (c & 2) ? j1 : j0, (c & 4) ? k1 : k0);
                        }
                        dst[out.linearIndex(x, y, z)] = static_cast<T>(sum);
                    }
                }
                reportProgress(progress, from + (to - from) * static_cast<double>(z + 1) / static_cast<double>(d[2]), "resampling");
            }
        }
    });
}

void storeValues(std::span<const double> values, Volume& out) {
    visitScalarType(out.scalarType(), [&]<class T>(T) {
        auto dst = out.mutableValues<T>();
        for (std::size_t i = 0; i < dst.size() && i < values.size(); ++i) dst[i] = static_cast<T>(values[i]);
    });
}

}  // namespace bauvox::importers::io
