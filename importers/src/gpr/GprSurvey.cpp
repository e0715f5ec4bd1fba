#include "bauvox/importers/GprSurvey.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/JsonNode.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/importers/DztFile.hpp"
#include "bauvox/importers/GprMaxFile.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

constexpr int kSurveyFormatVersion = 1;
/// Lines may deviate from parallel (and from perpendicular to the depth direction) by this much.
const double kParallelTolerance = std::sin(1.0 * std::numbers::pi / 180.0);

glm::dvec3 point(const JsonNode& node) {
    const auto items = node.elements();
    if (items.size() == 2) return {items[0].number(), items[1].number(), 0.0};
    const auto v = node.numbers(3);
    return {v[0], v[1], v[2]};
}

double positive(const JsonNode& node, double hi) {
    const double v = node.number();
    if (!(v > 0.0) || v > hi) node.fail("must be positive and at most " + JsonNode::format(hi));
    return v;
}

/// The "dewow", "migration" style keys: true/false or an object of parameters.
bool enabled(const JsonNode& node) { return !node.value().is_boolean() || node.boolean(); }

GprProcessing parseProcessing(const JsonNode& node) {
    node.allowOnly({"time_zero", "dewow", "background_removal", "gain", "migration", "envelope"});
    GprProcessing p;
    if (auto n = node.find("time_zero")) {
        if (n->value().is_boolean()) {
            p.timeZero = n->boolean();
        } else if (n->value().is_string()) {
            if (n->string() != "auto") n->fail("expected \"auto\", a time in ns, or false");
        } else {
            p.timeZeroNs = n->number(-1e6, 1e6);
        }
    }
    if (auto n = node.find("dewow")) {
        p.dewow = enabled(*n);
        if (!n->value().is_boolean()) {
            n->allowOnly({"window_ns"});
            if (auto w = n->find("window_ns")) p.dewowWindowNs = positive(*w, 1e6);
        }
    }
    if (auto n = node.find("background_removal")) p.backgroundRemoval = n->boolean();
    if (auto n = node.find("gain")) {
        if (n->value().is_boolean()) {
            p.gain = n->boolean() ? GprGain::Power : GprGain::None;
        } else if (n->value().is_string()) {
            const auto g = gprGainFromName(n->string());
            if (!g) n->fail("unknown gain " + quoteForMessage(n->string()) + " (known: none, power, agc)");
            p.gain = *g;
        } else {
            n->allowOnly({"type", "exponent", "window_ns"});
            const JsonNode type = n->at("type");
            const auto g = gprGainFromName(type.string());
            if (!g) type.fail("unknown gain " + quoteForMessage(type.string()) + " (known: none, power, agc)");
            p.gain = *g;
            if (auto e = n->find("exponent")) p.gainExponent = e->number(0.0, 10.0);
            if (auto w = n->find("window_ns")) p.agcWindowNs = positive(*w, 1e6);
        }
    }
    if (auto n = node.find("migration")) {
        p.migration = enabled(*n);
        if (!n->value().is_boolean()) {
            n->allowOnly({"aperture"});
            if (auto a = n->find("aperture")) p.migrationApertureM = positive(*a, 1e4);
        }
    }
    if (auto n = node.find("envelope")) p.envelope = n->boolean();
    return p;
}

