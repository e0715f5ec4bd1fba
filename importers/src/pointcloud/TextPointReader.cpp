// Point clouds as delimited text (XYZ, CSV, TXT, PTS, ASC): one point per line, a header row
// optional, the delimiter detected from the first data line.

#include <algorithm>
#include <array>
#include <cstring>

#include "../ByteCursor.hpp"
#include "CloudBuilder.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/MessageText.hpp"

namespace bauvox::importers::detail {

namespace fs = std::filesystem;

namespace {

struct Line {
    std::string_view text;
    std::size_t number;
};

/// Iterates over the lines of @p data that are neither blank nor comments.
class LineReader {
public:
    LineReader(std::span<const char> data, const fs::path& file) : lines_(data, file) {}
    bool next(Line& out) {
        std::string_view text;
        while (lines_.next(text)) {
            if (delimited::isCommentOrBlank(text)) continue;
            out = {text, lines_.lineNumber()};
            return true;
        }
        return false;
    }
    std::size_t position() const noexcept { return lines_.position(); }

private:
    LineCursor lines_;
};

bool allNumbers(const std::vector<std::string>& fields) {
    for (const std::string& f : fields) {
        if (!delimited::parseNumber(f)) return false;
    }
    return !fields.empty();
}

}  // namespace

PointCloudFile readTextPoints(const fs::path& file, std::span<const char> bytes, const PointCloudReadOptions& options) {
    LineReader lines(bytes, file);
    Line first;
    if (!lines.next(first)) throw FileError(file, "has no points");
    const char delimiter = delimited::detectDelimiter(first.text);
    std::vector<std::string> firstFields = delimited::splitFields(first.text, delimiter);
    const bool header = !allNumbers(firstFields);

    std::vector<std::string> columnNames;
    if (!options.columns.empty()) {
        columnNames = options.columns;
    } else if (header) {
        for (std::string& name : firstFields) {
            std::string n = name;
            if (n.rfind("//", 0) == 0) n = n.substr(2);  // CloudCompare's "//X"
            columnNames.push_back(delimited::lowerCase(delimited::trimLine(n)));
        }
    } else {
        for (std::size_t i = 0; i < firstFields.size(); ++i) {
            columnNames.push_back(i < 3 ? std::string(1, static_cast<char>('x' + i)) : "column" + std::to_string(i + 1));
        }
    }
    std::array<std::ptrdiff_t, 3> xyz{-1, -1, -1};
    std::vector<std::string> fieldNames;
    std::vector<std::size_t> fieldColumns;
    for (std::size_t i = 0; i < columnNames.size(); ++i) {
        const std::string& n = columnNames[i];
        if (n.empty() || n == "-") continue;
        if (n == "x" || n == "y" || n == "z") {
            const auto axis = static_cast<std::size_t>(n[0] - 'x');
            if (xyz[axis] >= 0) throw FileError(file, "column " + quoteForMessage(n) + " appears twice");
            xyz[axis] = static_cast<std::ptrdiff_t>(i);
        } else {
            fieldNames.push_back(n);
            fieldColumns.push_back(i);
        }
    }
    if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) {
        throw FileError(file, header && options.columns.empty()
                                  ? "the header row names no x, y and z columns (name them with --columns, e.g. x,y,z,value)"
                                  : "the columns need x, y and z");
    }
    const std::size_t needed = static_cast<std::size_t>(std::max({xyz[0], xyz[1], xyz[2]})) + 1;
    std::size_t minimumColumns = needed;
    for (std::size_t c : fieldColumns) minimumColumns = std::max(minimumColumns, c + 1);

    CloudBuilder builder(file, fieldNames);
    std::vector<double> values(fieldNames.size());
    std::vector<double> row;
    const auto take = [&](const Line& line) {
        const auto fields = delimited::splitFields(line.text, delimiter);
        const std::string where = "line " + std::to_string(line.number) + ": ";
        if (fields.size() < minimumColumns) {
            throw FileError(file, where + "has " + std::to_string(fields.size()) + " columns, expected at least " +
                                      std::to_string(minimumColumns));
        }
        const auto number = [&](std::size_t column) {
            const auto v = delimited::parseNumber(fields[column]);
            if (!v) {
                throw FileError(file, where + "column " + std::to_string(column + 1) + " (" + quoteForMessage(columnNames[column]) +
                                          "): " + quoteForMessage(fields[column]) + " is not a number");
            }
            return *v;
        };
        for (std::size_t f = 0; f < fieldColumns.size(); ++f) values[f] = number(fieldColumns[f]);
        builder.add({number(static_cast<std::size_t>(xyz[0])), number(static_cast<std::size_t>(xyz[1])),
                     number(static_cast<std::size_t>(xyz[2]))},
                    values.data());
    };
    if (!header) take(first);
    Line line;
    std::uint64_t done = 0;
    while (lines.next(line)) {
        take(line);
        if (options.progress && (++done & 0xFFFF) == 0) {
            reportProgress(options.progress, static_cast<double>(lines.position()) / static_cast<double>(bytes.size()), "reading");
        }
    }
    return builder.finish("text");
}

}  // namespace bauvox::importers::detail
