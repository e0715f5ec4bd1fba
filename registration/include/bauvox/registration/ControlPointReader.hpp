#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "bauvox/core/LayerRegistration.hpp"

namespace bauvox::registration {

/// The most control points one file may hold (they are picked by hand; leave-one-out costs n^2).
inline constexpr std::size_t kMaxControlPoints = 1000;

/// What a control-point file holds.
struct ControlPointFile {
    std::vector<ControlPoint> points;
    /// The model the file asks for (JSON "model"); nullopt for CSV or when absent.
    std::optional<RegistrationModel> model;
};

/// Reads control points from CSV (`.csv`, `.txt`) or JSON (`.json`, or text starting with '{').
///
/// CSV: a header row naming at least the columns name, local_x, local_y, local_z, building_x,
/// building_y, building_z, in any order (case-insensitive; extra columns are ignored); then one
/// row per point. Delimiter ',' (or ';' / tab, detected from the header); blank lines and lines
/// starting with '#' are skipped. JSON: the form parseRegistration() reads (a scene layer's
/// `registration` object).
///
/// @throws FileError naming the file and, for CSV, the line and column at fault (missing column,
///         a value that is not a number, a duplicate or empty name, more than kMaxControlPoints),
///         for JSON the line (syntax) or JSON path (content).
ControlPointFile readControlPoints(const std::filesystem::path& file);

/// Writes @p points as the CSV readControlPoints reads (full double precision), atomically.
/// @throws FileError.
void writeControlPointsCsv(const std::filesystem::path& file, std::span<const ControlPoint> points);

/// Parses CSV text as readControlPoints does; @p file names the source in errors.
std::vector<ControlPoint> parseControlPointCsv(std::string_view text, const std::filesystem::path& file);

}  // namespace bauvox::registration
