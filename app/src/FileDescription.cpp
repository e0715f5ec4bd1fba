// What a file holds, as one JSON object: `bauvox info`'s description (docs/formats.md). The
// importers decide what kind of file it is (importers::classifyFile, the same answer `bauvox
// import` and the viewer get); here each kind is described. Made in the reader process (the job
// `info`, registered here: both the bauvox and the bauvox-reader executables hold it), since
// recognising a file may already open it with a library.

#include "FileDescription.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "Arguments.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/importers/DztFile.hpp"
#include "bauvox/importers/FileKind.hpp"
#include "bauvox/importers/GprMaxFile.hpp"
#include "bauvox/importers/GprSurvey.hpp"
#include "bauvox/importers/IfcModel.hpp"
#include "bauvox/importers/MeshImporter.hpp"
#include "bauvox/importers/PointCloudReader.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/importers/ReaderProtocol.hpp"
#include "bauvox/importers/SensorGrid.hpp"
#include "bauvox/importers/VolumeImporter.hpp"

namespace bauvox::app {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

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
    if (!c.zones.empty()) {
        json zones = json::array();
        for (const auto& z : c.zones) zones.push_back({{"name", z.name}, {"id", z.id}, {"cells", z.cells}});
        j["zones"] = zones;
    }
    if (!c.arrays.empty()) {
        json arrays = json::array();
        for (const auto& a : c.arrays) {
            arrays.push_back({{"name", a.name}, {"type", a.type}, {"components", a.components}, {"kind", a.kind}});
        }
        j["arrays"] = arrays;
    }
}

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

/// The keys every building model has (docs/formats.md).
json meshKeys(const Mesh& mesh, const std::string& format) {
    json j;
    j["kind"] = "mesh";
    j["format"] = format;
    j["parts"] = mesh.parts.size();
    j["triangles"] = mesh.triangleCount();
    j["vertices"] = mesh.positions.size();
    j["bounds"] = boxJson(mesh.allBounds());
    return j;
}