GprSurvey parseSurvey(std::string_view text, const fs::path& base) {
    const nlohmann::json document = parseJsonDocument(text);
    const JsonNode root(document, "");
    root.allowOnly({"bauvox_gpr_survey", "name", "velocity", "relative_permittivity", "trace_spacing", "grid",
                    "depth_direction", "processing", "lines"});
    const JsonNode version = root.at("bauvox_gpr_survey");
    if (version.integer(1, 1'000'000) > kSurveyFormatVersion) {
        version.fail("survey format version is newer than this bauvox reads (" + std::to_string(kSurveyFormatVersion) + ")");
    }
    GprSurvey s;
    if (auto n = root.find("name")) s.name = n->string();
    if (s.name.empty()) s.name = "gpr";
    if (auto n = root.find("velocity")) s.velocity = n->number(0.01, kSpeedOfLight);
    if (auto n = root.find("relative_permittivity")) s.relativePermittivity = n->number(1.0, 100.0);
    if (s.velocity && s.relativePermittivity) root.fail("give either \"velocity\" or \"relative_permittivity\", not both");
    if (auto n = root.find("trace_spacing")) s.traceSpacing = positive(*n, 100.0);
    if (auto n = root.find("grid")) {
        n->allowOnly({"along", "across", "depth", "max_depth"});
        if (auto g = n->find("along")) s.alongSpacing = positive(*g, 100.0);
        if (auto g = n->find("across")) s.acrossSpacing = positive(*g, 100.0);
        if (auto g = n->find("depth")) s.depthSpacing = positive(*g, 100.0);
        if (auto g = n->find("max_depth")) s.maxDepth = positive(*g, 1e4);
    }
    if (auto n = root.find("depth_direction")) {
        s.depthDirection = n->vec3();
        if (glm::length(s.depthDirection) < 1e-12) n->fail("must not be the zero vector");
        s.depthDirection = glm::normalize(s.depthDirection);
    }
    if (auto n = root.find("processing")) s.processing = parseProcessing(*n);
    for (const JsonNode& e : root.at("lines").elements(1)) {
        e.allowOnly({"file", "start", "end", "channel", "component", "receiver"});
        GprLine line;
        const JsonNode file = e.at("file");
        if (file.string().empty()) file.fail("file path is empty");
        line.file = fs::path(file.string());
        if (line.file.is_relative()) line.file = (base / line.file).lexically_normal();
        line.start = point(e.at("start"));
        line.end = point(e.at("end"));
        if (auto n = e.find("channel")) line.channel = static_cast<int>(n->integer(0, 3));
        if (auto n = e.find("component")) line.component = n->string();
        if (auto n = e.find("receiver")) line.receiver = n->string();
        s.lines.push_back(std::move(line));
    }
    return s;
}

/// True if @p line's file is read as gprMax output: by content, or by an HDF5 extension (so a
/// broken one gets gprMax's error, not DZT's); everything else is a DZT.
bool isGprMaxLine(const GprLine& line) {
    const std::string ext = delimited::lowerCase(line.file.extension().string());
    return ext == ".h5" || ext == ".hdf5" || ext == ".out" || isGprMaxOutput(line.file);
}

GprProfile loadLine(const GprLine& line) {
    if (isGprMaxLine(line)) {
        return readGprMax(line.file, line.component, line.receiver);
    }
    DztFile dzt = readDzt(line.file);
    if (static_cast<std::size_t>(line.channel) >= dzt.channels.size()) {
        throw FileError(line.file, "has " + std::to_string(dzt.channels.size()) + " channel(s), channel " +
                                       std::to_string(line.channel) + " was asked for");
    }
    return std::move(dzt.channels[static_cast<std::size_t>(line.channel)]);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

/// The amplitude of profile @p p placed as @p line at along position @p a and time sample @p s;
/// NaN outside.
double sampleLine(const GprPlacedLine& line, const GprProfile& p, double a, double s) {
    const double tau = line.step != 0.0 ? (a - line.firstAlong) / line.step : 0.0;
    const double lastTrace = static_cast<double>(p.traceCount) - 1.0;
    const double lastSample = static_cast<double>(p.samplesPerTrace) - 1.0;
    constexpr double slack = 1e-6;
    if (tau < -slack || tau > lastTrace + slack || s < 0.0 || s > lastSample + slack) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    const double t = std::clamp(tau, 0.0, lastTrace), u = std::clamp(s, 0.0, lastSample);
    const auto t0 = static_cast<std::size_t>(t), s0 = static_cast<std::size_t>(u);
    const std::size_t t1 = std::min(t0 + 1, p.traceCount - 1), s1 = std::min(s0 + 1, p.samplesPerTrace - 1);
    const double ft = t - static_cast<double>(t0), fs = u - static_cast<double>(s0);
    const auto at = [&](std::size_t tr, std::size_t sa) { return static_cast<double>(p.amplitudes[tr * p.samplesPerTrace + sa]); };
    return (1 - ft) * ((1 - fs) * at(t0, s0) + fs * at(t0, s1)) + ft * ((1 - fs) * at(t1, s0) + fs * at(t1, s1));
}

std::uint64_t samplesOver(double extent, double spacing) {
    const double n = std::floor(extent / spacing + 1e-9) + 1.0;
    if (!(n < 1e8)) throw LimitError("a GPR grid of spacing " + std::to_string(spacing) + " m over " + std::to_string(extent) + " m is too large");
    return static_cast<std::uint64_t>(n);
}

}  // namespace

