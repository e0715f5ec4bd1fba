#include "MeshSeries.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "../io/InputFile.hpp"
#include "../io/TextParsing.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/JsonNode.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/Progress.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/core/TextFile.hpp"

namespace bauvox::importers::detail {

namespace fs = std::filesystem;

namespace {

/// A time as messages write it ("0.5", "1000").
std::string timeText(double t) {
    return JsonNode::format(t);
}

/// One entry of an index before steps are formed: its time, part and the name as written.
struct SeriesEntry {
    double time = 0.0;
    std::uint64_t part = 0;
    std::string name;
    /// Where the entry is, for messages ("DataSet 3", "files[2]").
    std::string where;
};

/// The file @p name (as the index writes it) resolved against @p folder. A series is a file the
/// user points at, naming siblings: names stay inside its folder, so a downloaded index cannot
/// make bauvox open /etc/... or ../../elsewhere (symbolic links inside the folder are followed:
/// whoever made the folder placed them).
fs::path resolveEntry(const fs::path& file, const SeriesEntry& entry) {
    const std::string quoted = quoteForMessage(entry.name);
    if (entry.name.empty()) throw FileError(file, entry.where + ": the file name is empty");
    if (entry.name.find('\0') != std::string::npos) throw FileError(file, entry.where + ": the file name " + quoted + " holds a NUL byte");
    const fs::path name(entry.name);
    if (name.has_root_path()) {
        throw FileError(file, entry.where + ": the file name " + quoted + " is absolute; series entries must be relative to the series file's folder");
    }
    const fs::path normal = name.lexically_normal();
    if (normal.empty() || normal == "." || *normal.begin() == "..") {
        throw FileError(file, entry.where + ": the file name " + quoted + " leaves the series file's folder");
    }
    return io::folderOf(file) / normal;
}

std::string lowerAscii(std::string_view text) {
    std::string out(text);
    for (char& c : out) {
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    }
    return out;
}

/// The value of XML attribute text with its five predefined entities decoded.
std::string decodeXmlText(const fs::path& file, const std::string& where, std::string_view raw) {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
        if (raw[i] != '&') {
            out += raw[i];
            continue;
        }
        const std::size_t end = raw.find(';', i);
        const std::string_view entity = raw.substr(i, end == std::string_view::npos ? 8 : end - i + 1);
        if (entity == "&amp;") out += '&';
        else if (entity == "&lt;") out += '<';
        else if (entity == "&gt;") out += '>';
        else if (entity == "&quot;") out += '"';
        else if (entity == "&apos;") out += '\'';
        else throw FileError(file, where + ": unknown XML entity " + quoteForMessage(entity));
        i = end;
    }
    return out;
}

/// The attributes of the tag whose name ends at @p at (up to its `>`), name -> raw value.
std::map<std::string, std::string> parseAttributes(const fs::path& file, const std::string& where, std::string_view text, std::size_t at) {
    std::map<std::string, std::string> out;
    auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    while (true) {
        while (at < text.size() && blank(text[at])) ++at;
        if (at >= text.size()) throw FileError(file, where + ": the tag does not end");
        if (text[at] == '>' || text.substr(at, 2) == "/>") return out;
        const std::size_t nameStart = at;
        while (at < text.size() && !blank(text[at]) && text[at] != '=' && text[at] != '>' && text[at] != '/') ++at;
        const std::string name(text.substr(nameStart, at - nameStart));
        while (at < text.size() && blank(text[at])) ++at;
        if (name.empty() || at >= text.size() || text[at] != '=') {
            throw FileError(file, where + ": malformed attribute " + quoteForMessage(text.substr(nameStart, std::min<std::size_t>(at - nameStart + 1, 40))));
        }
        ++at;
        while (at < text.size() && blank(text[at])) ++at;
        if (at >= text.size() || (text[at] != '"' && text[at] != '\'')) throw FileError(file, where + ": attribute " + quoteForMessage(name) + " has no quoted value");
        const char quote = text[at++];
        const std::size_t close = text.find(quote, at);
        if (close == std::string_view::npos) throw FileError(file, where + ": attribute " + quoteForMessage(name) + " is not closed");
        if (!out.emplace(lowerAscii(name), decodeXmlText(file, where, text.substr(at, close - at))).second) {
            throw FileError(file, where + ": attribute " + quoteForMessage(name) + " appears twice");
        }
        at = close + 1;
    }
}

/// The DataSet elements of a ParaView data collection.
std::vector<SeriesEntry> parseCollection(const fs::path& file, std::string_view text) {
    if (!isParaViewCollectionHead(text.substr(0, 4096))) throw FileError(file, "not a ParaView data collection: no <VTKFile type=\"Collection\">");
    std::vector<SeriesEntry> entries;
    std::size_t lastTagEnd = 0;
    for (std::size_t at = text.find('<'); at != std::string_view::npos; at = text.find('<', at + 1)) {
        if (text.substr(at, 4) == "<!--") {
            const std::size_t end = text.find("-->", at + 4);
            if (end == std::string_view::npos) throw FileError(file, "a comment does not end");
            at = end + 2;
            continue;
        }
        if (text.substr(at, 8) != "<DataSet") continue;
        if (at + 8 < text.size() && text[at + 8] != ' ' && text[at + 8] != '\t' && text[at + 8] != '\n' && text[at + 8] != '\r' && text[at + 8] != '/') continue;
        if (entries.size() == kMaxSeriesEntries) {
            throw FileError(file, "more than " + std::to_string(kMaxSeriesEntries) + " DataSet entries (the most a series may list)");
        }
        SeriesEntry entry;
        entry.where = "DataSet " + std::to_string(entries.size());
        const auto attributes = parseAttributes(file, entry.where, text, at + 8);
        const auto fileName = attributes.find("file");
        if (fileName == attributes.end()) throw FileError(file, entry.where + ": no file attribute");
        entry.name = fileName->second;
        // ParaView reads a DataSet without a timestep as time 0.
        if (const auto t = attributes.find("timestep"); t != attributes.end()) entry.time = io::parseFinite(file, entry.where + " timestep", io::trim(t->second));
        if (const auto p = attributes.find("part"); p != attributes.end()) entry.part = io::parseCount(file, entry.where + " part", io::trim(p->second));
        entries.push_back(std::move(entry));
        lastTagEnd = text.find('>', at);
    }
    if (entries.empty()) throw FileError(file, "the collection lists no DataSet");
    // A cut file can end right after a DataSet and look whole: the closing tags must follow.
    const std::size_t close = text.find("</Collection>", lastTagEnd);
    if (close == std::string_view::npos || text.find("</VTKFile>", close) == std::string_view::npos) {
        throw FileError(file, "the collection does not end (no </Collection> and </VTKFile> after the last DataSet): truncated?");
    }
    return entries;
}

/// The files of a VTK file-series JSON ({"file-series-version": "1.0", "files": [{"name", "time"}]}).
std::vector<SeriesEntry> parseFileSeries(const fs::path& file, std::string_view text) {
    try {
        const nlohmann::json document = parseJsonDocument(text);
        const JsonNode root(document, "");
        root.expectObject();
        const std::string version = root.at("file-series-version").string();
        if (version != "1.0") root.at("file-series-version").fail("version " + quoteForMessage(version) + " is not 1.0, the one bauvox reads");
        const std::vector<JsonNode> files = root.at("files").elements(1);
        if (files.size() > kMaxSeriesEntries) {
            root.at("files").fail(std::to_string(files.size()) + " entries, more than the " + std::to_string(kMaxSeriesEntries) + " a series may list");
        }
        std::vector<SeriesEntry> entries;
        for (const JsonNode& f : files) {
            f.expectObject();
            entries.push_back({f.at("time").number(), 0, f.at("name").string(), f.path()});
        }
        return entries;
    } catch (const SceneError& e) {
        throw FileError(file, e.what());
    }
}

/// Appends @p part's cells, points and single-step fields to @p into (one time of a multi-part
/// series). The parts must have the same fields.
void appendPart(const fs::path& file, const std::string& where, UnstructuredMesh& into, const UnstructuredMesh& part) {
    const std::uint64_t pointBase = into.points.size();
    const std::uint64_t faceBase = into.faceOffsets.size() - 1;
    const std::uint64_t cellPointBase = into.cellPoints.size();
    const std::uint64_t polyFaceBase = into.polyFaces.size();
    const std::uint64_t facePointBase = into.facePoints.size();
    into.points.insert(into.points.end(), part.points.begin(), part.points.end());
    into.shapes.insert(into.shapes.end(), part.shapes.begin(), part.shapes.end());
    for (const std::uint64_t id : part.cellPoints) into.cellPoints.push_back(id + pointBase);
    for (std::size_t c = 1; c < part.cellOffsets.size(); ++c) into.cellOffsets.push_back(cellPointBase + part.cellOffsets[c]);
    for (const std::uint64_t face : part.polyFaces) into.polyFaces.push_back(face + faceBase);
    for (std::size_t c = 1; c < part.polyFaceOffsets.size(); ++c) into.polyFaceOffsets.push_back(polyFaceBase + part.polyFaceOffsets[c]);
    for (const std::uint64_t id : part.facePoints) into.facePoints.push_back(id + pointBase);
    for (std::size_t f = 1; f < part.faceOffsets.size(); ++f) into.faceOffsets.push_back(facePointBase + part.faceOffsets[f]);
    into.skippedCells += part.skippedCells;
    auto fieldNames = [](const UnstructuredMesh& m) {
        std::string names;
        for (const UnstructuredField& f : m.fields) names += (names.empty() ? "" : ", ") + escapeForMessage(f.name);
        return names;
    };
    if (part.fields.size() != into.fields.size()) {
        throw FileError(file, where + ": the parts of one time have different fields (" + fieldNames(into) + " and " + fieldNames(part) + ")");
    }
    for (UnstructuredField& field : into.fields) {
        const UnstructuredField* other = nullptr;
        for (const UnstructuredField& f : part.fields) {
            if (f.name == field.name && f.location == field.location) other = &f;
        }
        if (!other || other->components != field.components) {
            throw FileError(file, where + ": the parts of one time have different fields (" + fieldNames(into) + " and " + fieldNames(part) + ")");
        }
        field.steps[0].insert(field.steps[0].end(), other->steps[0].begin(), other->steps[0].end());
    }
}

bool sameGeometry(const UnstructuredMesh& a, const UnstructuredMesh& b) {
    return a.points == b.points && a.shapes == b.shapes && a.cellOffsets == b.cellOffsets && a.cellPoints == b.cellPoints &&
           a.polyFaceOffsets == b.polyFaceOffsets && a.polyFaces == b.polyFaces && a.faceOffsets == b.faceOffsets && a.facePoints == b.facePoints;
}

std::uint64_t fieldBytes(const UnstructuredMesh& mesh) {
    std::uint64_t bytes = 0;
    for (const UnstructuredField& f : mesh.fields) {
        for (const std::vector<float>& s : f.steps) bytes += s.size() * sizeof(float);
    }
    return bytes;
}

}  // namespace

