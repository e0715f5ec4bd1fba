#include "bauvox/importers/ReaderProtocol.hpp"

#include <cstring>
#include <span>
#include <utility>
#include <vector>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/SizeLimits.hpp"

namespace bauvox::importers::reader {

namespace {
[[noreturn]] void malformed() { throw MalformedMessage(); }
}  // namespace

void MessageReader::raw(void* out, std::size_t n) {
    if (n > data_.size() - at_) malformed();
    if (n > 0) std::memcpy(out, data_.data() + at_, n);
    at_ += n;
}

std::uint8_t MessageReader::u8() {
    std::uint8_t v = 0;
    raw(&v, 1);
    return v;
}

std::uint64_t MessageReader::u64() {
    std::uint64_t v = 0;
    raw(&v, sizeof v);
    return v;
}

double MessageReader::f64() {
    double v = 0;
    raw(&v, sizeof v);
    return v;
}

bool MessageReader::flag() {
    const std::uint8_t v = u8();
    if (v > 1) malformed();
    return v == 1;
}

std::uint64_t MessageReader::count(std::size_t itemBytes) {
    const std::uint64_t n = u64();
    if (itemBytes > 0 && n > (data_.size() - at_) / itemBytes) malformed();
    return n;
}

std::string MessageReader::text() {
    const std::uint64_t n = count(1);
    std::string s(static_cast<std::size_t>(n), '\0');
    raw(s.data(), s.size());
    return s;
}

glm::dvec3 MessageReader::vec3() {
    glm::dvec3 v;
    raw(&v, sizeof v);
    return v;
}

glm::dmat3 MessageReader::mat3() {
    glm::dmat3 m;
    raw(&m, sizeof m);
    return m;
}

glm::dmat4 MessageReader::mat4() {
    glm::dmat4 m;
    raw(&m, sizeof m);
    return m;
}

std::optional<double> MessageReader::optionalF64() {
    if (!flag()) return std::nullopt;
    return f64();
}

namespace {

template <class Grid> void writePlacementOf(MessageWriter& out, const Grid& g) {
    out.text(g.name());
    out.text(g.unit());
    out.vec3(g.spacing());
    out.vec3(g.origin());
    out.mat3(g.direction());
    out.mat4(g.localToBuilding());
}

template <class Grid> void readPlacementInto(MessageReader& in, Grid& g) {
    g.setName(in.text());
    g.setUnit(in.text());
    g.setSpacing(in.vec3());
    g.setOrigin(in.vec3());
    g.setDirection(in.mat3());
    g.setLocalToBuilding(in.mat4());
}

}  // namespace

void writeGridPlacement(MessageWriter& out, const Volume& volume) { writePlacementOf(out, volume); }
void writeGridPlacement(MessageWriter& out, const BrickedVolume& bricks) { writePlacementOf(out, bricks); }
void readGridPlacement(MessageReader& in, Volume& volume) { readPlacementInto(in, volume); }
void readGridPlacement(MessageReader& in, BrickedVolume& bricks) { readPlacementInto(in, bricks); }

void writeVolumeHeader(MessageWriter& out, const Volume& v) {
    for (const std::uint64_t d : v.dims()) out.u64(d);
    out.u8(static_cast<std::uint8_t>(v.scalarType()));
    out.u64(v.timeStepCount());
    out.u64(v.times().size());
    for (const double t : v.times()) out.f64(t);
    writeGridPlacement(out, v);
}

std::shared_ptr<Volume> readVolumeHeader(MessageReader& in) {
    Dims3 dims{};
    for (std::uint64_t& d : dims) d = in.u64();
    const std::uint8_t type = in.u8();
    if (type > static_cast<std::uint8_t>(ScalarType::Float64)) malformed();
    const std::uint64_t steps = in.u64();
    std::vector<double> times(static_cast<std::size_t>(in.count(sizeof(double))));
    for (double& t : times) t = in.f64();
    if (steps == 0 || steps > (std::uint64_t{1} << 32)) malformed();
    // The constructor checks the byte count against this process's cap before allocating.
    auto volume = std::make_shared<Volume>(dims, static_cast<ScalarType>(type), static_cast<std::size_t>(steps));
    volume->setTimes(std::move(times));
    readGridPlacement(in, *volume);
    return volume;
}

namespace {

/// Calls @p f on each array of @p mesh in the order they travel (const or not, for both ends).
template <class Mesh, class F> void forEachMeshArray(Mesh& mesh, F&& f) {
    f(mesh.points);
    f(mesh.shapes);
    f(mesh.cellOffsets);
    f(mesh.cellPoints);
    f(mesh.polyFaceOffsets);
    f(mesh.polyFaces);
    f(mesh.faceOffsets);
    f(mesh.facePoints);
    for (auto& field : mesh.fields) {
        for (auto& step : field.steps) f(step);
    }
}

template <class T> std::span<const std::byte> bytesOf(const std::vector<T>& v) { return std::as_bytes(std::span(v)); }
template <class T> std::span<std::byte> bytesOf(std::vector<T>& v) { return std::as_writable_bytes(std::span(v)); }

/// More fields or steps than any file has: a damaged message.
constexpr std::uint64_t kMaxMeshFields = 1u << 16;

}  // namespace

void sendUnstructuredMesh(ReaderChannel& reply, const UnstructuredMesh& mesh) {
    MessageWriter out;
    out.u64(mesh.times.size());
    for (const double t : mesh.times) out.f64(t);
    out.u64(mesh.skippedCells);
    out.u64(mesh.fields.size());
    for (const UnstructuredField& f : mesh.fields) {
        out.text(f.name);
        out.u8(static_cast<std::uint8_t>(f.location));
        out.u64(static_cast<std::uint64_t>(f.components));
        out.u64(f.steps.size());
    }
    forEachMeshArray(mesh, [&](const auto& array) { out.u64(array.size()); });
    reply.result(out);
    forEachMeshArray(mesh, [&](const auto& array) { reply.bulk(bytesOf(array)); });
}

UnstructuredMesh receiveUnstructuredMesh(ReplyStream& reply) {
    MessageReader& in = reply.header();
    UnstructuredMesh mesh;
    mesh.times.resize(static_cast<std::size_t>(in.count(sizeof(double))));
    for (double& t : mesh.times) t = in.f64();
    mesh.skippedCells = in.u64();
    const std::uint64_t fields = in.count(8 + 1 + 8 + 8);
    if (fields > kMaxMeshFields) malformed();
    mesh.fields.resize(static_cast<std::size_t>(fields));
    for (UnstructuredField& f : mesh.fields) {
        f.name = in.text();
        const std::uint8_t location = in.u8();
        if (location > static_cast<std::uint8_t>(FieldLocation::Cell)) malformed();
        f.location = static_cast<FieldLocation>(location);
        const std::uint64_t components = in.u64();
        if (components < 1 || components > 1024) malformed();
        f.components = static_cast<int>(components);
        const std::uint64_t steps = in.u64();
        if (steps > mesh.times.size()) malformed();
        f.steps.resize(static_cast<std::size_t>(steps));
    }
    // Every length first: the sum is checked against the cap before anything is allocated.
    std::vector<std::uint64_t> lengths;
    std::uint64_t total = 0;
    forEachMeshArray(mesh, [&](const auto& array) {
        const std::uint64_t n = in.u64();
        const std::uint64_t bytes = checkedMultiply(n, sizeof(array[0]), "a mesh array from the reader process");
        if (bytes > ~std::uint64_t{0} - total) malformed();
        total += bytes;
        lengths.push_back(n);
    });
    if (!in.atEnd()) malformed();
    checkAllocation(total, "the mesh from the reader process");
    std::size_t next = 0;
    forEachMeshArray(mesh, [&](auto& array) { array.resize(static_cast<std::size_t>(lengths[next++])); });
    forEachMeshArray(mesh, [&](auto& array) { reply.bulk(bytesOf(array)); });
    for (const CellShape s : mesh.shapes) {
        if (static_cast<std::uint8_t>(s) > static_cast<std::uint8_t>(CellShape::Polyhedron)) malformed();
    }
    return mesh;
}

}  // namespace bauvox::importers::reader
