#pragma once

#include <filesystem>
#include <memory>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"
#include "bauvox/importers/GprProcessing.hpp"

namespace bauvox::importers {

/// One profile line of a survey: its file and where it runs in the survey's local frame.
struct GprLine {
    /// A GSSI .DZT file or gprMax HDF5 output.
    std::filesystem::path file;
    /// Position of the first and of the last trace, survey frame (metres).
    glm::dvec3 start{0.0};
    glm::dvec3 end{0.0};
    /// DZT channel (0-based).
    int channel = 0;
    /// gprMax field component and receiver.
    std::string component = "Ez";
    std::string receiver = "rx1";
};

/// A georadar survey of parallel profile lines over one surface (survey.json, docs/georadar.md).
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
    GprProcessing processing;
};

/// Reads survey.json. Relative line paths are resolved against the file's folder.
/// @throws FileError naming the file and the JSON path of the bad value.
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

/// Where one line lies in the grid's frame.
struct GprPlacedLine {
    /// Index into GprSurvey::lines.
    std::size_t line = 0;
    /// Along coordinate of trace 0, along distance per trace (negative for a reversed line), and
    /// the across coordinate, metres.
    double firstAlong = 0.0;
    double step = 0.0;
    double across = 0.0;
};

/// The grid buildGprVolume makes of a survey: placement, velocity, sizes. The volume's frame: i
/// along the lines, j across them, k upwards from the deepest level to the surface.
struct GprGridPlan {
    double velocity = 0.0;
    /// Median distance between neighbouring lines (0 for one line).
    double lineSpacing = 0.0;
    Dims3 dims{0, 0, 0};
    /// Along, across, depth, metres.
    glm::dvec3 spacing{0.0};
    /// The volume's origin and direction (columns: along, across, up) in the survey frame.
    glm::dvec3 origin{0.0};
    glm::dmat3 direction{1.0};
    /// The grid's first along and across coordinates in the lines' frame (origin at line 0's start).
    double alongMin = 0.0;
    double acrossMin = 0.0;
    /// The lines sorted by their across coordinate.
    std::vector<GprPlacedLine> lines;
};

/// Lays out the grid of @p survey whose lines have the profiles' shapes @p shapes (one per line).
/// @throws FileError naming the line at fault (not parallel, off the surface, unknown spacing),
///         Error (no lines, lines on top of each other, unknown velocity), LimitError.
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
};

/// Loads and processes every line and resamples them into one float32 volume in the survey frame:
/// i along the lines, j across them, k upwards from the deepest level to the surface (a
/// right-handed frame), origin at the deepest level below the first line's start. Depth = v t / 2.
/// Linear interpolation between traces, between samples and between neighbouring lines; voxels
/// outside the lines' extent are NaN.
/// @throws FileError naming the line file at fault; Error for non-parallel lines, unknown
///         velocity or invalid sizes; LimitError past the memory cap.
GprVolumeResult buildGprVolume(const GprSurvey& survey, const ProgressCallback& progress = {});

}  // namespace bauvox::importers