bool isParaViewCollectionHead(std::string_view head) noexcept {
    const std::size_t root = head.find("<VTKFile");
    if (root == std::string_view::npos) return false;
    const std::size_t end = head.find('>', root);
    const std::string_view tag = head.substr(root, end == std::string_view::npos ? std::string_view::npos : end - root);
    return tag.find(" type=\"Collection\"") != std::string_view::npos || tag.find(" type='Collection'") != std::string_view::npos;
}

bool isFileSeriesHead(std::string_view head) noexcept {
    const std::size_t open = head.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
    return open != std::string_view::npos && head[open] == '{' && head.find("\"file-series-version\"") != std::string_view::npos;
}

std::optional<MeshSeriesFormat> meshSeriesFormat(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return std::nullopt;
    io::InputFile in(file);
    const std::string head = in.head(4096);
    if (isParaViewCollectionHead(head)) return MeshSeriesFormat::ParaViewCollection;
    if (isFileSeriesHead(head)) return MeshSeriesFormat::FileSeriesJson;
    return std::nullopt;
}

std::vector<MeshSeriesStep> readMeshSeriesIndex(const fs::path& file, MeshSeriesFormat format) {
    const std::string text = readSmallTextFile(file, "series file");
    std::vector<SeriesEntry> entries = [&] {
        switch (format) {
        case MeshSeriesFormat::ParaViewCollection: return parseCollection(file, text);
        case MeshSeriesFormat::FileSeriesJson: return parseFileSeries(file, text);
        }
        throw FileError(file, "unknown series format");
    }();
    // Writers list times in order, but nothing requires it (ParaView sorts them too).
    std::stable_sort(entries.begin(), entries.end(), [](const SeriesEntry& a, const SeriesEntry& b) {
        return a.time < b.time || (a.time == b.time && a.part < b.part);
    });
    std::vector<MeshSeriesStep> steps;
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const SeriesEntry& e = entries[i];
        if (i > 0 && entries[i - 1].time == e.time && entries[i - 1].part == e.part) {
            throw FileError(file, entries[i - 1].where + " and " + e.where + " are both time " + timeText(e.time) +
                                      (format == MeshSeriesFormat::ParaViewCollection ? " part " + std::to_string(e.part) : std::string()) +
                                      ": a time may appear once");
        }
        if (steps.empty() || steps.back().time != e.time) steps.push_back({e.time, {}});
        if (steps.back().parts.size() == kMaxSeriesPartsPerTime) {
            throw FileError(file, "time " + timeText(e.time) + " has more than " + std::to_string(kMaxSeriesPartsPerTime) + " parts");
        }
        steps.back().parts.push_back(resolveEntry(file, e));
    }
    return steps;
}

