#pragma once

#include <filesystem>
#include <memory>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"
#include "bauvox/importers/GprProcessing.hpp"

namespace bauvox::importers {

/// One mark of a recorded track: where the antenna was at a distance along the line.
struct GprTrackMark {
    /// Distance along the line, metres, strictly increasing from mark to mark; trace 0 lies at
    /// the first mark.
    double distance = 0.0;
    /// Position, survey frame (metres).
    glm::dvec3 position{0.0};
    /// Row of the track file it was read from (1-based), for messages.
    std::size_t row = 0;
};

/// The most marks one track file may hold.
inline constexpr std::size_t kMaxGprTrackMarks = 1'000'000;
/// The most lines one survey may hold.
inline constexpr std::size_t kMaxGprLines = 100'000;

/// One profile line of a survey: its file and where it runs in the survey's local frame.
struct GprLine {
    /// A GSSI .DZT file or gprMax HDF5 output.
    std::filesystem::path file;
    /// Position of the first and of the last trace, survey frame (metres). With a track: its
    /// first and last marks.
    glm::dvec3 start{0.0};
    glm::dvec3 end{0.0};
    /// A recorded track (CSV of distance, x, y[, z]) instead of a straight start-end line; empty
    /// for a straight line. Traces lie along it by distance (docs/georadar.md).
    std::filesystem::path trackFile;
    std::vector<GprTrackMark> track;
    /// DZT channel (0-based).
    int channel = 0;
    /// gprMax field component and receiver.
    std::string component = "Ez";
    std::string receiver = "rx1";
};

/// Which lines a voxel's value is taken from: the mean of both directions where both reach it,
/// or the lines of one direction only (survey.json "combine").
enum class GprCombine {
    /// The mean of the along and the across lines that reach the voxel.
    Mean,
    /// Only the lines parallel to lines[0].
    Along,
    /// Only the lines perpendicular to lines[0].
    Across,
};

/// "mean", "along", "across"; nullopt for anything else.
std::optional<GprCombine> gprCombineFromName(std::string_view name) noexcept;
/// The survey.json name of @p combine.
std::string_view gprCombineName(GprCombine combine) noexcept;

/// The direction of a line relative to lines[0].
enum class GprLineSet {
    /// Parallel to lines[0] (within 1 degree): it runs along the volume's i axis.
    Along,
    /// Perpendicular to lines[0] (within 1 degree): it runs along the volume's j axis.
    Across,
};

/// "along" or "across".
std::string_view gprLineSetName(GprLineSet set) noexcept;

/// A georadar survey of profile lines over one surface, in one direction or in two at right
/// angles (survey.json, docs/georadar.md).
struct GprSurvey {
    std::string name = "gpr";
    std::vector<GprLine> lines;
    /// Wave velocity, m/ns; nullopt: from relativePermittivity, else from the files' permittivity.
    std::optional<double> velocity;
    std::optional<double> relativePermittivity;
    /// Metres between traces; nullopt: length / (traces - 1) from each line's start and end.
    std::optional<double> traceSpacing;
    /// Grid spacing along the lines, across them and in depth, metres; 0: along = the median trace
    /// spacing, across = the median distance between neighbouring lines, depth = along.
    double alongSpacing = 0.0;
    double acrossSpacing = 0.0;
    double depthSpacing = 0.0;
    /// Deepest level of the volume, metres; 0: what the traces reach.
    double maxDepth = 0.0;
    /// Into the material, survey frame (normalised when read); perpendicular to the lines.
    glm::dvec3 depthDirection{0.0, 0.0, -1.0};
    /// How lines in two directions are combined.
    GprCombine combine = GprCombine::Mean;
    GprProcessing processing;
};

/// Reads survey.json and the track files its lines name. Relative paths are resolved against the
/// file's folder.
/// @throws FileError naming the file and the JSON path of the bad value, or the track file and
///         its row; LimitError past kMaxGprLines.
GprSurvey readGprSurvey(const std::filesystem::path& file);

/// The shape of one line's profile: what laying out the grid needs (no amplitudes).
struct GprLineShape {
    std::size_t traceCount = 0;
    std::size_t samplesPerTrace = 0;
    /// Time between samples, ns.
    double sampleIntervalNs = 0.0;
    /// The permittivity the file records; NaN when it records none.
    double relativePermittivity = std::numeric_limits<double>::quiet_NaN();
};

/// Reads the shape of @p line's profile from its file's header (DZT header, gprMax dataset shape).
/// @throws FileError naming the line's file (unreadable, missing channel, component or receiver).
GprLineShape readGprLineShape(const GprLine& line);

/// A point of a placed line: at (fractional) trace index `trace` the line is at `along` (in the
/// direction of its set's lines) and `across` (perpendicular to them), metres, in the grid frame.
struct GprTrackNode {
    double trace = 0.0;
    double along = 0.0;
    double across = 0.0;
};

/// Where one line lies in the grid's frame. Coordinates are in the frame of the line's own set,
/// relative to lines[0]'s start: for an Along line `along` is the volume's i direction and
/// `across` its j direction; for an Across line `along` is j and `across` is i.
struct GprPlacedLine {
    /// Index into GprSurvey::lines.
    std::size_t line = 0;
    GprLineSet set = GprLineSet::Along;
    /// Along coordinate of trace 0, distance per trace (negative when the line runs towards
    /// smaller along), and the across coordinate of trace 0, metres.
    double firstAlong = 0.0;
    double step = 0.0;
    double across = 0.0;
    /// The line as a polyline, `along` strictly monotonic: two nodes for a straight line, one per
    /// mark for a track. Traces between nodes are interpolated linearly.
    std::vector<GprTrackNode> nodes;
};

/// The fraction of the volume's columns (i, j) that lines reach: a set reaches a column that
/// lies between two of its lines, or less than half a cell across from its outermost line, within
/// those lines' traces.
struct GprCoverage {
    std::uint64_t columns = 0;
    double along = 0.0;
    double across = 0.0;
    double both = 0.0;
    /// Reached by the lines the survey's "combine" takes (the columns that get values).
    double used = 0.0;
};

/// The grid buildGprVolume makes of a survey: placement, velocity, sizes. The volume's frame: i
/// along the lines, j across them, k upwards from the deepest level to the surface.
struct GprGridPlan {
    double velocity = 0.0;
    /// Median distance between neighbouring Along lines (0 for one line).
    double lineSpacing = 0.0;
    /// Median distance between neighbouring Across lines (0 for fewer than two).
    double acrossLineSpacing = 0.0;
    /// Number of Along and of Across lines.
    std::size_t alongLines = 0;
    std::size_t acrossLines = 0;
    GprCombine combine = GprCombine::Mean;
    GprCoverage coverage;
    Dims3 dims{0, 0, 0};
    /// Along, across, depth, metres.
    glm::dvec3 spacing{0.0};
    /// The volume's origin and direction (columns: along, across, up) in the survey frame.
    glm::dvec3 origin{0.0};
    glm::dmat3 direction{1.0};
    /// The grid's first along and across coordinates in the lines' frame (origin at line 0's start).
    double alongMin = 0.0;
    double acrossMin = 0.0;
    /// The Along lines sorted by their across coordinate, then the Across lines sorted likewise.
    std::vector<GprPlacedLine> lines;
};

/// Lays out the grid of @p survey whose lines have the profiles' shapes @p shapes (one per line).
/// @throws FileError naming the line at fault (neither parallel nor perpendicular to lines[0],
///         off the surface, unknown spacing, traces beyond its track), Error (no lines, lines on
///         top of each other, unknown velocity), LimitError (grid past the memory cap).
GprGridPlan planGprGrid(const GprSurvey& survey, std::span<const GprLineShape> shapes);

/// planGprGrid with the shapes read from the line files' headers (what `bauvox info` shows).
GprGridPlan planGprGrid(const GprSurvey& survey);

/// What buildGprVolume produced.
struct GprVolumeResult {
    std::shared_ptr<Volume> volume;
    double velocity = 0.0;
    /// Per line: the time-zero correction applied, ns.
    std::vector<double> timeZeroNs;
    double lineSpacing = 0.0;
    /// The grid's layout, coverage included.
    GprGridPlan plan;
};

/// One line of text on @p plan's lines and coverage, for the import's report:
/// "lines: 46 along, 46 across (combine mean); columns reached: along 97.8 %, ...", or for lines
/// in one direction "lines: 5, one direction; columns reached: 100.0 % of 405".
std::string describeGprCoverage(const GprGridPlan& plan);

/// Loads and processes every line and resamples them into one float32 volume in the survey frame:
/// i along lines[0], j across it, k upwards from the deepest level to the surface (a right-handed
/// frame), origin at the deepest level below lines[0]'s start. Depth = v t / 2. Each direction's
/// value is interpolated linearly between traces, between samples and between its neighbouring
/// lines; a voxel takes the mean of the directions that reach it (or one direction's, as
/// survey.combine says); voxels no line reaches are NaN.
/// @throws FileError naming the line file at fault; Error for non-parallel lines, unknown
///         velocity or invalid sizes; LimitError past the memory cap.
GprVolumeResult buildGprVolume(const GprSurvey& survey, const ProgressCallback& progress = {});

}  // namespace bauvox::importers