json describeMesh(const fs::path& file, const InfoRequest& request) {
    const Mesh mesh = importers::loadMesh(file, {.upAxis = std::nullopt, .progress = request.progress});
    std::string ext = file.extension().string();
    if (!ext.empty()) ext.erase(0, 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    json j = meshKeys(mesh, ext);
    j["storeys"] = mesh.storeys();
    return j;
}

/// IFC models: the mesh keys plus what the file says about the building (docs/formats.md).
json describeIfc(const fs::path& file, const InfoRequest& request) {
    if (!request.selection.empty()) throw UsageError("--dataset, --grid and --array apply to volume files");
    const importers::IfcModel model = importers::loadIfcModel(file, {.progress = request.progress});
    const Mesh& mesh = model.mesh;
    json j = meshKeys(mesh, "ifc");
    j["schema"] = model.schema;
    j["length_unit"] = model.lengthUnit;
    j["metres_per_unit"] = model.metresPerUnit;
    json storeys = json::array(), elevations = json::array();
    for (const importers::IfcStorey& s : model.storeys) {
        storeys.push_back(s.name);
        elevations.push_back(numberOrNull(s.elevation));
    }
    j["storeys"] = storeys;
    j["storey_elevations"] = elevations;
    json classes = json::object();
    for (const MeshPart& p : mesh.parts) classes[p.type] = classes.value(p.type, 0) + 1;
    j["classes"] = classes;
    json spaces = json::array();
    for (std::size_t i = 0; i < mesh.parts.size(); ++i) {
        const MeshPart& p = mesh.parts[i];
        if (!p.isRoom()) continue;
        spaces.push_back({{"name", p.name}, {"long_name", p.longName}, {"storey", p.storey}, {"bounds", boxJson(mesh.partBounds(i))}});
    }
    j["spaces"] = spaces;
    // Recorded, not applied: the model's coordinates are the file's own frame (docs/formats.md).
    const importers::IfcGeoreference& g = model.georeference;
    json geo = {{"true_north_deg", g.trueNorthDegrees ? json(*g.trueNorthDegrees) : json()},
                {"latitude", g.latitude ? json(*g.latitude) : json()},
                {"longitude", g.longitude ? json(*g.longitude) : json()},
                {"elevation", g.elevation ? json(*g.elevation) : json()},
                {"map_conversion", json()}};
    if (const auto& m = g.mapConversion) {
        geo["map_conversion"] = {{"eastings", m->eastings}, {"northings", m->northings}, {"orthogonal_height", m->orthogonalHeight},
                                 {"x_axis_rotation_deg", m->xAxisRotationDegrees}, {"scale", m->scale},
                                 {"target_crs", m->targetCrs.empty() ? json() : json(m->targetCrs)}};
    }
    j["georeference"] = geo;
    j["failed_products"] = model.failedProducts;
    if (model.messageCount > 0) {
        // The reasons go to stderr, so --json stays one object on stdout.
        std::fprintf(stderr, "bauvox: warning: %s: IFC++ reported %zu problems; the first:\n", file.string().c_str(),
                     model.messageCount);
        for (std::size_t i = 0; i < model.messages.size() && i < 5; ++i) std::fprintf(stderr, "  %s\n", model.messages[i].c_str());
    }
    return j;
}

json describePoints(const fs::path& file) {
    return json::parse(importers::pointCloudInfoJson(importers::describePointCloud(file)));
}

json describeDzt(const fs::path& file) {
    const importers::DztHeader h = importers::readDztHeader(file);
    const std::vector<std::uint64_t> marks = importers::readDztMarks(file, h);
    json j;
    j["kind"] = "gpr-profile";
    j["format"] = "dzt";
    j["samples"] = h.samplesPerTrace;
    j["bits"] = h.bitsPerSample;
    j["channels"] = h.channels;
    j["traces"] = h.traceCount;
    j["time_window_ns"] = h.rangeNs;
    j["sample_interval_ns"] = h.rangeNs / static_cast<double>(h.samplesPerTrace);
    j["position_ns"] = h.positionNs;
    j["scans_per_second"] = h.scansPerSecond;
    j["scans_per_metre"] = h.scansPerMetre;
    j["trace_spacing"] = h.scansPerMetre > 0.0 ? json(1.0 / h.scansPerMetre) : json(nullptr);
    j["length"] = h.scansPerMetre > 0.0 ? json(static_cast<double>(h.traceCount - 1) / h.scansPerMetre) : json(nullptr);
    j["metres_per_mark"] = h.metresPerMark;
    j["relative_permittivity"] = h.relativePermittivity > 0.0 ? json(h.relativePermittivity) : json(nullptr);
    if (h.relativePermittivity > 0.0) {
        const double velocity = importers::velocityFromPermittivity(h.relativePermittivity);
        j["velocity"] = velocity;
        j["depth_window"] = velocity * h.rangeNs / 2.0;
    }
    j["antennas"] = h.antennas;
    j["created"] = h.created.empty() ? json(nullptr) : json(h.created);
    j["marks"] = marks.size();
    j["mark_traces"] = marks;
    j["data_offset"] = h.dataOffset;
    return j;
}

json describeGprMax(const fs::path& file) {
    const importers::GprMaxContents c = importers::readGprMaxContents(file);
    json j;
    j["kind"] = "gpr-profile";
    j["format"] = "gprmax";
    j["version"] = c.version.empty() ? json(nullptr) : json(c.version);
    j["iterations"] = c.iterations;
    j["dt_s"] = c.dtSeconds;
    j["sample_interval_ns"] = c.dtSeconds * 1e9;
    j["time_window_ns"] = c.dtSeconds * 1e9 * static_cast<double>(c.iterations);
    j["cell_size"] = json::array({c.cellSize[0], c.cellSize[1], c.cellSize[2]});
    j["cells"] = json::array({std::llround(c.cells[0]), std::llround(c.cells[1]), std::llround(c.cells[2])});
    j["trace_spacing"] = c.traceSpacing > 0.0 ? json(c.traceSpacing) : json(nullptr);
    json receivers = json::array();
    for (const importers::GprMaxReceiver& rx : c.receivers) {
        json e;
        e["name"] = rx.name;
        e["position"] = rx.position ? json::array({(*rx.position)[0], (*rx.position)[1], (*rx.position)[2]}) : json(nullptr);
        json components = json::array();
        for (const importers::GprMaxComponent& component : rx.components) components.push_back(component.name);
        e["components"] = components;
        // gprMax writes every component of a receiver with one shape.
        e["samples"] = rx.components.empty() ? 0 : rx.components.front().samples;
        e["traces"] = rx.components.empty() ? 0 : rx.components.front().traces;
        receivers.push_back(e);
    }
    j["receivers"] = receivers;
    return j;
}

json describeSurvey(const fs::path& file) {
    const importers::GprSurvey survey = importers::readGprSurvey(file);
    std::vector<importers::GprLineShape> shapes;
    for (const importers::GprLine& line : survey.lines) shapes.push_back(importers::readGprLineShape(line));
    const importers::GprGridPlan plan = importers::planGprGrid(survey, shapes);
    json j;
    j["kind"] = "gpr-survey";
    j["format"] = "survey-json";
    j["name"] = survey.name;
    j["velocity"] = plan.velocity;
    json lines = json::array();
    for (std::size_t i = 0; i < survey.lines.size(); ++i) {
        const importers::GprLine& line = survey.lines[i];
        json e;
        e["file"] = line.file.string();
        e["start"] = vec3(line.start);
        e["end"] = vec3(line.end);
        e["traces"] = shapes[i].traceCount;
        e["samples"] = shapes[i].samplesPerTrace;
        e["sample_interval_ns"] = shapes[i].sampleIntervalNs;
        e["track"] = line.trackFile.empty() ? json(nullptr) : json(line.trackFile.string());
        e["track_marks"] = line.track.size();
        lines.push_back(e);
    }
    // The direction of each line, from the plan (sorted there by direction and position).
    for (const importers::GprPlacedLine& placed : plan.lines) lines[placed.line]["set"] = importers::gprLineSetName(placed.set);
    j["lines"] = lines;
    j["line_spacing"] = plan.lineSpacing;
    j["line_sets"] = {{"along", plan.alongLines}, {"across", plan.acrossLines}};
    j["across_line_spacing"] = plan.acrossLineSpacing;
    j["combine"] = importers::gprCombineName(plan.combine);
    j["coverage"] = {{"columns", plan.coverage.columns}, {"along", plan.coverage.along}, {"across", plan.coverage.across},
                     {"both", plan.coverage.both}, {"used", plan.coverage.used}};
    j["dims"] = plan.dims;
    j["spacing"] = vec3(plan.spacing);
    j["origin"] = vec3(plan.origin);
    // + 0.0: the cross products leave -0.0 where the frame is axis-aligned.
    j["direction"] = json::array({vec3(plan.direction[0] + 0.0), vec3(plan.direction[1] + 0.0), vec3(plan.direction[2] + 0.0)});
    j["extent"] = vec3(plan.spacing * glm::dvec3(plan.dims[0] - 1, plan.dims[1] - 1, plan.dims[2] - 1));
    return j;
}

/// The description of @p file, of kind @p kind. Volume options ask for a file that is also a
/// volume (gprMax output is HDF5) as that volume.
json describeFileHere(const fs::path& file, const importers::FileKind& kind, const InfoRequest& request) {
    using importers::FileKindId;
    if (!request.selection.empty()) {
        if (!kind.allows(importers::FileUse::Volume)) {
            throw UsageError("--dataset, --grid and --array apply to volume files; " + file.string() + " is a " + std::string(kind.label));
        }
        return describeVolume(file, request);
    }
    switch (kind.id) {
        case FileKindId::GprSurvey: return describeSurvey(file);
        case FileKindId::GprMax: return describeGprMax(file);
        case FileKindId::Dzt: return describeDzt(file);
        case FileKindId::Volume: return describeVolume(file, request);
        case FileKindId::SensorGrid:
            return json::parse(importers::sensorGridInfoJson(importers::describeSensorGrid(importers::readSensorGrid(file))));
        case FileKindId::PointCloud: return describePoints(file);
        case FileKindId::PlyMesh: return describeMesh(file, request);
        case FileKindId::BuildingModel: return importers::isIfcFile(file) ? describeIfc(file, request) : describeMesh(file, request);
    }
    throw std::logic_error("describeFile: unhandled file kind");
}

/// The reader-process job `info`: the whole description (the classification included: recognising
/// a file may open it with a library) is made in the child; the JSON text comes back.
void infoJob(const fs::path& file, importers::reader::MessageReader& request, importers::reader::ReaderChannel& reply) {
    InfoRequest info;
    info.selection.option = request.text();
    info.selection.value = request.text();
    info.progress = reply.progressCallback();
    reply.library(importers::reader::libraryFor(file));
    importers::reader::MessageWriter out;
    try {
        const json j = describeFileHere(file, importers::fileKindOf(file), info);
        out.flag(true);
        // CBOR keeps a file's names byte for byte (JSON text would replace bytes that are not
        // UTF-8 before printText could escape them).
        const std::vector<std::uint8_t> cbor = json::to_cbor(j);
        out.text(std::string_view(reinterpret_cast<const char*>(cbor.data()), cbor.size()));
    } catch (const UsageError& e) {
        out.flag(false);
        out.text(e.what());
    }
    reply.result(out);
}

const bool kInfoJobRegistered = [] {
    importers::reader::registerReaderJob("info", &infoJob);
    return true;
}();

}  // namespace

json describeFile(const fs::path& file, const InfoRequest& request) {
    if (!importers::readsInReaderProcess()) return describeFileHere(file, importers::fileKindOf(file), request);
    importers::reader::MessageWriter out;
    out.text(request.selection.option);
    out.text(request.selection.value);
    json j;
    importers::reader::runReaderJob(file, "info", out, request.progress, [&](importers::reader::ReplyStream& reply) {
        const bool described = reply.header().flag();
        const std::string text = reply.header().text();
        if (!described) throw UsageError(text);
        try {
            j = json::from_cbor(text);
        } catch (const json::exception&) {
            throw importers::reader::MalformedMessage();
        }
    });
    return j;
}

}  // namespace bauvox::app
