#include "bauvox/importers/MeasurementImport.hpp"


#include "bauvox/core/Error.hpp"
#include "bauvox/importers/DztFile.hpp"
#include "bauvox/importers/FileKind.hpp"
#include "bauvox/importers/GprMaxFile.hpp"
#include "bauvox/importers/GprSurvey.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/importers/SensorGrid.hpp"
#include "bauvox/importers/VolumeWriter.hpp"
#include "io/FormatText.hpp"
#include "reader/ReaderJobs.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

std::string describe(const Volume& v) {
    return formatText("%llu x %llu x %llu voxels", static_cast<unsigned long long>(v.dims()[0]),
                  static_cast<unsigned long long>(v.dims()[1]), static_cast<unsigned long long>(v.dims()[2]));
}

MeasurementImport fromSurvey(const GprSurvey& survey, const ProgressCallback& progress) {
    const GprVolumeResult built = buildGprVolume(survey, progress);
    MeasurementImport out;
    out.volume = built.volume;
    out.report.push_back(formatText("georadar: %zu line(s), velocity %.4f m/ns, line spacing %.4f m -> %s of %.4g x %.4g x %.4g m",
                                survey.lines.size(), built.velocity, built.lineSpacing, describe(*built.volume).c_str(),
                                built.volume->spacing().x, built.volume->spacing().y, built.volume->spacing().z));
    out.report.push_back(describeGprCoverage(built.plan));
    double minZero = 1e300, maxZero = -1e300;
    for (double t : built.timeZeroNs) {
        minZero = std::min(minZero, t);
        maxZero = std::max(maxZero, t);
    }
    if (survey.processing.timeZero) out.report.push_back(formatText("time zero %.3f..%.3f ns", minZero, maxZero));
    return out;
}

/// A single profile (.DZT or gprMax) as a one-line survey along local x from the origin.
GprSurvey singleLineSurvey(const fs::path& file, bool gprMax, const MeasurementImportOptions& options) {
    GprSurvey survey;
    survey.name = file.stem().string();
    survey.velocity = options.velocity;
    survey.relativePermittivity = options.relativePermittivity;
    survey.processing = options.processing;
    GprLine line;
    line.file = file;
    double spacing = 0.0;
    std::size_t traces = 0;
    if (gprMax) {
        const GprProfile p = readGprMax(file);
        spacing = p.traceSpacing;
        traces = p.traceCount;
    } else {
        const DztHeader h = readDztHeader(file);
        spacing = h.scansPerMetre > 0.0 ? 1.0 / h.scansPerMetre : 0.0;
        traces = static_cast<std::size_t>(h.traceCount);
    }
    if (!(spacing > 0.0)) {
        throw FileError(file, "the trace spacing is unknown: describe the line in a survey.json with its start and end");
    }
    survey.traceSpacing = spacing;
    line.end = {spacing * static_cast<double>(traces > 1 ? traces - 1 : 1), 0.0, 0.0};
    survey.lines.push_back(line);
    return survey;
}

MeasurementImport fromPointCloud(const fs::path& file, const MeasurementImportOptions& options) {
    PointCloudReadOptions read;
    read.columns = options.columns;
    read.progress = options.progress;
    const PointCloudFile cloud = readPointCloud(file, read);
    ResampleOptions resample = options.resample;
    resample.progress = options.progress;
    const ResampleResult r = resamplePointCloud(cloud.cloud, resample);
    MeasurementImport out;
    out.volume = r.volume;
    out.volume->setName(r.field);
    out.report.push_back(formatText("read %zu points (%s, %llu invalid dropped)", cloud.cloud.size(), cloud.format.c_str(),
                                static_cast<unsigned long long>(cloud.invalidPoints)));
    out.report.push_back(formatText("resampled field \"%s\" with the %s kernel, radius %.6g, voxel %.6g (median point spacing %.6g) -> %s",
                                r.field.c_str(), std::string(resampleKernelName(resample.kernel)).c_str(), r.radius,
                                r.voxelSize, r.medianSpacing, describe(*r.volume).c_str()));
    out.report.push_back(formatText("coverage %.2f %% (%llu of %llu voxels have a point within the radius; the rest are empty)",
                                100.0 * r.coverage, static_cast<unsigned long long>(r.filledVoxels),
                                static_cast<unsigned long long>(r.volume->voxelCount())));
    return out;
}

}  // namespace

MeasurementImport importMeasurement(const fs::path& file, const MeasurementImportOptions& options) {
    if (readsInReaderProcess()) return detail::importMeasurementInReader(file, options);
    const FileKind& kind = fileKindOf(file);
    switch (kind.id) {
        case FileKindId::GprSurvey: return fromSurvey(readGprSurvey(file), options.progress);
        case FileKindId::GprMax: return fromSurvey(singleLineSurvey(file, true, options), options.progress);
        case FileKindId::Dzt: return fromSurvey(singleLineSurvey(file, false, options), options.progress);
        case FileKindId::SensorGrid: return importSensorGrid(file, options);
        case FileKindId::PointCloud:
        case FileKindId::PlyMesh: return fromPointCloud(file, options);
        case FileKindId::Volume:
        case FileKindId::BuildingModel: break;
    }
    std::string accepted;
    for (const std::string& ext : extensionsFor(FileUse::Measurement)) accepted += (accepted.empty() ? "" : " ") + ext;
    throw FileError(file, "is a " + std::string(kind.label) + ", not a measurement (point clouds, sensor grids and georadar: " + accepted + ")");
}

MeasurementImport importMeasurementToVolumeFile(const fs::path& file, const VolumeFileTarget& target,
                                                const MeasurementImportOptions& options) {
    std::error_code ec;
    if (fs::equivalent(file, target.file, ec)) throw FileError(target.file, "the volume file would replace the input");
    MeasurementImportOptions importing = options;
    importing.progress = [&](double f, std::string_view stage) { return !options.progress || options.progress(0.9 * f, stage); };
    MeasurementImport imported = importMeasurement(file, importing);
    imported.volume->setName(storableVolumeName(target.volumeName.empty() ? imported.volume->name() : target.volumeName, file));
    const Volume* volumes[] = {imported.volume.get()};
    const std::string source = target.source.empty() ? fs::absolute(file).string() : target.source;
    writeVolumes(target.file, volumes, source,
                 [&](double f, std::string_view) { return !options.progress || options.progress(0.9 + 0.1 * f, "writing"); });
    return imported;
}

}  // namespace bauvox::importers
