#include <cstdio>
#include <filesystem>

#include "Arguments.hpp"
#include "Commands.hpp"
#include "TerminalProgress.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/importers/MeasurementImport.hpp"
#include "bauvox/importers/VdbFile.hpp"

namespace bauvox::app {

namespace {

constexpr const char* kImportHelp = R"(usage: bauvox import IN -o OUT.vdb [options]

Converts a measurement into a volume in its own local frame (register it with bauvox register or a
scene layer's "registration"):
  point clouds   .pcd .ply .las .xyz .csv .txt .pts .asc   resampled onto a regular grid (PCL kd-tree)
  georadar       survey.json (parallel profile lines), a single GSSI .DZT profile, gprMax .h5 output

  -o, --output FILE      the .vdb to write
  --name NAME            grid name (default: the field, or the survey's name)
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
)";

double parsePositive(const std::string& text, const char* option) {
    const auto v = delimited::parseNumber(text);
    if (!v || !(*v > 0.0)) throw UsageError(std::string(option) + " wants a positive number, got \"" + text + "\"");
    return *v;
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
    importers::MeasurementImportOptions options;
    if (auto v = args.option("field")) options.resample.field = *v;
    if (auto v = args.option("columns")) {
        options.columns = delimited::splitFields(*v, ',');
        for (std::string& c : options.columns) c = delimited::lowerCase(c);
    }
    if (auto v = args.option("voxel-size")) options.resample.voxelSize = parsePositive(*v, "--voxel-size");
    if (auto v = args.option("radius")) options.resample.radius = parsePositive(*v, "--radius");
    if (auto v = args.option("kernel")) {
        const auto kernel = importers::resampleKernelFromName(*v);
        if (!kernel) throw UsageError("--kernel is shepard or gaussian, got \"" + *v + "\"");
        options.resample.kernel = *kernel;
    }
    if (auto v = args.option("power")) options.resample.shepardPower = parsePositive(*v, "--power");
    if (auto v = args.option("sigma")) options.resample.gaussianSigma = parsePositive(*v, "--sigma");
    if (auto v = args.option("threads")) options.resample.threads = static_cast<unsigned>(parsePositive(*v, "--threads"));
    if (auto v = args.option("velocity")) options.velocity = parsePositive(*v, "--velocity");
    if (auto v = args.option("permittivity")) options.relativePermittivity = parsePositive(*v, "--permittivity");
    if (options.velocity && options.relativePermittivity) throw UsageError("give --velocity or --permittivity, not both");
    options.processing.envelope = args.flag("envelope");
    options.processing.migration = args.flag("migrate");
    const auto positional = args.positionals(1, "IN argument");
    if (!output) throw UsageError("missing -o OUT.vdb");
    if (delimited::lowerCase(std::filesystem::path(*output).extension().string()) != ".vdb") {
        throw UsageError("the output must be a .vdb file, got \"" + *output + "\"");
    }
    const std::filesystem::path input = positional[0];
    if (!importers::isMeasurementFile(input) && std::filesystem::exists(input)) {
        throw FileError(input, "not a measurement this command imports (see bauvox import --help)");
    }
    options.progress = terminalProgress();
    const importers::MeasurementImport imported = importers::importMeasurement(input, options);
    if (name) imported.volume->setName(*name);
    const Volume* volumes[] = {imported.volume.get()};
    importers::writeVdb(*output, volumes, std::filesystem::absolute(input).string());
    for (const std::string& line : imported.report) std::fprintf(stderr, "bauvox: %s\n", line.c_str());
    std::printf("%s\n", std::filesystem::absolute(*output).string().c_str());
    return 0;
}

}  // namespace bauvox::app
