#include "bauvox/registration/ControlPointReader.hpp"

#include <array>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

#include "bauvox/core/AtomicFile.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/JsonNode.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/core/TextFile.hpp"

namespace bauvox::registration {

namespace fs = std::filesystem;

namespace {

constexpr std::array<std::string_view, 7> kColumns{"name",       "local_x",    "local_y",   "local_z",
                                                   "building_x", "building_y", "building_z"};

}  // namespace

std::vector<ControlPoint> parseControlPointCsv(std::string_view text, const fs::path& file) {
    std::vector<ControlPoint> points;
    std::array<std::size_t, 7> column{};
    bool haveHeader = false;
    char delimiter = ',';
    std::map<std::string, std::size_t> firstLine;
    std::size_t lineNumber = 0;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        const std::string_view line = delimited::trimLine(text.substr(start, end - start));
        start = end + 1;
        ++lineNumber;
        if (line.empty() || line.front() == '#') continue;
        const std::string where = "line " + std::to_string(lineNumber) + ": ";
        if (!haveHeader) {
            delimiter = delimited::detectDelimiter(line);
            const auto names = delimited::splitFields(line, delimiter);
            for (std::size_t c = 0; c < kColumns.size(); ++c) {
                std::size_t found = names.size();
                for (std::size_t i = 0; i < names.size(); ++i) {
                    if (delimited::lowerCase(names[i]) == kColumns[c]) {
                        if (found != names.size()) {
                            throw FileError(file, where + "column " + quoteForMessage(std::string(kColumns[c])) + " appears twice");
                        }
                        found = i;
                    }
                }
                if (found == names.size()) {
                    throw FileError(file, where + "the header lacks the column \"" + std::string(kColumns[c]) +
                                              "\" (needs name,local_x,local_y,local_z,building_x,building_y,building_z)");
                }
                column[c] = found;
            }
            haveHeader = true;
            continue;
        }
        const auto fields = delimited::splitFields(line, delimiter);
        ControlPoint point;
        std::array<double, 6> values{};
        for (std::size_t c = 0; c < kColumns.size(); ++c) {
            if (column[c] >= fields.size()) {
                throw FileError(file, where + "has " + std::to_string(fields.size()) + " fields, column \"" +
                                          std::string(kColumns[c]) + "\" is missing");
            }
            const std::string& field = fields[column[c]];
            if (c == 0) {
                if (field.empty()) throw FileError(file, where + "the control point has no name");
                point.name = field;
                continue;
            }
            const auto v = delimited::parseNumber(field);
            if (!v) {
                throw FileError(file, where + std::string(kColumns[c]) + ": " + quoteForMessage(field) + " is not a number");
            }
            values[c - 1] = *v;
        }
        point.local = {values[0], values[1], values[2]};
        point.building = {values[3], values[4], values[5]};
        if (const auto it = firstLine.find(point.name); it != firstLine.end()) {
            throw FileError(file, where + "control point " + quoteForMessage(point.name) + " is already given on line " +
                                      std::to_string(it->second));
        }
        firstLine.emplace(point.name, lineNumber);
        if (points.size() == kMaxControlPoints) {
            throw FileError(file, where + "more than " + std::to_string(kMaxControlPoints) + " control points");
        }
        points.push_back(std::move(point));
    }
    if (!haveHeader) throw FileError(file, "is empty: expected a header row and one row per control point");
    if (points.empty()) throw FileError(file, "has a header but no control points");
    return points;
}

void writeControlPointsCsv(const fs::path& file, std::span<const ControlPoint> points) {
    writeFileAtomically(file, [&](std::ostream& out) {
        out << "name,local_x,local_y,local_z,building_x,building_y,building_z\n";
        char line[512];
        for (const ControlPoint& p : points) {
            const bool needsQuotes = p.name.find_first_of(",\"") != std::string::npos;
            std::string name = p.name;
            if (needsQuotes) {
                name.clear();
                for (char c : p.name) name += c == '"' ? std::string("\"\"") : std::string(1, c);
                name = quoteForMessage(name);
            }
            std::snprintf(line, sizeof line, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p.local.x, p.local.y, p.local.z,
                          p.building.x, p.building.y, p.building.z);
            out << name << line;
        }
    });
}

ControlPointFile readControlPoints(const fs::path& file) {
    const std::string text = readSmallTextFile(file, "control-point file");
    const std::string_view trimmed = delimited::trimLine(text);
    std::string ext = delimited::lowerCase(file.extension().string());
    ControlPointFile out;
    if (ext == ".json" || (!trimmed.empty() && trimmed.front() == '{')) {
        LayerRegistration registration;
        bool namesModel = false;
        try {
            const nlohmann::json document = parseJsonDocument(text);
            namesModel = document.is_object() && document.contains("model");
            registration = parseRegistration(text);
        } catch (const SceneError& e) {
            throw FileError(file, e.what());
        }
        if (registration.points.size() > kMaxControlPoints) {
            throw FileError(file, "more than " + std::to_string(kMaxControlPoints) + " control points");
        }
        out.points = std::move(registration.points);
        // parseRegistration defaults the model; report it only when the file names one.
        if (namesModel) out.model = registration.model;
        return out;
    }
    out.points = parseControlPointCsv(text, file);
    return out;
}

}  // namespace bauvox::registration
