// `bauvox info FILE [--json]`: what a file holds. Each kind of file (volume, point cloud, mesh)
// is one entry of kKinds: a cheap test whether it reads the file, and a
// function that describes it as one JSON object. The text output is the same object, laid out.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "Arguments.hpp"
#include "Commands.hpp"
#include "ProgressBar.hpp"
#include "VolumeSelection.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/MeshImporter.hpp"
#include "bauvox/importers/PointCloudReader.hpp"
#include "bauvox/importers/VolumeImporter.hpp"

namespace bauvox::app {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr const char* kInfoHelp = R"(usage: bauvox info FILE [--json] [--dataset PATH | --grid NAME | --array NAME]

Says what a file holds: a volume (dims, spacing, origin, scalar type, value range, time steps, and
the grids / datasets / arrays to choose from), a point cloud (count, bounds, fields), a building
model (parts, triangles, bounds, storeys) or an HDF5 tree without a volume.

  --json              print one JSON object (stable keys; see docs/formats.md)
  --dataset PATH      HDF5: the dataset (or numbered series group) to describe
  --grid NAME         OpenVDB: the grid
  --array NAME        VTK: the point-data array, Fluent: the cell field (NAME[k] for one component)
)";

/// What the user asked info to look at inside the file.
struct InfoRequest {
    VolumeSelection selection;
    ProgressCallback progress;
};