GprSurvey readGprSurvey(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw FileError(file, fs::exists(file) ? "cannot open" : "no such file");
    std::ostringstream text;
    text << in.rdbuf();
    try {
        return parseSurvey(text.str(), fs::absolute(file).parent_path());
    } catch (const SceneError& e) {
        throw FileError(file, e.what());
    }
}

GprLineShape readGprLineShape(const GprLine& line) {
    if (isGprMaxLine(line)) {
        const GprMaxContents contents = readGprMaxContents(line.file);
        for (const GprMaxReceiver& rx : contents.receivers) {
            if (rx.name != line.receiver) continue;
            for (const GprMaxComponent& c : rx.components) {
                if (c.name == line.component) {
                    return {static_cast<std::size_t>(c.traces), static_cast<std::size_t>(c.samples), contents.dtSeconds * 1e9,
                            std::numeric_limits<double>::quiet_NaN()};
                }
            }
        }
        throw FileError(line.file, "dataset " + escapeForMessage("/rxs/" + line.receiver + "/" + line.component) + " not found");
    }
    const DztHeader h = readDztHeader(line.file);
    if (static_cast<std::uint32_t>(line.channel) >= h.channels) {
        throw FileError(line.file, "has " + std::to_string(h.channels) + " channel(s), channel " + std::to_string(line.channel) +
                                       " was asked for");
    }
    return {static_cast<std::size_t>(h.traceCount), h.samplesPerTrace, h.rangeNs / static_cast<double>(h.samplesPerTrace),
            h.relativePermittivity > 0.0 ? h.relativePermittivity : std::numeric_limits<double>::quiet_NaN()};
}

GprGridPlan planGprGrid(const GprSurvey& survey) {
    std::vector<GprLineShape> shapes;
    for (const GprLine& line : survey.lines) shapes.push_back(readGprLineShape(line));
    return planGprGrid(survey, shapes);
}

