#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "bauvox/importers/GprProfile.hpp"

namespace bauvox::importers {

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
