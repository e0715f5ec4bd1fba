// `bauvox import IN -o OUT.vdb|OUT.h5`: a volume file of any supported format, or a measurement
// (point cloud, georadar survey or profile), into a bauvox volume file.

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "Arguments.hpp"
#include "Commands.hpp"
#include "ProgressBar.hpp"
#include "VolumeSelection.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/Mesh.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/importers/FileKind.hpp"
#include "bauvox/importers/FileSurvey.hpp"
#include "bauvox/importers/MeasurementImport.hpp"
#include "bauvox/importers/MeshImporter.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/importers/VolumeImporter.hpp"
#include "bauvox/importers/VolumeReader.hpp"
#include "bauvox/importers/VolumeWriter.hpp"

namespace bauvox::app {

namespace fs = std::filesystem;

namespace {

constexpr const char* kImportHelp = R"(usage: bauvox import IN -o OUT.vdb|OUT.h5 [options]

Converts a volume file or a measurement into bauvox's volume file, OpenVDB (.vdb) or HDF5 (.h5),
written atomically; the input's path is recorded in it.

volume files: OpenVDB .vdb, HDF5 .h5, ANSYS Fluent CFF .cas.h5/.dat.h5, NRRD .nrrd/.nhdr,
MetaImage .mhd/.mha, legacy VTK .vtk, VTK XML ImageData .vti, raw + JSON sidecar (docs/formats.md)
  --dataset PATH         HDF5: the dataset or numbered series group (default: the first 3-D one)
  --grid NAME            OpenVDB: the grid (default: the first)
  --array NAME           VTK: the point-data array, Fluent: the cell field; NAME[k] for one component
  --time K               only time step K (default: every step)
meshes resampled onto a regular grid: legacy VTK UNSTRUCTURED_GRID and curvilinear STRUCTURED_GRID,
.vtu .vts .pvtu .pvts, their time series .pvd and .vtu.series/.vtk.series (one step per time),
OpenFOAM cases (the case directory, its system/controlDict or a .foam file; decomposed cases too),
3-D Fluent CFF cases (2-D ones are rasterised cell by cell and take --spacing only); a Fluent
case's data files beside it are its time steps, in flow-time order
  --array NAME           the point or cell field (NAME[k] one component, a vector alone its magnitude)
  --spacing S            sample spacing (default: half the median cell size)
  --interpolation M      cell (the containing cell's value) or point (from the cell's points);
                         default: by where the field's values sit
  --zone NAME[,NAME]     Fluent CFF: only the cells of these cell zones (bauvox info lists
                         them); samples in other zones are NaN (transparent)
meshes, point clouds and sensor grids: the box of the grid (default: the data's bounds), in the
data's own coordinates (a room's box is in building coordinates: use it for data in those)
  --box X0,Y0,Z0,X1,Y1,Z1
  --room NAME --model FILE   the bounds of a room (IfcSpace) of a building model: its number,
                         name or GlobalId ("0.02", "Kitchen")

measurements, in their own local frame (register them with bauvox register or a scene layer's
"registration"):
  point clouds   .pcd .ply .las .xyz .csv .txt .pts .asc   resampled onto a regular grid (PCL kd-tree)
  georadar       survey.json (parallel profile lines), a single GSSI .DZT profile, gprMax .h5 output
                 (gprMax output with --dataset is read as plain HDF5 instead)
point clouds:
  --field NAME           the scalar field to resample (default: the first; "density" without fields)
  --columns x,y,z,...    text files: the name of each column ("-" skips one)
  --voxel-size S         grid spacing (default: the median point spacing)
  --radius R             search radius (default: max(2 x point spacing, voxel size)); farther voxels are empty
  --kernel K             shepard (inverse distance, default) or gaussian
  --power P              Shepard exponent (default 2)
  --sigma S              Gaussian sigma (default radius / 2)
  --threads N            worker threads (default: all)
single GPR profiles (survey.json carries these itself):
  --velocity V           wave velocity in m/ns, or
  --permittivity E       relative permittivity (default: the file's)
  --envelope             keep the amplitude envelope
  --migrate              Kirchhoff migration before the envelope

  -o, --output FILE      the .vdb or .h5 to write
  --name NAME            the volume's name (default: the dataset, grid, array or field, or the survey's name)
  --trusted              read IN in this process, not in the limited reader process (for files you
                         trust; docs/design.md, "The reader process")
)";

double parsePositive(const std::string& text, const char* option) {
    const auto v = delimited::parseNumber(text);
    if (!v || !(*v > 0.0)) throw UsageError(std::string(option) + " wants a positive number, got \"" + text + "\"");
    return *v;
}

std::size_t parseTimeStep(const std::string& text) {
    std::size_t k = 0;
    const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), k);
    if (text.empty() || ec != std::errc{} || p != text.data() + text.size()) {
        throw UsageError("--time wants a time step number 0, 1, ..., got \"" + text + "\"");
    }
    return k;
}