UnstructuredMesh readMeshSeries(const fs::path& file, MeshSeriesFormat format, const UnstructuredReadOptions& options) {
    const std::vector<MeshSeriesStep> steps = readMeshSeriesIndex(file, format);
    std::vector<std::size_t> chosen;
    if (options.timeStep) {
        if (*options.timeStep >= steps.size()) {
            throw FileError(file, "time step " + std::to_string(*options.timeStep) + " does not exist (the series has " + std::to_string(steps.size()) +
                                      (steps.size() == 1 ? " time)" : " times)"));
        }
        chosen.push_back(*options.timeStep);
    } else {
        for (std::size_t s = 0; s < steps.size(); ++s) chosen.push_back(s);
    }
    UnstructuredMesh series;
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        const MeshSeriesStep& step = steps[chosen[i]];
        const std::string where = "time " + timeText(step.time);
        UnstructuredMesh joined;
        for (std::size_t p = 0; p < step.parts.size(); ++p) {
            // This entry's share of the whole, so that a long entry reports (and can be cancelled).
            const double from = (static_cast<double>(i) + static_cast<double>(p) / static_cast<double>(step.parts.size())) / static_cast<double>(chosen.size());
            const double to = from + 1.0 / (static_cast<double>(step.parts.size()) * static_cast<double>(chosen.size()));
            reportProgress(options.progress, from, "reading");
            ProgressCallback entryProgress;
            if (options.progress) {
                entryProgress = [&options, from, to](double f, std::string_view stage) { return options.progress(from + (to - from) * f, stage); };
            }
            const fs::path& part = step.parts[p];
            std::error_code ec;
            if (!fs::is_regular_file(part, ec)) {
                throw FileError(file, where + ": " + quoteForMessage(part.string()) + (fs::exists(part, ec) ? " is not a file" : " does not exist"));
            }
            if (isOpenFoamCase(part) || meshSeriesFormat(part)) {
                throw FileError(file, where + ": " + quoteForMessage(part.filename().string()) + " is a series or a case itself; an entry must be one mesh file");
            }
            UnstructuredMesh mesh = [&] {
                try {
                    return readUnstructuredMesh(part, {.timeStep = std::nullopt, .progress = entryProgress});
                } catch (const FileError& e) {
                    // The entry's own error (it names the entry's file) under the series' name.
                    throw FileError(file, where + ": " + e.what());
                }
            }();
            if (mesh.times.size() != 1) {
                throw FileError(file, where + ": " + quoteForMessage(part.filename().string()) + " holds " + std::to_string(mesh.times.size()) + " times; an entry must hold one");
            }
            if (p == 0) {
                joined = std::move(mesh);
            } else {
                appendPart(file, where, joined, mesh);
            }
        }
        if (i == 0) {
            // Every later step holds as many values as this one: refuse a series whose fields at
            // all its times exceed the memory cap before reading the rest.
            checkAllocation(checkedMultiply(fieldBytes(joined), chosen.size(), "series fields"),
                            "the fields at " + std::to_string(chosen.size()) + " times");
            series = std::move(joined);
            series.times = {step.time};
            continue;
        }
        if (!sameGeometry(series, joined)) {
            throw FileError(file, where + ": the mesh (" + std::to_string(joined.points.size()) + " points, " + std::to_string(joined.cellCount()) +
                                      " cells) differs from the one at time " + timeText(series.times.front()) + " (" +
                                      std::to_string(series.points.size()) + " points, " + std::to_string(series.cellCount()) +
                                      " cells); moving or changing meshes are not supported");
        }
        for (UnstructuredField& f : joined.fields) {
            UnstructuredField* into = nullptr;
            for (UnstructuredField& g : series.fields) {
                if (g.name == f.name && g.location == f.location) into = &g;
            }
            if (!into) {
                // First seen now: no values at the earlier times.
                series.fields.push_back({f.name, f.location, f.components, std::vector<std::vector<float>>(i)});
                into = &series.fields.back();
            } else if (into->components != f.components) {
                throw FileError(file, where + ": field " + quoteForMessage(f.name) + " has " + std::to_string(f.components) + " components, at time " +
                                          timeText(series.times.front()) + " " + std::to_string(into->components));
            }
            into->steps.push_back(std::move(f.steps[0]));
        }
        // Fields absent at this time: no values here.
        for (UnstructuredField& g : series.fields) g.steps.resize(i + 1);
        series.times.push_back(step.time);
    }
    // Cell fields before point fields, as every mesh reader orders them.
    std::stable_partition(series.fields.begin(), series.fields.end(), [](const UnstructuredField& f) { return f.location == FieldLocation::Cell; });
    return series;
}

}  // namespace bauvox::importers::detail