GprGridPlan planGprGrid(const GprSurvey& survey, std::span<const GprLineShape> shapes) {
    if (survey.lines.empty()) throw Error("the survey has no lines");
    if (shapes.size() != survey.lines.size()) throw std::logic_error("planGprGrid: one shape per line");
    const GprLine& first = survey.lines.front();
    const glm::dvec3 origin = first.start;
    if (glm::length(first.end - first.start) <= 0.0 && survey.lines.size() > 1) {
        throw FileError(first.file, "line start and end coincide: the line direction is undefined");
    }
    const glm::dvec3 down = glm::normalize(survey.depthDirection);
    const glm::dvec3 up = -down;
    glm::dvec3 along = glm::length(first.end - first.start) > 0.0 ? glm::normalize(first.end - first.start) : glm::dvec3(1, 0, 0);
    if (std::abs(glm::dot(along, down)) > kParallelTolerance) {
        throw FileError(first.file, "the line is not perpendicular to the depth direction");
    }
    along = glm::normalize(along - glm::dot(along, down) * down);
    const glm::dvec3 across = glm::normalize(glm::cross(up, along));

    GprGridPlan plan;
    double permittivityFromFile = std::numeric_limits<double>::quiet_NaN();
    for (const GprLineShape& shape : shapes) {
        if (!std::isfinite(permittivityFromFile)) permittivityFromFile = shape.relativePermittivity;
    }
    if (survey.velocity) plan.velocity = *survey.velocity;
    else if (survey.relativePermittivity) plan.velocity = velocityFromPermittivity(*survey.relativePermittivity);
    else if (std::isfinite(permittivityFromFile)) plan.velocity = velocityFromPermittivity(permittivityFromFile);
    else throw Error("the wave velocity is unknown: give \"velocity\" (m/ns) or \"relative_permittivity\" in the survey");

    for (std::size_t i = 0; i < survey.lines.size(); ++i) {
        const GprLine& line = survey.lines[i];
        const glm::dvec3 direction = line.end - line.start;
        const double length = glm::length(direction);
        if (length > 0.0 && glm::length(glm::cross(direction / length, along)) > kParallelTolerance) {
            throw FileError(line.file, "line " + std::to_string(i) + " is not parallel to line 0 (more than 1 degree apart)");
        }
        const double height = glm::dot(line.start - origin, up);
        if (std::abs(height) > 1e-3 * std::max(1.0, glm::length(line.start - origin))) {
            throw FileError(line.file, "line " + std::to_string(i) + " starts " + std::to_string(height) +
                                           " m off the surface of line 0 (the lines must lie on one surface)");
        }
        double spacing = survey.traceSpacing.value_or(0.0);
        if (spacing == 0.0) {
            if (shapes[i].traceCount < 2) throw FileError(line.file, "has a single trace: give \"trace_spacing\"");
            spacing = length / static_cast<double>(shapes[i].traceCount - 1);
            if (!(spacing > 0.0)) throw FileError(line.file, "line start and end coincide: give distinct points or \"trace_spacing\"");
        }
        GprPlacedLine placed;
        placed.line = i;
        placed.firstAlong = glm::dot(line.start - origin, along);
        placed.step = glm::dot(direction, along) < 0.0 ? -spacing : spacing;
        placed.across = glm::dot(line.start - origin, across);
        plan.lines.push_back(placed);
    }
    std::sort(plan.lines.begin(), plan.lines.end(), [](const GprPlacedLine& a, const GprPlacedLine& b) { return a.across < b.across; });
    for (std::size_t i = 1; i < plan.lines.size(); ++i) {
        if (plan.lines[i].across - plan.lines[i - 1].across < 1e-9) throw Error("two survey lines lie on top of each other");
    }

    double aMin = std::numeric_limits<double>::infinity(), aMax = -aMin, depthReach = 0.0;
    std::vector<double> steps, gaps;
    for (const GprPlacedLine& l : plan.lines) {
        const GprLineShape& shape = shapes[l.line];
        const double last = l.firstAlong + l.step * static_cast<double>(shape.traceCount - 1);
        aMin = std::min({aMin, l.firstAlong, last});
        aMax = std::max({aMax, l.firstAlong, last});
        steps.push_back(std::abs(l.step));
        depthReach = std::max(depthReach, plan.velocity * shape.sampleIntervalNs * static_cast<double>(shape.samplesPerTrace - 1) / 2.0);
    }
    for (std::size_t i = 1; i < plan.lines.size(); ++i) gaps.push_back(plan.lines[i].across - plan.lines[i - 1].across);
    const double da = survey.alongSpacing > 0.0 ? survey.alongSpacing : median(steps);
    plan.lineSpacing = gaps.empty() ? 0.0 : median(gaps);
    const double dc = survey.acrossSpacing > 0.0 ? survey.acrossSpacing : (gaps.empty() ? da : plan.lineSpacing);
    const double dd = survey.depthSpacing > 0.0 ? survey.depthSpacing : da;
    const double maxDepth = survey.maxDepth > 0.0 ? survey.maxDepth : depthReach;
    const double cMin = plan.lines.front().across, cMax = plan.lines.back().across;
    plan.dims = {samplesOver(aMax - aMin, da), samplesOver(cMax - cMin, dc), samplesOver(maxDepth, dd)};
    plan.spacing = {da, dc, dd};
    plan.alongMin = aMin;
    plan.acrossMin = cMin;
    plan.direction = glm::dmat3(along, across, up);
    const double deepest = static_cast<double>(plan.dims[2] - 1) * dd;
    plan.origin = origin + aMin * along + cMin * across - deepest * up;
    return plan;
}

