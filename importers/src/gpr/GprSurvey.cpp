#include "bauvox/importers/GprSurvey.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/JsonNode.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/core/TextFile.hpp"
#include "bauvox/importers/DztFile.hpp"
#include "bauvox/importers/GprMaxFile.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

constexpr int kSurveyFormatVersion = 1;
/// Lines may deviate from parallel or perpendicular to lines[0] (and from perpendicular to the
/// depth direction) by this much.
constexpr double kAngleToleranceDegrees = 1.0;
const double kParallelTolerance = std::sin(kAngleToleranceDegrees * std::numbers::pi / 180.0);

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

/// The columns of a track file, in kTrackColumns' order (z optional).
constexpr std::array<std::string_view, 4> kTrackColumns{"distance", "x", "y", "z"};

/// Reads a recorded track: CSV (or ';', tab, blank separated) rows of distance, x, y[, z], with a
/// header naming those columns or, without one, in that order. Rows are counted as the file's lines.
std::vector<GprTrackMark> readTrack(const fs::path& file) {
    const std::string text = readSmallTextFile(file, "track file");
    std::vector<GprTrackMark> marks;
    std::array<std::size_t, 4> column{0, 1, 2, 3};
    bool haveZ = false;
    bool firstRow = true;
    char delimiter = ',';
    std::size_t row = 0;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        const std::string_view line = delimited::trimLine(std::string_view(text).substr(start, end - start));
        start = end + 1;
        ++row;
        if (delimited::isCommentOrBlank(line)) continue;
        const std::string where = "row " + std::to_string(row) + ": ";
        if (firstRow) {
            firstRow = false;
            delimiter = delimited::detectDelimiter(line);
            const auto names = delimited::splitFields(line, delimiter);
            const bool numeric = std::all_of(names.begin(), names.end(), [](const std::string& f) { return delimited::parseNumber(f).has_value(); });
            if (!numeric) {
                for (std::size_t c = 0; c < kTrackColumns.size(); ++c) {
                    column[c] = names.size();
                    for (std::size_t i = 0; i < names.size(); ++i) {
                        if (delimited::lowerCase(names[i]) != kTrackColumns[c]) continue;
                        if (column[c] != names.size()) throw FileError(file, where + "column \"" + std::string(kTrackColumns[c]) + "\" appears twice");
                        column[c] = i;
                    }
                    if (column[c] == names.size() && c < 3) {
                        throw FileError(file, where + "the header lacks the column \"" + std::string(kTrackColumns[c]) +
                                                  "\" (a track has the columns distance, x, y and optionally z)");
                    }
                }
                haveZ = column[3] != names.size();
                continue;
            }
            if (names.size() < 3 || names.size() > 4) {
                throw FileError(file, where + "has " + std::to_string(names.size()) +
                                          " fields: a track without a header has the columns distance, x, y and optionally z");
            }
            haveZ = names.size() == 4;
        }
        const auto fields = delimited::splitFields(line, delimiter);
        std::array<double, 4> values{0.0, 0.0, 0.0, 0.0};
        for (std::size_t c = 0; c < (haveZ ? 4u : 3u); ++c) {
            if (column[c] >= fields.size()) {
                throw FileError(file, where + "has " + std::to_string(fields.size()) + " fields, column \"" + std::string(kTrackColumns[c]) +
                                          "\" is missing");
            }
            const auto v = delimited::parseNumber(fields[column[c]]);
            if (!v) {
                throw FileError(file, where + std::string(kTrackColumns[c]) + ": " + quoteForMessage(fields[column[c]]) + " is not a finite number");
            }
            values[c] = *v;
        }
        if (!marks.empty() && !(values[0] > marks.back().distance)) {
            throw FileError(file, where + "distance " + JsonNode::format(values[0]) + " m does not increase (row " +
                                      std::to_string(marks.back().row) + " has " + JsonNode::format(marks.back().distance) + " m)");
        }
        if (marks.size() == kMaxGprTrackMarks) {
            throw FileError(file, where + "more than " + std::to_string(kMaxGprTrackMarks) + " marks");
        }
        marks.push_back({values[0], {values[1], values[2], values[3]}, row});
    }
    if (marks.size() < 2) {
        throw FileError(file, "has " + std::to_string(marks.size()) + " mark(s): a track needs at least 2 rows of distance, x, y[, z]");
    }
    return marks;
}

