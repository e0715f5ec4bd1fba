#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::importers::io {

/// The regular axis that replaces one axis of a rectilinear grid.
struct AxisPlan {
    double origin = 0.0;
    double spacing = 1.0;
    std::uint64_t count = 1;
    /// True if the input coordinates were already evenly spaced (then count equals theirs and
    /// the samples coincide with the input nodes).
    bool uniform = true;
};

/// Plans the regular axis for strictly increasing @p coords: kept if evenly spaced (to 1e-4 of the
/// step), else spanning the same range with the smallest input step, but at most
/// @p maxUpsampling times as many intervals as the input has. @throws FileError naming @p file if
/// the coordinates are not finite and strictly increasing.
AxisPlan planAxis(const std::filesystem::path& file, char axis, std::span<const double> coords, int maxUpsampling);

/// Trilinear resampling of node values on the rectilinear grid @p coords (x fastest in
/// @p values) onto the regular grid of @p plans, written into @p out (float32 or float64, of
/// plans' counts). A sample whose interpolation touches a NaN node is NaN.
void resampleRectilinear(const std::array<std::vector<double>, 3>& coords, const std::array<AxisPlan, 3>& plans,
                         std::span<const double> values, Volume& out, const ProgressCallback& progress, double from,
                         double to);

/// Copies node values into a float32 or float64 volume of the same dims.
void storeValues(std::span<const double> values, Volume& out);

}  // namespace bauvox::importers::io
