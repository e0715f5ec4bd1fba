#include "ReaderJobs.hpp"

#include <algorithm>
#include <array>
#include <span>
#include <utility>
#include <vector>

#include "bauvox/core/Error.hpp"
#include "bauvox/importers/FileKind.hpp"
#include "bauvox/importers/IfcModel.hpp"
#include "bauvox/importers/VolumeReader.hpp"

namespace bauvox::importers::detail {

namespace fs = std::filesystem;
using reader::readVolumeHeader;
using reader::runReaderJob;
using reader::writeVolumeHeader;

void sendVolume(ReaderChannel& reply, const Volume& volume, const MessageWriter& lead) {
    MessageWriter header;
    header.raw(lead.bytes().data(), lead.bytes().size());
    writeVolumeHeader(header, volume);
    reply.result(header);
    for (std::size_t s = 0; s < volume.timeStepCount(); ++s) reply.bulk(volume.bytes(s));
}

std::shared_ptr<Volume> receiveVolume(ReplyStream& reply) {
    std::shared_ptr<Volume> volume = readVolumeHeader(reply.header());
    for (std::size_t s = 0; s < volume->timeStepCount(); ++s) reply.bulk(volume->mutableBytes(s));
    return volume;
}

void sendBricks(ReaderChannel& reply, const BrickedVolume& bricks, const MessageWriter& lead) {
    MessageWriter header;
    header.raw(lead.bytes().data(), lead.bytes().size());
    for (const std::uint64_t d : bricks.dims()) header.u64(d);
    header.u8(static_cast<std::uint8_t>(bricks.scalarType()));
    reader::writeGridPlacement(header, bricks);
    header.u64(bricks.uniformValueCount());
    for (std::uint32_t u = 0; u < bricks.uniformValueCount(); ++u) {
        const auto value = bricks.uniformValueBytes(u);
        header.raw(value.data(), value.size());
    }
    header.u64(bricks.storedBrickCount());
    reply.result(header);
    reply.bulk(std::as_bytes(bricks.pageTable()));
    for (std::uint32_t k = 0; k < bricks.storedBrickCount(); ++k) reply.bulk(bricks.storedBrick(k));
}

std::shared_ptr<BrickedVolume> receiveBricks(ReplyStream& reply) {
    MessageReader& in = reply.header();
    Dims3 dims{};
    for (std::uint64_t& d : dims) d = in.u64();
    const std::uint8_t type = in.u8();
    if (type > static_cast<std::uint8_t>(ScalarType::Float64)) throw reader::MalformedMessage();
    // The constructor checks the page table against this process's cap before allocating it.
    auto bricks = std::make_shared<BrickedVolume>(dims, static_cast<ScalarType>(type));
    reader::readGridPlacement(in, *bricks);
    const std::size_t valueSize = scalarSize(static_cast<ScalarType>(type));
    std::vector<std::byte> uniformValues(static_cast<std::size_t>(in.count(valueSize)) * valueSize);
    in.raw(uniformValues.data(), uniformValues.size());
    const std::uint64_t stored = in.u64();
    const std::uint64_t brickCount = bricks->pageTable().size();
    if (stored > brickCount) throw reader::MalformedMessage();
    std::vector<std::uint32_t> table(static_cast<std::size_t>(brickCount));
    reply.bulk(std::as_writable_bytes(std::span(table)));
    // Where each stored brick goes (each stored index exactly once), and the uniform bricks at once.
    constexpr std::uint64_t kNowhere = ~std::uint64_t{0};
    std::vector<std::uint64_t> placeOf(static_cast<std::size_t>(stored), kNowhere);
    const Dims3& grid = bricks->brickGrid();
    const auto brickAt = [&](std::uint64_t i) { return std::array<std::uint64_t, 3>{i % grid[0], i / grid[0] % grid[1], i / (grid[0] * grid[1])}; };
    for (std::uint64_t i = 0; i < brickCount; ++i) {
        const std::uint32_t entry = table[static_cast<std::size_t>(i)];
        if (BrickedVolume::isStored(entry)) {
            if (entry >= stored || placeOf[entry] != kNowhere) throw reader::MalformedMessage();
            placeOf[entry] = i;
            continue;
        }
        const std::uint32_t u = entry & ~BrickedVolume::kUniformBrick;
        if (static_cast<std::size_t>(u) * valueSize >= uniformValues.size()) throw reader::MalformedMessage();
        const auto b = brickAt(i);
        bricks->setUniformBrick(b[0], b[1], b[2], std::span<const std::byte>(uniformValues).subspan(u * valueSize, valueSize));
    }
    if (std::find(placeOf.begin(), placeOf.end(), kNowhere) != placeOf.end()) throw reader::MalformedMessage();
    std::vector<std::byte> brick(bricks->storedBrickBytes());
    for (std::uint64_t k = 0; k < stored; ++k) {
        reply.bulk(brick);
        const auto b = brickAt(placeOf[static_cast<std::size_t>(k)]);
        bricks->setBrick(b[0], b[1], b[2], brick);  // checks the cap before storing
    }
    return bricks;
}

namespace {

void writeVdbOptions(MessageWriter& out, const VdbReadOptions& o) {
    out.text(o.grid);
    out.flag(o.timeStep.has_value());
    out.u64(o.timeStep.value_or(0));
}

VdbReadOptions readVdbOptions(MessageReader& in) {
    VdbReadOptions o;
    o.grid = in.text();
    const bool hasStep = in.flag();
    const std::uint64_t step = in.u64();
    if (hasStep) o.timeStep = static_cast<std::size_t>(step);
    return o;
}

void vdbLayerGridJob(const fs::path& file, MessageReader& request, ReaderChannel& reply) {
    VdbReadOptions options = readVdbOptions(request);
    reply.library("the OpenVDB library");
    options.progress = reply.progressCallback();
    // The child looks at the grid's shape and reads it as the rule says: one process, one open.
    const LayerGrid grid = readVdbLayerGrid(file, options);
    MessageWriter lead;
    lead.flag(grid.bricks != nullptr);
    if (grid.bricks) sendBricks(reply, *grid.bricks, lead);
    else sendVolume(reply, *grid.volume, lead);
}

std::string libraryOf(const VolumeImporter& importer) {
    if (!importer.library().empty()) return std::string(importer.library());
    return "bauvox's " + std::string(importer.displayName()) + " reader";
}

// --- volume ----------------------------------------------------------------------------------

void writeOptionalBox(MessageWriter& out, const std::optional<Box3>& box) {
    out.flag(box.has_value());
    if (box) {
        out.vec3(box->min);
        out.vec3(box->max);
    }
}

std::optional<Box3> readOptionalBox(MessageReader& in) {
    if (!in.flag()) return std::nullopt;
    Box3 box;
    box.min = in.vec3();
    box.max = in.vec3();
    return box;
}

void writeVolumeOptions(MessageWriter& out, const VolumeReadOptions& o) {
    out.text(o.grid);
    out.flag(o.timeStep.has_value());
    out.u64(o.timeStep.value_or(0));
    out.f64(o.spacing);
    out.text(o.interpolation);
    writeOptionalBox(out, o.box);
    out.u64(o.zones.size());
    for (const std::string& zone : o.zones) out.text(zone);
}

VolumeReadOptions readVolumeOptions(MessageReader& in) {
    VolumeReadOptions o;
    o.grid = in.text();
    const bool hasStep = in.flag();
    const std::uint64_t step = in.u64();
    if (hasStep) o.timeStep = static_cast<std::size_t>(step);
    o.spacing = in.f64();
    o.interpolation = in.text();
    o.box = readOptionalBox(in);
    o.zones.resize(static_cast<std::size_t>(in.count(8)));
    for (std::string& zone : o.zones) zone = in.text();
    return o;
}

void volumeJob(const fs::path& file, MessageReader& request, ReaderChannel& reply) {
    VolumeReadOptions options = readVolumeOptions(request);
    // Classifying may open the file with a library too (Fluent CFF is recognised inside HDF5).
    reply.library(libraryOf(volumeImporterFor(file)));
    options.progress = reply.progressCallback();
    const auto volume = readVolume(file, options);
    sendVolume(reply, *volume, {});
}

// --- measurement -------------------------------------------------------------------------------

void writeMeasurementOptions(MessageWriter& out, const MeasurementImportOptions& o) {
    out.u64(o.columns.size());
    for (const std::string& c : o.columns) out.text(c);
    const ResampleOptions& r = o.resample;
    out.text(r.field);
    out.f64(r.voxelSize);
    out.f64(r.radius);
    out.u8(static_cast<std::uint8_t>(r.kernel));
    out.f64(r.shepardPower);
    out.f64(r.gaussianSigma);
    out.u64(r.maxAutoVoxels);
    writeOptionalBox(out, r.box);
    out.u64(r.threads);
    out.optionalF64(o.velocity);
    out.optionalF64(o.relativePermittivity);
    const GprProcessing& p = o.processing;
    out.flag(p.timeZero);
    out.optionalF64(p.timeZeroNs);
    out.flag(p.dewow);
    out.f64(p.dewowWindowNs);
    out.flag(p.backgroundRemoval);
    out.u8(static_cast<std::uint8_t>(p.gain));
    out.f64(p.gainExponent);
    out.f64(p.agcWindowNs);
    out.flag(p.migration);
    out.f64(p.migrationApertureM);
    out.flag(p.envelope);
}

MeasurementImportOptions readMeasurementOptions(MessageReader& in) {
    MeasurementImportOptions o;
    o.columns.resize(static_cast<std::size_t>(in.count(sizeof(std::uint64_t))));
    for (std::string& c : o.columns) c = in.text();
    ResampleOptions& r = o.resample;
    r.field = in.text();
    r.voxelSize = in.f64();
    r.radius = in.f64();
    const std::uint8_t kernel = in.u8();
    r.kernel = kernel == static_cast<std::uint8_t>(ResampleKernel::Gaussian) ? ResampleKernel::Gaussian : ResampleKernel::Shepard;
    r.shepardPower = in.f64();
    r.gaussianSigma = in.f64();
    r.maxAutoVoxels = in.u64();
    r.box = readOptionalBox(in);
    r.threads = static_cast<unsigned>(in.u64());
    o.velocity = in.optionalF64();
    o.relativePermittivity = in.optionalF64();
    GprProcessing& p = o.processing;
    p.timeZero = in.flag();
    p.timeZeroNs = in.optionalF64();
    p.dewow = in.flag();
    p.dewowWindowNs = in.f64();
    p.backgroundRemoval = in.flag();
    const std::uint8_t gain = in.u8();
    p.gain = gain == static_cast<std::uint8_t>(GprGain::Agc) ? GprGain::Agc : gain == static_cast<std::uint8_t>(GprGain::Power) ? GprGain::Power : GprGain::None;
    p.gainExponent = in.f64();
    p.agcWindowNs = in.f64();
    p.migration = in.flag();
    p.migrationApertureM = in.f64();
    p.envelope = in.flag();
    return o;
}

void measurementJob(const fs::path& file, MessageReader& request, ReaderChannel& reply) {
    MeasurementImportOptions options = readMeasurementOptions(request);
    reply.library(fileKindOf(file).id == FileKindId::PlyMesh ? "bauvox's point cloud reader" : reader::libraryFor(file));
    options.progress = reply.progressCallback();
    const MeasurementImport imported = importMeasurement(file, options);
    MessageWriter report;
    report.u64(imported.report.size());
    for (const std::string& line : imported.report) report.text(line);
    sendVolume(reply, *imported.volume, report);
}

// --- mesh --------------------------------------------------------------------------------------

template <class T> void writeVector(MessageWriter& out, const std::vector<T>& v) {
    out.u64(v.size());
    out.raw(v.data(), v.size() * sizeof(T));
}

template <class T> void readVector(MessageReader& in, std::vector<T>& v) {
    v.resize(static_cast<std::size_t>(in.count(sizeof(T))));
    in.raw(v.data(), v.size() * sizeof(T));
}

void writeSets(MessageWriter& out, const std::vector<MeshPropertySet>& sets) {
    out.u64(sets.size());
    for (const MeshPropertySet& s : sets) {
        out.text(s.name);
        out.u64(s.properties.size());
        for (const MeshProperty& p : s.properties) {
            out.text(p.name);
            out.text(p.value);
            out.text(p.unit);
        }
    }
}

void readSets(MessageReader& in, std::vector<MeshPropertySet>& sets) {
    sets.resize(static_cast<std::size_t>(in.count(16)));
    for (MeshPropertySet& s : sets) {
        s.name = in.text();
        s.properties.resize(static_cast<std::size_t>(in.count(24)));
        for (MeshProperty& p : s.properties) {
            p.name = in.text();
            p.value = in.text();
            p.unit = in.text();
        }
    }
}

void writeMesh(MessageWriter& out, const Mesh& m) {
    writeVector(out, m.positions);
    writeVector(out, m.normals);
    writeVector(out, m.colours);
    writeVector(out, m.indices);
    out.u64(m.parts.size());
    for (const MeshPart& p : m.parts) {
        out.text(p.name);
        out.text(p.type);
        out.text(p.storey);
        out.text(p.building);
        out.text(p.site);
        out.text(p.project);
        out.text(p.id);
        out.raw(&p.colour, sizeof p.colour);
        out.u64(p.firstIndex);
        out.u64(p.indexCount);
        out.flag(p.visible);
        out.text(p.objectType);
        out.text(p.predefinedType);
        out.text(p.longName);
        out.u64(p.materials.size());
        for (const std::string& material : p.materials) out.text(material);
        writeSets(out, p.propertySets);
        writeSets(out, p.quantitySets);
    }
}

Mesh readMesh(MessageReader& in) {
    Mesh m;
    readVector(in, m.positions);
    readVector(in, m.normals);
    readVector(in, m.colours);
    readVector(in, m.indices);
    m.parts.resize(static_cast<std::size_t>(in.count(64)));
    for (MeshPart& p : m.parts) {
        p.name = in.text();
        p.type = in.text();
        p.storey = in.text();
        p.building = in.text();
        p.site = in.text();
        p.project = in.text();
        p.id = in.text();
        in.raw(&p.colour, sizeof p.colour);
        p.firstIndex = static_cast<std::uint32_t>(in.u64());
        p.indexCount = static_cast<std::uint32_t>(in.u64());
        p.visible = in.flag();
        p.objectType = in.text();
        p.predefinedType = in.text();
        p.longName = in.text();
        p.materials.resize(static_cast<std::size_t>(in.count(8)));
        for (std::string& material : p.materials) material = in.text();
        readSets(in, p.propertySets);
        readSets(in, p.quantitySets);
    }
    // The same checks a freshly loaded mesh passes (indices in range, parts inside the indices).
    m.validate();
    return m;
}

void meshJob(const fs::path& file, MessageReader& request, ReaderChannel& reply) {
    MeshImportOptions options;
    const std::uint8_t up = request.u8();
    if (up == 1) options.upAxis = UpAxis::Z;
    if (up == 2) options.upAxis = UpAxis::Y;
    reply.library(isIfcFile(file) ? "the IFC++ library" : "the Assimp library");
    options.progress = reply.progressCallback();
    const Mesh mesh = loadMesh(file, options);
    MessageWriter out;
    writeMesh(out, mesh);
    reply.result(out);
}

// --- unstructured mesh (VTK, OpenFOAM, series) ----------------------------------------------------

void unstructuredMeshJob(const fs::path& file, MessageReader& request, ReaderChannel& reply) {
    const std::uint8_t format = request.u8();
    if (format > static_cast<std::uint8_t>(kLastVtkMeshFormat)) throw reader::MalformedMessage();
    UnstructuredReadOptions options;
    const bool hasStep = request.flag();
    const std::uint64_t step = request.u64();
    if (hasStep) options.timeStep = static_cast<std::size_t>(step);
    reply.library("the VTK library");
    options.progress = reply.progressCallback();
    // Inside the reader process readVtkMesh reads directly.
    reader::sendUnstructuredMesh(reply, readVtkMesh(file, static_cast<VtkMeshFormat>(format), options));
}

}  // namespace

std::shared_ptr<Volume> readVolumeInReader(const fs::path& file, const VolumeReadOptions& options) {
    MessageWriter request;
    writeVolumeOptions(request, options);
    std::shared_ptr<Volume> volume;
    runReaderJob(file, "volume", request, options.progress, [&](ReplyStream& reply) { volume = receiveVolume(reply); });
    reportProgress(options.progress, 1.0, "reading");
    return volume;
}

MeasurementImport importMeasurementInReader(const fs::path& file, const MeasurementImportOptions& options) {
    MessageWriter request;
    writeMeasurementOptions(request, options);
    MeasurementImport imported;
    runReaderJob(file, "measurement", request, options.progress, [&](ReplyStream& reply) {
        MessageReader& in = reply.header();
        imported.report.resize(static_cast<std::size_t>(in.count(sizeof(std::uint64_t))));
        for (std::string& line : imported.report) line = in.text();
        imported.volume = receiveVolume(reply);
    });
    return imported;
}

Mesh loadMeshInReader(const fs::path& file, const MeshImportOptions& options) {
    MessageWriter request;
    request.u8(!options.upAxis ? 0 : *options.upAxis == UpAxis::Z ? 1 : 2);
    Mesh mesh;
    runReaderJob(file, "mesh", request, options.progress, [&](ReplyStream& reply) { mesh = readMesh(reply.header()); });
    return mesh;
}

UnstructuredMesh readVtkMeshInReader(const fs::path& file, VtkMeshFormat format, const UnstructuredReadOptions& options) {
    MessageWriter request;
    request.u8(static_cast<std::uint8_t>(format));
    request.flag(options.timeStep.has_value());
    request.u64(options.timeStep.value_or(0));
    UnstructuredMesh mesh;
    runReaderJob(file, "unstructured-mesh", request, options.progress, [&](ReplyStream& reply) { mesh = reader::receiveUnstructuredMesh(reply); });
    // The same checks a freshly read mesh passed in the child (ids in range, field lengths).
    if (const auto problem = mesh.validate()) throw FileError(file, "the reader process sent an inconsistent mesh: " + *problem);
    reportProgress(options.progress, 1.0, "reading");
    return mesh;
}

LayerGrid readVdbLayerGridInReader(const fs::path& file, const VdbReadOptions& options) {
    MessageWriter request;
    writeVdbOptions(request, options);
    LayerGrid grid;
    runReaderJob(file, "vdb-layer-grid", request, options.progress, [&](ReplyStream& reply) {
        if (reply.header().flag()) grid.bricks = receiveBricks(reply);
        else grid.volume = receiveVolume(reply);
    });
    reportProgress(options.progress, 1.0, "reading");
    return grid;
}

void addImporterJobs(std::map<std::string, ReaderJob, std::less<>>& table) {
    table.emplace("vdb-layer-grid", &vdbLayerGridJob);
    table.emplace("volume", &volumeJob);
    table.emplace("measurement", &measurementJob);
    table.emplace("mesh", &meshJob);
    table.emplace("unstructured-mesh", &unstructuredMeshJob);
    table.emplace("survey", &surveyJob);
}

}  // namespace bauvox::importers::detail

namespace bauvox::importers::reader {

namespace fs = std::filesystem;

std::string libraryFor(const fs::path& file) {
    const FileKind& kind = importers::fileKindOf(file);
    switch (kind.id) {
        case FileKindId::Volume: return detail::libraryOf(volumeImporterFor(file));
        case FileKindId::GprMax: return "the HDF5 library";
        case FileKindId::GprSurvey: return "bauvox's georadar readers (HDF5 for gprMax lines)";
        case FileKindId::Dzt: return "bauvox's DZT reader";
        case FileKindId::SensorGrid: return "bauvox's sensor-grid reader";
        case FileKindId::PointCloud: return "bauvox's point cloud reader";
        case FileKindId::PlyMesh:
        case FileKindId::BuildingModel: return isIfcFile(file) ? "the IFC++ library" : "the Assimp library";
    }
    return "the file's reader";
}

}  // namespace bauvox::importers::reader