/// --box, or --room with --model, as given (resolved by gridBoxOf once the rest is checked).
struct GridBoxOptions {
    std::optional<std::string> box, room, model;
};

GridBoxOptions takeGridBoxOptions(Arguments& args) {
    return {args.option("box"), args.option("room"), args.option("model")};
}

/// The grid box the options ask for, if any (--room reads the model, in the reader process).
std::optional<Box3> gridBoxOf(const GridBoxOptions& options) {
    const auto& [box, room, model] = options;
    if (box && room) throw UsageError("give --box or --room, not both");
    if (room.has_value() != model.has_value()) throw UsageError("--room names a room of the building model given with --model");
    if (box) {
        const std::vector<std::string> fields = delimited::splitFields(*box, ',');
        double v[6] = {};
        bool valid = fields.size() == 6;
        for (std::size_t i = 0; valid && i < 6; ++i) {
            const auto number = delimited::parseNumber(fields[i]);
            valid = number && std::isfinite(*number);
            if (valid) v[i] = *number;
        }
        if (!valid) throw UsageError("--box wants six numbers X0,Y0,Z0,X1,Y1,Z1, got \"" + *box + "\"");
        Box3 out;
        out.min = glm::dvec3(v[0], v[1], v[2]);
        out.max = glm::dvec3(v[3], v[4], v[5]);
        if (!(out.min.x < out.max.x && out.min.y < out.max.y && out.min.z < out.max.z)) {
            throw UsageError("--box wants each of X0,Y0,Z0 below its X1,Y1,Z1, got \"" + *box + "\"");
        }
        return out;
    }
    if (!room) return std::nullopt;
    const fs::path modelFile = *model;
    const Mesh mesh = importers::loadMesh(modelFile);
    std::size_t index = 0;
    try {
        index = mesh.findRoom(*room);
    } catch (const FileError&) {
        throw;
    } catch (const Error& e) {
        throw FileError(modelFile, e.what());
    }
    const Box3 bounds = mesh.partBounds(index);
    if (bounds.empty()) throw FileError(modelFile, "room " + quoteForMessage(*room) + " has no geometry to take a box from");
    const MeshPart& part = mesh.parts[index];
    std::fprintf(stderr, "bauvox: grid box: room %s%s%s of %s, %s\n", quoteForMessage(part.name).c_str(), part.longName.empty() ? "" : " ",
                 part.longName.empty() ? "" : quoteForMessage(part.longName).c_str(), modelFile.string().c_str(), boxForMessage(bounds).c_str());
    return bounds;
}