GprVolumeResult buildGprVolume(const GprSurvey& survey, const ProgressCallback& progress) {
    if (survey.lines.empty()) throw Error("the survey has no lines");
    std::vector<GprProfile> profiles;
    std::vector<GprLineShape> shapes;
    for (std::size_t i = 0; i < survey.lines.size(); ++i) {
        profiles.push_back(loadLine(survey.lines[i]));
        const GprProfile& p = profiles.back();
        shapes.push_back({p.traceCount, p.samplesPerTrace, p.sampleIntervalNs, p.relativePermittivity});
        reportProgress(progress, 0.4 * static_cast<double>(i + 1) / static_cast<double>(survey.lines.size()), "reading lines");
    }
    const GprGridPlan plan = planGprGrid(survey, shapes);
    GprVolumeResult result;
    result.velocity = plan.velocity;
    result.lineSpacing = plan.lineSpacing;
    result.timeZeroNs.resize(survey.lines.size());
    for (std::size_t n = 0; n < plan.lines.size(); ++n) {
        const GprPlacedLine& placed = plan.lines[n];
        const GprProcessingReport report = processProfile(profiles[placed.line], survey.processing, plan.velocity, std::abs(placed.step));
        result.timeZeroNs[placed.line] = report.timeZeroNs;
        reportProgress(progress, 0.4 + 0.4 * static_cast<double>(n + 1) / static_cast<double>(plan.lines.size()), "processing");
    }

    const Dims3 dims = plan.dims;
    const double da = plan.spacing.x, dc = plan.spacing.y, dd = plan.spacing.z;
    const double aMin = plan.alongMin, cMin = plan.acrossMin;
    const auto& lines = plan.lines;
    auto volume = std::make_shared<Volume>(dims, ScalarType::Float32);
    const auto values = volume->mutableValues<float>();
    const double deepest = static_cast<double>(dims[2] - 1) * dd;
    for (std::uint64_t j = 0; j < dims[1]; ++j) {
        const double c = cMin + static_cast<double>(j) * dc;
        // The lines on either side of c, and the weight of the far one.
        std::size_t l1 = static_cast<std::size_t>(std::upper_bound(lines.begin(), lines.end(), c, [](double v, const GprPlacedLine& l) { return v < l.across; }) - lines.begin());
        std::size_t l0 = l1 == 0 ? 0 : l1 - 1;
        l1 = std::min(l1, lines.size() - 1);
        const double gap = lines[l1].across - lines[l0].across;
        const double w = gap > 0.0 ? std::clamp((c - lines[l0].across) / gap, 0.0, 1.0) : 0.0;
        const GprProfile& p0 = profiles[lines[l0].line];
        const GprProfile& p1 = profiles[lines[l1].line];
        for (std::uint64_t i = 0; i < dims[0]; ++i) {
            const double a = aMin + static_cast<double>(i) * da;
            for (std::uint64_t k = 0; k < dims[2]; ++k) {
                const double depth = deepest - static_cast<double>(k) * dd;
                const double t = 2.0 * depth / plan.velocity;
                double v = std::numeric_limits<double>::quiet_NaN();
                const double v0 = w < 1.0 ? sampleLine(lines[l0], p0, a, t / p0.sampleIntervalNs) : 0.0;
                const double v1 = w > 0.0 ? sampleLine(lines[l1], p1, a, t / p1.sampleIntervalNs) : 0.0;
                if (v0 == v0 && v1 == v1) v = (1.0 - w) * v0 + w * v1;
                values[volume->linearIndex(i, j, k)] = static_cast<float>(v);
            }
        }
        reportProgress(progress, 0.8 + 0.2 * static_cast<double>(j + 1) / static_cast<double>(dims[1]), "gridding");
    }
    volume->setSpacing(plan.spacing);
    volume->setDirection(plan.direction);
    volume->setOrigin(plan.origin);
    volume->setName(survey.name);
    result.volume = std::move(volume);
    return result;
}

}  // namespace bauvox::importers
