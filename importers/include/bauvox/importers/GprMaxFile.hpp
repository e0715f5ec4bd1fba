#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bauvox/importers/GprProfile.hpp"

namespace bauvox::importers {

/// One field component a gprMax receiver recorded: a dataset under /rxs/<receiver>/.
struct GprMaxComponent {
    /// "Ex", "Ey", "Ez", "Hx", "Hy", "Hz" (or whatever the file names).
    std::string name;
    /// Time samples per trace (the dataset's first axis) and traces (its second; 1 for an A-scan).
    std::uint64_t samples = 0;
    std::uint64_t traces = 0;
};

/// One receiver of a gprMax output file.
struct GprMaxReceiver {
    std::string name;
    /// Its "Position" attribute (metres, model frame), when the file has one.
    std::optional<std::array<double, 3>> position;
    std::vector<GprMaxComponent> components;
};

/// What a gprMax output file holds, from its attributes and dataset shapes (no traces read).
struct GprMaxContents {
    /// The root attribute "gprMax" (the version that wrote the file); empty when absent.
    std::string version;
    /// "Iterations" (0 when absent) and "dt" in seconds.
    std::uint64_t iterations = 0;
    double dtSeconds = 0.0;
    /// "dx_dy_dz" (metres) and "nx_ny_nz" (cells); zeros when absent.
    std::array<double, 3> cellSize{};
    std::array<double, 3> cells{};
    /// Metres between traces (|rxsteps * dx_dy_dz|), 0 when the file does not say.
    double traceSpacing = 0.0;
    std::vector<GprMaxReceiver> receivers;
};

/// Lists a gprMax output file: its model attributes and every receiver with its components.
/// @throws FileError (not HDF5, not gprMax output, unreadable, no "dt").
GprMaxContents readGprMaxContents(const std::filesystem::path& file);

/// True if @p file is an HDF5 file with gprMax output (a root attribute "gprMax" or a "/rxs" group).
bool isGprMaxOutput(const std::filesystem::path& file);

/// Reads a gprMax output file (HDF5, gprMax 3/4 layout): the field component @p component of
/// receiver @p receiver under /rxs, as a B-scan. A merged B-scan dataset is iterations x traces;
/// a single A-scan (one dimension) gives one trace. The sample interval comes from the root
/// attribute dt (seconds), the trace spacing from rxsteps * dx_dy_dz.
/// @throws FileError naming the dataset or attribute at fault (missing, wrong rank or type,
///         dimensions that disagree with "Iterations", non-positive dt), LimitError past the cap.
GprProfile readGprMax(const std::filesystem::path& file, const std::string& component = "Ez",
                      const std::string& receiver = "rx1");

}  // namespace bauvox::importers