/// The measurement options; @p given is set when any of them appeared on the command line.
importers::MeasurementImportOptions parseMeasurementOptions(Arguments& args, bool& given) {
    importers::MeasurementImportOptions options;
    given = false;
    const auto take = [&](const char* name) {
        auto v = args.option(name);
        given = given || v.has_value();
        return v;
    };
    if (auto v = take("field")) options.resample.field = *v;
    if (auto v = take("columns")) {
        options.columns = delimited::splitFields(*v, ',');
        for (std::string& c : options.columns) c = delimited::lowerCase(c);
    }
    if (auto v = take("voxel-size")) options.resample.voxelSize = parsePositive(*v, "--voxel-size");
    if (auto v = take("radius")) options.resample.radius = parsePositive(*v, "--radius");
    if (auto v = take("kernel")) {
        const auto kernel = importers::resampleKernelFromName(*v);
        if (!kernel) throw UsageError("--kernel is shepard or gaussian, got \"" + *v + "\"");
        options.resample.kernel = *kernel;
    }
    if (auto v = take("power")) options.resample.shepardPower = parsePositive(*v, "--power");
    if (auto v = take("sigma")) options.resample.gaussianSigma = parsePositive(*v, "--sigma");
    if (auto v = take("threads")) options.resample.threads = static_cast<unsigned>(parsePositive(*v, "--threads"));
    if (auto v = take("velocity")) options.velocity = parsePositive(*v, "--velocity");
    if (auto v = take("permittivity")) options.relativePermittivity = parsePositive(*v, "--permittivity");
    if (options.velocity && options.relativePermittivity) throw UsageError("give --velocity or --permittivity, not both");
    options.processing.envelope = args.flag("envelope");
    options.processing.migration = args.flag("migrate");
    given = given || options.processing.envelope || options.processing.migration;
    return options;
}

/// Whether `import` turns @p input (of kind @p kind) into a volume as a measurement rather than
/// reading it as a volume file: a measurement unless volume options ask for the file as a volume
/// (gprMax output is both). Building models are refused: import writes volumes.
bool importsAsMeasurement(const fs::path& input, const importers::FileKind& kind, bool volumeOptions) {
    using importers::FileUse;
    if (volumeOptions) {
        if (!kind.allows(FileUse::Volume)) {
            throw UsageError("--dataset, --grid, --array and --time apply to volume files; " + input.string() + " is a " +
                             std::string(kind.label));
        }
        return false;
    }
    if (kind.allows(FileUse::Measurement)) return true;
    if (kind.allows(FileUse::Volume)) return false;
    throw FileError(input, "is a " + std::string(kind.label) +
                               ": bauvox import writes volumes; a building model is shown as a scene's \"model\" (or loaded in the viewer)");
}

void summarise(const fs::path& input, const std::string& kind, const Volume& volume, double seconds) {
    const Dims3& d = volume.dims();
    const ValueRange range = volume.valueRange();
    std::fprintf(stderr, "bauvox: imported %s (%s) as \"%s\": %llu x %llu x %llu %s, %zu time step(s), range [%g, %g] in %.2f s\n",
                 input.string().c_str(), kind.c_str(), volume.name().c_str(), static_cast<unsigned long long>(d[0]),
                 static_cast<unsigned long long>(d[1]), static_cast<unsigned long long>(d[2]),
                 std::string(scalarTypeName(volume.scalarType())).c_str(), volume.timeStepCount(), range.min, range.max, seconds);
}

}  // namespace

