#pragma once

#include <string>

#include "Arguments.hpp"
#include "bauvox/importers/VolumeImporter.hpp"

namespace bauvox::app {

/// Which part of a volume file the command line picked: `--dataset P`, `--grid NAME` or
/// `--array NAME` (at most one of them).
struct VolumeSelection {
    /// "dataset", "grid", "array", or empty when none was given.
    std::string option;
    std::string value;
    bool empty() const noexcept { return option.empty(); }
};

/// Takes --dataset / --grid / --array from @p args. @throws UsageError if more than one is given.
VolumeSelection parseVolumeSelection(Arguments& args);

/// The selection to pass to @p importer: checks that the option fits the format (--grid for
/// OpenVDB, --dataset for HDF5, --array for VTK). @throws UsageError.
std::string selectionFor(const importers::VolumeImporter& importer, const VolumeSelection& selection);

}  // namespace bauvox::app
