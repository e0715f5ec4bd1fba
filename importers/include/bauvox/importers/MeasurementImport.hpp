#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"
#include "bauvox/importers/GprProcessing.hpp"
#include "bauvox/importers/PointCloudReader.hpp"
#include "bauvox/importers/PointCloudResampler.hpp"

namespace bauvox::importers {

/// Options for importing a measurement (point cloud, GPR survey or single GPR profile) as a volume.
struct MeasurementImportOptions {
    /// Point clouds: column names of text files.
    std::vector<std::string> columns;
    /// Point clouds: field, voxel size, radius, kernel (its progress member is ignored; see below).
    ResampleOptions resample;
    /// Single GPR profiles (.DZT, gprMax): wave velocity (m/ns) or relative permittivity; without
    /// either the file's permittivity is used.
    std::optional<double> velocity;
    std::optional<double> relativePermittivity;
    /// Single GPR profiles: the processing chain.
    GprProcessing processing;
    ProgressCallback progress;
};

/// An imported measurement.
struct MeasurementImport {
    std::shared_ptr<Volume> volume;
    /// What was done, one line each ("resampled 110000 points ... coverage 12.3 %").
    std::vector<std::string> report;
};

/// Imports a measurement as a volume in its own local frame, by the file's kind (classifyFile;
/// any kind that allows FileUse::Measurement): point clouds (and a PLY mesh's vertices) are read
/// and resampled (resamplePointCloud), survey.json files are built into a volume
/// (buildGprVolume), and a single .DZT or gprMax profile becomes a one-line survey along local x
/// starting at the origin, its traces spaced as the file says.
/// @throws FileError naming the file (missing, not a measurement, bad content), Error for invalid
///         options, LimitError, Cancelled.
MeasurementImport importMeasurement(const std::filesystem::path& file, const MeasurementImportOptions& options);

/// Where importMeasurementToVolumeFile writes, and under which names.
struct VolumeFileTarget {
    /// The .vdb or .h5 file to write (writeVolumes); must not be the input.
    std::filesystem::path file;
    /// The volume's name in the file; empty: the measurement's own (made file-safe by
    /// storableVolumeName).
    std::string volumeName;
    /// What the file records as its source; empty: the input's absolute path.
    std::string source;
};

/// The one measurement-to-volume-file path (`bauvox import`, the viewer's import, the samples):
/// importMeasurement, then the volume named and written atomically to @p target. Progress: 90 %
/// importing, 10 % writing. @returns the import, its volume carrying the name it was written with.
/// @throws as importMeasurement and writeVolumes; FileError when the output is the input.
MeasurementImport importMeasurementToVolumeFile(const std::filesystem::path& file, const VolumeFileTarget& target,
                                                const MeasurementImportOptions& options);

}  // namespace bauvox::importers