int runImport(std::vector<std::string> raw) {
    Arguments args(std::move(raw));
    if (args.flag("help")) {
        std::fputs(kImportHelp, stdout);
        return 0;
    }
    const auto output = args.option("output", "o");
    const auto name = args.option("name");
    importers::setTrustedReads(args.flag("trusted"));
    const VolumeSelection selection = parseVolumeSelection(args);
    const auto time = args.option("time");
    const auto spacing = args.option("spacing");
    const auto interpolation = args.option("interpolation");
    const auto zoneList = args.option("zone");
    std::vector<std::string> zones;
    if (zoneList) {
        zones = delimited::splitFields(*zoneList, ',');
        if (zones.empty() || std::any_of(zones.begin(), zones.end(), [](const std::string& z) { return z.empty(); })) {
            throw UsageError("--zone wants cell zone names separated by commas, got \"" + *zoneList + "\"");
        }
    }
    if (interpolation && *interpolation != "cell" && *interpolation != "point") {
        throw UsageError("--interpolation is cell or point, got \"" + *interpolation + "\"");
    }
    bool measurementOptions = false;
    importers::MeasurementImportOptions measurement = parseMeasurementOptions(args, measurementOptions);
    const GridBoxOptions gridBoxOptions = takeGridBoxOptions(args);
    const fs::path input = args.positionals(1, "IN argument")[0];
    if (!output) throw UsageError("missing -o OUT.vdb (or OUT.h5)");
    if (!importers::isWritableVolumeFile(*output)) throw UsageError("the output must end in .vdb or .h5, got \"" + *output + "\"");
    if (name && (name->empty() || name->find('/') != std::string::npos)) throw UsageError("--name must be non-empty and without '/'");
    std::optional<std::size_t> timeStep;
    if (time) timeStep = parseTimeStep(*time);
    const std::optional<Box3> gridBox = gridBoxOf(gridBoxOptions);

    const auto start = std::chrono::steady_clock::now();
    // Recognising a file may open it with a library: in the reader process, as the read.
    const importers::FileKind& fileKind = importers::surveyedKindOf(input);
    const bool asMeasurement = importsAsMeasurement(input, fileKind, !selection.empty() || timeStep.has_value());
    ProgressBar bar(stderr, ProgressBar::interactive(stderr));
    std::shared_ptr<Volume> volume;
    std::string kind;
    std::vector<std::string> report;
    if (asMeasurement) {
        if (!zones.empty()) throw UsageError("--zone applies to Fluent CFF cases; " + input.string() + " is a " + std::string(fileKind.label));
        if (gridBox) {
            if (!importers::takesGridBox(fileKind, importers::FileUse::Measurement, input)) {
                throw UsageError("--box and --room apply to point clouds, sensor grids and meshes bauvox resamples; " + input.string() +
                                 " is a " + std::string(fileKind.label) + " (its grid follows the survey lines)");
            }
            measurement.resample.box = gridBox;
        }
        measurement.progress = bar.callback();
        importers::MeasurementImport imported =
            importers::importMeasurementToVolumeFile(input, {.file = *output, .volumeName = name.value_or(""), .source = {}}, measurement);
        volume = std::move(imported.volume);
        report = std::move(imported.report);
        kind = "measurement";
    } else {
        if (measurementOptions) throw UsageError("point-cloud and georadar options do not apply to volume files");
        const importers::VolumeImporter& importer = importers::volumeImporterFor(input);
        if ((gridBox || spacing || interpolation) && !importer.readsMeshes()) {
            throw UsageError("--spacing, --interpolation, --box and --room apply to meshes bauvox resamples; " + input.string() + " is a " +
                             std::string(importer.displayName()) + " volume, already a regular grid");
        }
        if (!zones.empty() && importer.format() != "fluent-cff") {
            throw UsageError("--zone applies to Fluent CFF cases; " + input.string() + " is a " + std::string(importer.displayName()) + " file");
        }
        const std::string part = selectionFor(importer, selection);
        volume = importers::readVolume(input, {.grid = part, .timeStep = timeStep, .progress = bar.callback(0.0, 0.6),
                                       .spacing = spacing ? parsePositive(*spacing, "--spacing") : 0.0,
                                       .interpolation = interpolation.value_or(""), .box = gridBox, .zones = zones});
        kind = importer.displayName();
        volume->setName(importers::storableVolumeName(name.value_or(volume->name()), input));
        const Volume* list[] = {volume.get()};
        importers::writeVolumes(*output, list, fs::absolute(input).string(), bar.callback(0.6, 1.0));
    }
    bar.finish();
    for (const std::string& line : report) std::fprintf(stderr, "bauvox: %s\n", line.c_str());
    summarise(input, kind, *volume, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    std::printf("%s\n", fs::absolute(*output).string().c_str());
    return 0;
}

}  // namespace bauvox::app
