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

/// True if @p file is a measurement importMeasurement reads: a point cloud (by extension), a
/// GPR survey (JSON with "bauvox_gpr_survey"), a GSSI .DZT file or gprMax HDF5 output.
bool isMeasurementFile(const std::filesystem::path& file);

/// Imports a measurement as a volume in its own local frame (what `bauvox import` does for it):
/// point clouds are read and resampled (resamplePointCloud), survey.json files are built into a
/// volume (buildGprVolume), and a single .DZT or gprMax profile becomes a one-line survey along
/// local x starting at the origin, its traces spaced as the file says.
/// @throws FileError naming the file, Error for invalid options, LimitError, Cancelled.
MeasurementImport importMeasurement(const std::filesystem::path& file, const MeasurementImportOptions& options);

}  // namespace bauvox::importers