GprSurvey parseSurvey(std::string_view text, const fs::path& base) {
    const nlohmann::json document = parseJsonDocument(text);
    const JsonNode root(document, "");
    root.allowOnly({"bauvox_gpr_survey", "name", "velocity", "relative_permittivity", "trace_spacing", "grid",
                    "depth_direction", "combine", "processing", "lines"});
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
    if (auto n = root.find("combine")) {
        const auto combine = gprCombineFromName(n->string());
        if (!combine) n->fail("unknown combine " + quoteForMessage(n->string()) + " (known: mean, along, across)");
        s.combine = *combine;
    }
    if (auto n = root.find("processing")) s.processing = parseProcessing(*n);
    const JsonNode lines = root.at("lines");
    if (lines.value().is_array() && lines.value().size() > kMaxGprLines) {
        lines.fail("has " + std::to_string(lines.value().size()) + " lines, more than the " + std::to_string(kMaxGprLines) +
                   " a survey may hold");
    }
    for (const JsonNode& e : lines.elements(1)) {
        e.allowOnly({"file", "start", "end", "track", "channel", "component", "receiver"});
        GprLine line;
        const JsonNode file = e.at("file");
        if (file.string().empty()) file.fail("file path is empty");
        line.file = fs::path(file.string());
        if (line.file.is_relative()) line.file = (base / line.file).lexically_normal();
        if (auto track = e.find("track")) {
            if (e.find("start") || e.find("end")) e.fail("give either \"track\" or \"start\" and \"end\", not both");
            if (track->string().empty()) track->fail("track path is empty");
            line.trackFile = fs::path(track->string());
            if (line.trackFile.is_relative()) line.trackFile = (base / line.trackFile).lexically_normal();
            line.track = readTrack(line.trackFile);
            line.start = line.track.front().position;
            line.end = line.track.back().position;
        } else {
            line.start = point(e.at("start"));
            line.end = point(e.at("end"));
        }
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

/// Grid coordinates within this many metres of a line or a line's end count as on it (rounding).
constexpr double kOnLineSlack = 1e-9;

/// The amplitude of profile @p p at fractional trace @p trace and sample @p s (bilinear); NaN
/// below its last sample.
double sampleProfile(const GprProfile& p, double trace, double s) {
    const double lastTrace = static_cast<double>(p.traceCount) - 1.0;
    const double lastSample = static_cast<double>(p.samplesPerTrace) - 1.0;
    if (s < 0.0 || s > lastSample + 1e-6) return std::numeric_limits<double>::quiet_NaN();
    const double t = std::clamp(trace, 0.0, lastTrace), u = std::clamp(s, 0.0, lastSample);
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

std::string lineName(std::size_t i) { return "lines[" + std::to_string(i) + "]"; }

/// One line of a set at one along position: where it lies across, and the (fractional) trace
/// there; trace NaN where the position is beyond the line's ends (across is then its nearer end's).
struct LineCrossing {
    double across = 0.0;
    double trace = 0.0;
    std::size_t placed = 0;
};

LineCrossing crossingAt(const GprPlacedLine& line, double u, std::size_t placed) {
    const std::vector<GprTrackNode>& n = line.nodes;
    if (n.size() == 1) {
        const bool on = std::abs(u - n[0].along) <= kOnLineSlack;
        return {n[0].across, on ? n[0].trace : std::numeric_limits<double>::quiet_NaN(), placed};
    }
    const bool increasing = n.back().along > n.front().along;
    const GprTrackNode& low = increasing ? n.front() : n.back();
    const GprTrackNode& high = increasing ? n.back() : n.front();
    if (u < low.along - kOnLineSlack) return {low.across, std::numeric_limits<double>::quiet_NaN(), placed};
    if (u > high.along + kOnLineSlack) return {high.across, std::numeric_limits<double>::quiet_NaN(), placed};
    // The segment [k - 1, k] holding u (nodes are strictly monotonic in along).
    std::size_t k = 1;
    if (increasing) {
        k = static_cast<std::size_t>(std::upper_bound(n.begin(), n.end(), u, [](double v, const GprTrackNode& m) { return v < m.along; }) - n.begin());
    } else {
        k = static_cast<std::size_t>(std::upper_bound(n.begin(), n.end(), u, [](double v, const GprTrackNode& m) { return v > m.along; }) - n.begin());
    }
    k = std::clamp<std::size_t>(k, 1, n.size() - 1);
    const GprTrackNode& a = n[k - 1];
    const GprTrackNode& b = n[k];
    const double f = std::clamp((u - a.along) / (b.along - a.along), 0.0, 1.0);
    return {a.across + f * (b.across - a.across), a.trace + f * (b.trace - a.trace), placed};
}

/// What a set of lines gives one column: up to two lines (weights 1 - w and w) and their traces.
struct ColumnPick {
    LineCrossing first;
    LineCrossing second;
    double weight = 0.0;
};

/// The lines either side of across position @p c among @p crossings (sorted by across); outside
/// the outermost lines, the outermost one for a column less than half a cell (@p cell) from it.
/// nullopt when c lies farther out or a line it needs does not reach this position.
std::optional<ColumnPick> pickColumn(std::span<const LineCrossing> crossings, double c, double cell) {
    if (crossings.empty()) return std::nullopt;
    // Half a cell, less the rounding slack so that a column exactly halfway belongs to neither.
    const double reachOut = std::max(kOnLineSlack, 0.5 * cell - kOnLineSlack);
    const auto above = static_cast<std::size_t>(
        std::upper_bound(crossings.begin(), crossings.end(), c, [](double v, const LineCrossing& l) { return v < l.across; }) - crossings.begin());
    ColumnPick pick;
    if (above == 0) {
        if (c < crossings.front().across - reachOut) return std::nullopt;
        pick.first = crossings.front();
    } else if (above == crossings.size()) {
        if (c > crossings.back().across + reachOut) return std::nullopt;
        pick.first = crossings.back();
    } else {
        const LineCrossing& lo = crossings[above - 1];
        const LineCrossing& hi = crossings[above];
        if (hi.across - lo.across <= kOnLineSlack) {
            // Two lines at one place across (one may end here): the one that reaches.
            pick.first = std::isfinite(lo.trace) ? lo : hi;
        } else if (c - lo.across <= kOnLineSlack) {
            pick.first = lo;
        } else if (hi.across - c <= kOnLineSlack) {
            pick.first = hi;
        } else {
            pick.first = lo;
            pick.second = hi;
            pick.weight = (c - lo.across) / (hi.across - lo.across);
        }
    }
    if (!std::isfinite(pick.first.trace)) return std::nullopt;
    if (pick.weight > 0.0 && !std::isfinite(pick.second.trace)) return std::nullopt;
    return pick;
}

/// Calls @p visit(i, j, pick) for every column of @p plan that the lines of @p set reach, the
/// outer loop running along that set's lines; @p row(n, count) after each outer step.
template <typename Visit, typename Row>
void forEachReachedColumn(const GprGridPlan& plan, GprLineSet set, Visit&& visit, Row&& row) {
    std::vector<std::size_t> members;
    for (std::size_t n = 0; n < plan.lines.size(); ++n) {
        if (plan.lines[n].set == set) members.push_back(n);
    }
    if (members.empty()) return;
    const bool along = set == GprLineSet::Along;
    const std::uint64_t outer = along ? plan.dims[0] : plan.dims[1], inner = along ? plan.dims[1] : plan.dims[0];
    const double outerMin = along ? plan.alongMin : plan.acrossMin, innerMin = along ? plan.acrossMin : plan.alongMin;
    const double outerStep = along ? plan.spacing.x : plan.spacing.y, innerStep = along ? plan.spacing.y : plan.spacing.x;
    std::vector<LineCrossing> crossings(members.size());
    for (std::uint64_t o = 0; o < outer; ++o) {
        const double u = outerMin + static_cast<double>(o) * outerStep;
        for (std::size_t m = 0; m < members.size(); ++m) crossings[m] = crossingAt(plan.lines[members[m]], u, members[m]);
        std::sort(crossings.begin(), crossings.end(), [](const LineCrossing& a, const LineCrossing& b) { return a.across < b.across; });
        for (std::uint64_t n = 0; n < inner; ++n) {
            const auto pick = pickColumn(crossings, innerMin + static_cast<double>(n) * innerStep, innerStep);
            if (!pick) continue;
            if (along) visit(o, n, *pick);
            else visit(n, o, *pick);
        }
        row(o, outer);
    }
}

/// Which lines of a survey reach which columns: bit 1 Along, bit 2 Across, one byte per column.
std::vector<std::uint8_t> columnReach(const GprGridPlan& plan) {
    const std::uint64_t columns = checkedMultiply(plan.dims[0], plan.dims[1], "GPR grid columns");
    checkAllocation(columns, "the coverage map of a GPR grid of " + std::to_string(plan.dims[0]) + " x " + std::to_string(plan.dims[1]) + " columns");
    std::vector<std::uint8_t> reach(columns, 0);
    const auto mark = [&](std::uint8_t bit) {
        return [&reach, &plan, bit](std::uint64_t i, std::uint64_t j, const ColumnPick&) { reach[j * plan.dims[0] + i] |= bit; };
    };
    const auto nothing = [](std::uint64_t, std::uint64_t) {};
    forEachReachedColumn(plan, GprLineSet::Along, mark(1), nothing);
    forEachReachedColumn(plan, GprLineSet::Across, mark(2), nothing);
    return reach;
}

GprCoverage coverageOf(const GprGridPlan& plan) {
    const std::vector<std::uint8_t> reach = columnReach(plan);
    std::uint64_t along = 0, across = 0, both = 0;
    for (std::uint8_t r : reach) {
        along += (r & 1) ? 1 : 0;
        across += (r & 2) ? 1 : 0;
        both += r == 3 ? 1 : 0;
    }
    GprCoverage c;
    c.columns = reach.size();
    const double total = static_cast<double>(std::max<std::uint64_t>(reach.size(), 1));
    c.along = static_cast<double>(along) / total;
    c.across = static_cast<double>(across) / total;
    c.both = static_cast<double>(both) / total;
    switch (plan.combine) {
        case GprCombine::Mean: c.used = c.along + c.across - c.both; break;
        case GprCombine::Along: c.used = c.along; break;
        case GprCombine::Across: c.used = c.across; break;
    }
    return c;
}

}  // namespace

std::optional<GprCombine> gprCombineFromName(std::string_view name) noexcept {
    if (name == "mean") return GprCombine::Mean;
    if (name == "along") return GprCombine::Along;
    if (name == "across") return GprCombine::Across;
    return std::nullopt;
}

std::string_view gprCombineName(GprCombine combine) noexcept {
    switch (combine) {
        case GprCombine::Mean: return "mean";
        case GprCombine::Along: return "along";
        case GprCombine::Across: return "across";
    }
    return "mean";
}

std::string_view gprLineSetName(GprLineSet set) noexcept {
    switch (set) {
        case GprLineSet::Along: return "along";
        case GprLineSet::Across: return "across";
    }
    return "along";
}

GprSurvey readGprSurvey(const fs::path& file) {
    const std::string text = readSmallTextFile(file, "survey file");
    try {
        return parseSurvey(text, fs::absolute(file).parent_path());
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
    if (survey.lines.size() > kMaxGprLines) throw LimitError("a GPR survey of more than " + std::to_string(kMaxGprLines) + " lines");
    std::vector<GprLineShape> shapes;
    for (const GprLine& line : survey.lines) shapes.push_back(readGprLineShape(line));
    return planGprGrid(survey, shapes);
}

namespace {

/// Places @p line (index @p i, of @p set) on the grid: its polyline in the set's frame (axes
/// @p alongAxis, @p acrossAxis from @p origin), covering exactly its traces.
GprPlacedLine placeLine(const GprSurvey& survey, std::size_t i, const GprLineShape& shape, GprLineSet set, const glm::dvec3& origin,
                        const glm::dvec3& alongAxis, const glm::dvec3& acrossAxis) {
    const GprLine& line = survey.lines[i];
    const double lastTrace = static_cast<double>(shape.traceCount) - 1.0;
    GprPlacedLine placed;
    placed.line = i;
    placed.set = set;
    const auto along = [&](const glm::dvec3& p) { return glm::dot(p - origin, alongAxis); };
    const auto across = [&](const glm::dvec3& p) { return glm::dot(p - origin, acrossAxis); };
    if (line.track.empty()) {
        const double length = glm::length(line.end - line.start);
        double spacing = survey.traceSpacing.value_or(0.0);
        if (spacing == 0.0) {
            if (shape.traceCount < 2) throw FileError(line.file, "has a single trace: give \"trace_spacing\"");
            spacing = length / lastTrace;
            if (!(spacing > 0.0)) throw FileError(line.file, "line start and end coincide: give distinct points or \"trace_spacing\"");
        }
        placed.firstAlong = along(line.start);
        placed.step = glm::dot(line.end - line.start, alongAxis) < 0.0 ? -spacing : spacing;
        placed.across = across(line.start);
        placed.nodes.push_back({0.0, placed.firstAlong, placed.across});
        if (shape.traceCount > 1) placed.nodes.push_back({lastTrace, placed.firstAlong + placed.step * lastTrace, placed.across});
        return placed;
    }
    // A recorded track: trace 0 at the first mark, then a trace every `spacing` metres of distance.
    const std::vector<GprTrackMark>& marks = line.track;
    const double span = marks.back().distance - marks.front().distance;
    double spacing = survey.traceSpacing.value_or(0.0);
    if (spacing == 0.0) {
        if (shape.traceCount < 2) throw FileError(line.file, "has a single trace: give \"trace_spacing\"");
        spacing = span / lastTrace;
    }
    if (lastTrace * spacing > span * (1.0 + 1e-9) + 1e-9) {
        throw FileError(line.trackFile, "the " + std::to_string(shape.traceCount) + " traces of " + escapeForMessage(line.file.string()) +
                                            " reach " + JsonNode::format(lastTrace * spacing) + " m along the track, beyond its last mark (row " +
                                            std::to_string(marks.back().row) + ", " + JsonNode::format(span) +
                                            " m from the first): extend the track or correct \"trace_spacing\"");
    }
    const double direction = along(marks.back().position) - along(marks.front().position);
    for (std::size_t m = 0; m < marks.size(); ++m) {
        const double trace = (marks[m].distance - marks.front().distance) / spacing;
        GprTrackNode node{trace, along(marks[m].position), across(marks[m].position)};
        if (m > 0 && !((node.along - placed.nodes.back().along) * direction > 0.0)) {
            throw FileError(line.trackFile, "row " + std::to_string(marks[m].row) + ": the track turns back (every mark must advance along " +
                                                lineName(i) + "'s direction)");
        }
        if (trace > lastTrace) {
            // The last trace lies between this mark and the one before: end the line there.
            const GprTrackNode& prev = placed.nodes.back();
            const double f = (lastTrace - prev.trace) / (trace - prev.trace);
            placed.nodes.push_back({lastTrace, prev.along + f * (node.along - prev.along), prev.across + f * (node.across - prev.across)});
            break;
        }
        placed.nodes.push_back(node);
        if (trace == lastTrace) break;
    }
    placed.firstAlong = placed.nodes.front().along;
    placed.step = direction < 0.0 ? -spacing : spacing;
    placed.across = placed.nodes.front().across;
    return placed;
}

}  // namespace

GprGridPlan planGprGrid(const GprSurvey& survey, std::span<const GprLineShape> shapes) {
    if (survey.lines.empty()) throw Error("the survey has no lines");
    if (survey.lines.size() > kMaxGprLines) throw LimitError("a GPR survey of more than " + std::to_string(kMaxGprLines) + " lines");
    if (shapes.size() != survey.lines.size()) throw std::logic_error("planGprGrid: one shape per line");
    const GprLine& first = survey.lines.front();
    const glm::dvec3 origin = first.start;
    const fs::path& firstPlace = first.track.empty() ? first.file : first.trackFile;
    if (glm::length(first.end - first.start) <= 0.0 && (survey.lines.size() > 1 || !first.track.empty())) {
        throw FileError(firstPlace, first.track.empty() ? "line start and end coincide: the line direction is undefined"
                                                        : "the track's first and last marks coincide: the line direction is undefined");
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
    plan.combine = survey.combine;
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
        if (shapes[i].traceCount == 0 || shapes[i].samplesPerTrace == 0) throw FileError(line.file, "has no traces");
        const glm::dvec3 direction = line.end - line.start;
        const double length = glm::length(direction);
        if (!line.track.empty() && !(length > 0.0)) {
            throw FileError(line.trackFile, "the track's first and last marks coincide: the line direction is undefined");
        }
        GprLineSet set = GprLineSet::Along;
        if (length > 0.0) {
            const glm::dvec3 d = direction / length;
            if (std::abs(glm::dot(d, down)) > kParallelTolerance) {
                throw FileError(line.file, lineName(i) + " is not perpendicular to the depth direction");
            }
            // The angle between this line and lines[0] in the surface, 0..90 degrees.
            const double degrees = std::atan2(std::abs(glm::dot(d, across)), std::abs(glm::dot(d, along))) * 180.0 / std::numbers::pi;
            if (degrees <= kAngleToleranceDegrees) {
                set = GprLineSet::Along;
            } else if (degrees >= 90.0 - kAngleToleranceDegrees) {
                set = GprLineSet::Across;
            } else {
                char angle[32];
                std::snprintf(angle, sizeof angle, "%.1f", degrees);
                throw FileError(line.file, lineName(i) + " runs at " + angle + " degrees to lines[0]: neither parallel nor perpendicular to it (within " +
                                               JsonNode::format(kAngleToleranceDegrees) + " degree)");
            }
        }
        // Every point given for the line must lie on the surface of lines[0].
        const auto checkHeight = [&](const glm::dvec3& p, std::size_t row) {
            const double height = glm::dot(p - origin, up);
            if (std::abs(height) <= 1e-3 * std::max(1.0, glm::length(p - origin))) return;
            const std::string off = JsonNode::format(height) + " m off the surface of lines[0] (the lines must lie on one surface)";
            if (row == 0) throw FileError(line.file, lineName(i) + " starts " + off);
            throw FileError(line.trackFile, "row " + std::to_string(row) + ": the mark lies " + off);
        };
        if (line.track.empty()) checkHeight(line.start, 0);
        for (const GprTrackMark& mark : line.track) checkHeight(mark.position, mark.row);
        const bool isAlong = set == GprLineSet::Along;
        plan.lines.push_back(placeLine(survey, i, shapes[i], set, origin, isAlong ? along : across, isAlong ? across : along));
        (isAlong ? plan.alongLines : plan.acrossLines) += 1;
    }
    std::sort(plan.lines.begin(), plan.lines.end(), [](const GprPlacedLine& a, const GprPlacedLine& b) {
        return a.set != b.set ? a.set == GprLineSet::Along : a.across < b.across;
    });
    std::vector<double> alongGaps, acrossGaps;
    for (std::size_t i = 1; i < plan.lines.size(); ++i) {
        const GprPlacedLine& a = plan.lines[i - 1];
        const GprPlacedLine& b = plan.lines[i];
        if (a.set != b.set) continue;
        if (b.across - a.across < 1e-9) {
            throw Error("two survey lines lie on top of each other (" + lineName(a.line) + " and " + lineName(b.line) + ")");
        }
        (a.set == GprLineSet::Along ? alongGaps : acrossGaps).push_back(b.across - a.across);
    }

    // The grid's extent in (x = along lines[0], y = across it): Across lines have their axes swapped.
    double xMin = std::numeric_limits<double>::infinity(), xMax = -xMin, yMin = xMin, yMax = -xMin, depthReach = 0.0;
    std::vector<double> steps;
    for (const GprPlacedLine& l : plan.lines) {
        const GprLineShape& shape = shapes[l.line];
        for (const GprTrackNode& n : l.nodes) {
            const double x = l.set == GprLineSet::Along ? n.along : n.across;
            const double y = l.set == GprLineSet::Along ? n.across : n.along;
            xMin = std::min(xMin, x);
            xMax = std::max(xMax, x);
            yMin = std::min(yMin, y);
            yMax = std::max(yMax, y);
        }
        steps.push_back(std::abs(l.step));
        depthReach = std::max(depthReach, plan.velocity * shape.sampleIntervalNs * static_cast<double>(shape.samplesPerTrace - 1) / 2.0);
    }
    const double da = survey.alongSpacing > 0.0 ? survey.alongSpacing : median(steps);
    plan.lineSpacing = alongGaps.empty() ? 0.0 : median(alongGaps);
    plan.acrossLineSpacing = acrossGaps.empty() ? 0.0 : median(acrossGaps);
    // Across lines sample the across axis as finely as the Along lines sample theirs.
    const double dc = survey.acrossSpacing > 0.0 ? survey.acrossSpacing : (alongGaps.empty() || plan.acrossLines > 0 ? da : plan.lineSpacing);
    const double dd = survey.depthSpacing > 0.0 ? survey.depthSpacing : da;
    const double maxDepth = survey.maxDepth > 0.0 ? survey.maxDepth : depthReach;
    plan.dims = {samplesOver(xMax - xMin, da), samplesOver(yMax - yMin, dc), samplesOver(maxDepth, dd)};
    checkAllocation(checkedByteCount(plan.dims, ScalarType::Float32),
                    "a GPR volume of " + std::to_string(plan.dims[0]) + " x " + std::to_string(plan.dims[1]) + " x " + std::to_string(plan.dims[2]) +
                        " float32 voxels");
    plan.spacing = {da, dc, dd};
    plan.alongMin = xMin;
    plan.acrossMin = yMin;
    plan.direction = glm::dmat3(along, across, up);
    const double deepest = static_cast<double>(plan.dims[2] - 1) * dd;
    plan.origin = origin + xMin * along + yMin * across - deepest * up;
    plan.coverage = coverageOf(plan);
    return plan;
}

std::string describeGprCoverage(const GprGridPlan& plan) {
    char text[320];
    if (plan.acrossLines == 0) {
        std::snprintf(text, sizeof text, "lines: %zu, one direction; columns reached: %.1f %% of %llu", plan.alongLines, 100.0 * plan.coverage.along,
                      static_cast<unsigned long long>(plan.coverage.columns));
        return text;
    }
    std::snprintf(text, sizeof text, "lines: %zu along, %zu across (combine %s); columns reached: along %.1f %%, across %.1f %%, both %.1f %% of %llu",
                  plan.alongLines, plan.acrossLines, std::string(gprCombineName(plan.combine)).c_str(), 100.0 * plan.coverage.along,
                  100.0 * plan.coverage.across, 100.0 * plan.coverage.both, static_cast<unsigned long long>(plan.coverage.columns));
    return text;
}

GprVolumeResult buildGprVolume(const GprSurvey& survey, const ProgressCallback& progress) {
    if (survey.lines.empty()) throw Error("the survey has no lines");
    if (survey.lines.size() > kMaxGprLines) throw LimitError("a GPR survey of more than " + std::to_string(kMaxGprLines) + " lines");
    std::vector<GprProfile> profiles;
    std::vector<GprLineShape> shapes;
    for (std::size_t i = 0; i < survey.lines.size(); ++i) {
        profiles.push_back(loadLine(survey.lines[i]));
        const GprProfile& p = profiles.back();
        shapes.push_back({p.traceCount, p.samplesPerTrace, p.sampleIntervalNs, p.relativePermittivity});
        reportProgress(progress, 0.4 * static_cast<double>(i + 1) / static_cast<double>(survey.lines.size()), "reading lines");
    }
    GprGridPlan plan = planGprGrid(survey, shapes);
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
    auto volume = std::make_shared<Volume>(dims, ScalarType::Float32);
    const auto values = volume->mutableValues<float>();
    std::fill(values.begin(), values.end(), std::numeric_limits<float>::quiet_NaN());
    const double dd = plan.spacing.z;
    const double deepest = static_cast<double>(dims[2] - 1) * dd;
    // The sample index of every level k in each line's profile.
    const auto sampleOf = [&](const GprProfile& p, std::uint64_t k) {
        return 2.0 * (deepest - static_cast<double>(k) * dd) / plan.velocity / p.sampleIntervalNs;
    };
    const auto setValue = [&](const ColumnPick& pick, std::uint64_t k) {
        const GprProfile& p0 = profiles[plan.lines[pick.first.placed].line];
        const double v0 = sampleProfile(p0, pick.first.trace, sampleOf(p0, k));
        if (pick.weight == 0.0) return v0;
        const GprProfile& p1 = profiles[plan.lines[pick.second.placed].line];
        return (1.0 - pick.weight) * v0 + pick.weight * sampleProfile(p1, pick.second.trace, sampleOf(p1, k));
    };
    const bool useAlong = survey.combine != GprCombine::Across, useAcross = survey.combine != GprCombine::Along;
    const double passes = (useAlong && plan.alongLines ? 1.0 : 0.0) + (useAcross && plan.acrossLines ? 1.0 : 0.0);
    double passesDone = 0.0;
    const auto row = [&](std::uint64_t o, std::uint64_t count) {
        reportProgress(progress, 0.8 + 0.2 * (passesDone + static_cast<double>(o + 1) / static_cast<double>(count)) / std::max(passes, 1.0), "gridding");
    };
    if (useAlong && plan.alongLines > 0) {
        forEachReachedColumn(plan, GprLineSet::Along, [&](std::uint64_t i, std::uint64_t j, const ColumnPick& pick) {
            for (std::uint64_t k = 0; k < dims[2]; ++k) values[volume->linearIndex(i, j, k)] = static_cast<float>(setValue(pick, k));
        }, row);
        passesDone += 1.0;
    }
    if (useAcross && plan.acrossLines > 0) {
        // Where the Along lines gave a value too, the voxel is the mean of both directions.
        forEachReachedColumn(plan, GprLineSet::Across, [&](std::uint64_t i, std::uint64_t j, const ColumnPick& pick) {
            for (std::uint64_t k = 0; k < dims[2]; ++k) {
                float& out = values[volume->linearIndex(i, j, k)];
                const double v = setValue(pick, k);
                if (std::isnan(v)) continue;
                out = static_cast<float>(std::isnan(out) ? v : 0.5 * (static_cast<double>(out) + v));
            }
        }, row);
    }
    volume->setSpacing(plan.spacing);
    volume->setDirection(plan.direction);
    volume->setOrigin(plan.origin);
    volume->setName(survey.name);
    result.volume = std::move(volume);
    result.plan = std::move(plan);
    return result;
}

}  // namespace bauvox::importers
