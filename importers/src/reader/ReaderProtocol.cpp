#include "bauvox/importers/ReaderProtocol.hpp"

#include <cstring>
#include <utility>
#include <vector>

#include "bauvox/core/Error.hpp"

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

void writeVolumeHeader(MessageWriter& out, const Volume& v) {
    for (const std::uint64_t d : v.dims()) out.u64(d);
    out.u8(static_cast<std::uint8_t>(v.scalarType()));
    out.u64(v.timeStepCount());
    out.text(v.name());
    out.text(v.unit());
    out.u64(v.times().size());
    for (const double t : v.times()) out.f64(t);
    out.vec3(v.spacing());
    out.vec3(v.origin());
    out.mat3(v.direction());
    out.mat4(v.localToBuilding());
}

std::shared_ptr<Volume> readVolumeHeader(MessageReader& in) {
    Dims3 dims{};
    for (std::uint64_t& d : dims) d = in.u64();
    const std::uint8_t type = in.u8();
    if (type > static_cast<std::uint8_t>(ScalarType::Float64)) malformed();
    const std::uint64_t steps = in.u64();
    std::string name = in.text();
    std::string unit = in.text();
    std::vector<double> times(static_cast<std::size_t>(in.count(sizeof(double))));
    for (double& t : times) t = in.f64();
    const glm::dvec3 spacing = in.vec3();
    const glm::dvec3 origin = in.vec3();
    const glm::dmat3 direction = in.mat3();
    const glm::dmat4 localToBuilding = in.mat4();
    if (steps == 0 || steps > (std::uint64_t{1} << 32)) malformed();
    // The constructor checks the byte count against this process's cap before allocating.
    auto volume = std::make_shared<Volume>(dims, static_cast<ScalarType>(type), static_cast<std::size_t>(steps));
    volume->setName(std::move(name));
    volume->setUnit(std::move(unit));
    volume->setTimes(std::move(times));
    volume->setSpacing(spacing);
    volume->setOrigin(origin);
    volume->setDirection(direction);
    volume->setLocalToBuilding(localToBuilding);
    return volume;
}

}  // namespace bauvox::importers::reader