json vec3(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

json boxJson(const Box3& box) {
    if (box.empty()) return nullptr;
    return json::array({vec3(box.min), vec3(box.max)});
}

json numberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json attributesJson(const std::vector<importers::Hdf5Attribute>& attributes) {
    json out = json::object();
    for (const auto& a : attributes) {
        if (!a.numbers.empty()) {
            if (a.shape.empty() && a.numbers.size() == 1) out[a.name] = numberOrNull(a.numbers[0]);
            else {
                json values = json::array();
                for (const double v : a.numbers) values.push_back(numberOrNull(v));
                out[a.name] = values;
            }
        } else if (a.type == "string") {
            out[a.name] = a.text;
        } else {
            out[a.name] = "(" + a.type + ")";
        }
    }
    return out;
}

void addContents(json& j, const importers::VolumeFileContents& c) {
    if (!c.grids.empty()) {
        json grids = json::array();
        for (const auto& g : c.grids) {
            json e;
            e["name"] = g.name;
            e["type"] = g.valueType;
            e["voxel_size"] = vec3(g.voxelSize);
            e["active_voxels"] = g.activeVoxelCount;
            e["index_bbox"] = json::array({json::array({g.indexBox[0], g.indexBox[1], g.indexBox[2]}),
                                           json::array({g.indexBox[3], g.indexBox[4], g.indexBox[5]})});
            if (g.timeStep >= 0) e["time_step"] = g.timeStep;
            grids.push_back(e);
        }
        j["grids"] = grids;
    }
    if (c.hdf5) {
        json datasets = json::array();
        for (const auto& d : c.hdf5->datasets) {
            json e;
            e["path"] = d.path;
            e["shape"] = d.shape;
            e["type"] = d.type;
            e["layout"] = d.layout;
            if (!d.chunk.empty()) e["chunk"] = d.chunk;
            if (!d.filters.empty()) e["filters"] = d.filters;
            if (!d.attributes.empty()) e["attributes"] = attributesJson(d.attributes);
            datasets.push_back(e);
        }
        j["datasets"] = datasets;
        if (!c.hdf5->series.empty()) {
            json series = json::array();
            for (const auto& s : c.hdf5->series) {
                series.push_back({{"group", s.group}, {"timesteps", s.steps.size()}, {"shape", s.shape}, {"type", s.type},
                                  {"first", s.steps.front()}, {"last", s.steps.back()}});
            }
            j["series"] = series;
        }
        json groups = json::array();
        for (const auto& g : c.hdf5->groups) {
            json e;
            e["path"] = g.path;
            if (!g.attributes.empty()) e["attributes"] = attributesJson(g.attributes);
            groups.push_back(e);
        }
        j["groups"] = groups;
    }
    if (c.mesh) {
        // Meshes: what was resampled, in the source's own coordinates.
        j["cells"] = c.mesh->cells;
        j["points"] = c.mesh->points;
        if (c.mesh->faces) j["faces"] = *c.mesh->faces;
        if (c.mesh->skippedCells) j["skipped_cells"] = c.mesh->skippedCells;
        j["times"] = c.mesh->times;
        json fields = json::array();
        for (const auto& f : c.mesh->fields) fields.push_back({{"name", f.name}, {"class", f.fieldClass}, {"components", f.components}, {"times", f.times}});
        j["fields"] = fields;
        j["bounds"] = boxJson(c.mesh->bounds);
    }
    if (!c.arrays.empty()) {
        json arrays = json::array();
        for (const auto& a : c.arrays) {
            arrays.push_back({{"name", a.name}, {"type", a.type}, {"components", a.components}, {"kind", a.kind}});
        }
        j["arrays"] = arrays;
    }
}

bool acceptsVolume(const fs::path& file) { return importers::findVolumeImporter(file) != nullptr; }

json describeVolume(const fs::path& file, const InfoRequest& request) {
    const importers::VolumeImporter& importer = importers::volumeImporterFor(file);
    const std::string selection = selectionFor(importer, request.selection);
    const importers::VolumeFileContents contents = importer.contents(file);
    json j;
    if (selection.empty() && !contents.hasDefaultVolume) {
        // An HDF5 file with no dataset that reads as a volume by default: its tree is the answer.
        j["kind"] = "hdf5";
        j["format"] = importer.format();
        addContents(j, contents);
        return j;
    }
    const auto volume = importer.read(file, {.grid = selection, .timeStep = std::nullopt, .progress = request.progress});
    j["kind"] = "volume";
    j["format"] = importer.format();
    if (!importer.selector().empty()) {
        std::string chosen = selection;
        if (chosen.empty()) chosen = contents.hdf5 ? contents.hdf5->defaultVolume : volume->name();
        j[std::string(importer.selector())] = chosen;
    }
    j["name"] = volume->name();
    j["dims"] = volume->dims();
    j["spacing"] = vec3(volume->spacing());
    j["origin"] = vec3(volume->origin());
    if (volume->direction() != glm::dmat3(1.0)) {
        const glm::dmat3& d = volume->direction();
        j["direction"] = json::array({vec3(d[0]), vec3(d[1]), vec3(d[2])});
    }
    j["scalar_type"] = scalarTypeName(volume->scalarType());
    const ValueRange range = volume->valueRange();
    j["range"] = range.valid() ? json::array({range.min, range.max}) : json(nullptr);
    j["timesteps"] = volume->timeStepCount();
    if (!volume->times().empty()) j["times"] = volume->times();
    if (!volume->unit().empty()) j["unit"] = volume->unit();
    j["bounds"] = boxJson(volume->buildingBounds());
    addContents(j, contents);
    return j;
}

json describeMesh(const fs::path& file, const InfoRequest& request) {
    if (!request.selection.empty()) throw UsageError("--dataset, --grid and --array apply to volume files");
    const Mesh mesh = importers::loadMesh(file, {.upAxis = std::nullopt, .progress = request.progress});
    json j;
    j["kind"] = "mesh";
    std::string ext = file.extension().string();
    if (!ext.empty()) ext.erase(0, 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    j["format"] = ext;
    j["parts"] = mesh.parts.size();
    j["triangles"] = mesh.triangleCount();
    j["vertices"] = mesh.positions.size();
    j["bounds"] = boxJson(mesh.allBounds());
    j["storeys"] = mesh.storeys();
    return j;
}

json describePoints(const fs::path& file, const InfoRequest& request) {
    if (!request.selection.empty()) throw UsageError("--dataset, --grid and --array apply to volume files");
    return json::parse(importers::pointCloudInfoJson(importers::describePointCloud(file)));
}

/// One kind of file info knows. To add a kind, add its two functions and one line to kKinds.
struct InfoKind {
    /// Cheap check (extension, magic bytes) whether this kind reads @p file; may throw FileError
    /// for a file that claims the kind but is broken.
    bool (*accepts)(const fs::path& file);
    /// The JSON object `bauvox info --json` prints, starting with "kind" and "format".
    json (*describe)(const fs::path& file, const InfoRequest& request);
};

// Order matters: volumes are recognised by their bytes; point clouds go before meshes, since some
// extensions (.ply) can be either.
constexpr InfoKind kKinds[] = {
    {acceptsVolume, describeVolume},
    {importers::hasPointCloudExtension, describePoints},
    {importers::isMeshFile, describeMesh},
};

/// The text form: the JSON object's keys, one a line; lists of objects one entry a line.
void printText(const fs::path& file, const json& j) {
    std::printf("%s\n", file.string().c_str());
    for (const auto& [key, value] : j.items()) {
        if (value.is_array() && !value.empty() && value.front().is_object()) {
            std::printf("  %s (%zu):\n", key.c_str(), value.size());
            for (const json& e : value) {
                std::string line;
                for (const auto& [k, v] : e.items()) {
                    line += (line.empty() ? "" : ", ") + k + " " + (v.is_string() ? v.get<std::string>() : v.dump());
                }
                std::printf("    - %s\n", line.c_str());
            }
        } else {
            std::printf("  %-12s %s\n", (key + ":").c_str(), value.is_string() ? value.get<std::string>().c_str() : value.dump().c_str());
        }
    }
}

}  // namespace

int runInfo(std::vector<std::string> raw) {
    Arguments args(std::move(raw));
    if (args.flag("help")) {
        std::fputs(kInfoHelp, stdout);
        return 0;
    }
    const bool asJson = args.flag("json");
    InfoRequest request;
    request.selection = parseVolumeSelection(args);
    const fs::path file = args.positionals(1, "FILE argument")[0];
    ProgressBar bar(stderr, ProgressBar::interactive(stderr));
    request.progress = bar.callback();
    for (const InfoKind& kind : kKinds) {
        if (!kind.accepts(file)) continue;
        const json j = kind.describe(file, request);
        bar.finish();
        if (asJson) std::printf("%s\n", j.dump().c_str());
        else printText(file, j);
        return 0;
    }
    std::error_code ec;
    if (!fs::exists(file, ec)) throw FileError(file, "no such file");
    throw FileError(file, "not a file bauvox reads (volumes: " + importers::supportedVolumeExtensions() +
                              "; point clouds: .pcd .ply .las .xyz .csv .txt .pts .asc; building models: whatever Assimp reads, e.g. .ifc, .obj, .gltf)");
}

}  // namespace bauvox::app
