#include "ifc/StepHeader.hpp"

#include <algorithm>
#include <cctype>

#include "bauvox/core/Error.hpp"

namespace bauvox::importers::ifc {

namespace {

constexpr std::string_view kMagic = "ISO-10303-21;";
constexpr std::string_view kEnd = "END-ISO-10303-21;";
/// The header section is small; searching further would scan the whole DATA section.
constexpr std::size_t kHeaderSearchLimit = 64 * 1024;

bool startsWith(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

std::string_view trimLeft(std::string_view s) {
    if (startsWith(s, "\xEF\xBB\xBF")) s.remove_prefix(3);  // UTF-8 byte order mark
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    return s;
}

std::string upper(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::toupper(c); });
    return out;
}

}  // namespace

StepHeader checkStepHeader(const std::filesystem::path& file, std::string_view content) {
    const std::string_view body = trimLeft(content);
    if (startsWith(body, "PK")) throw FileError(file, "a zipped IFC (ifcZIP) is not read: unzip it first");
    if (startsWith(body, "<")) throw FileError(file, "IFC-XML is not read: export the model as an IFC STEP file");
    if (!startsWith(body, kMagic)) {
        throw FileError(file, "not an IFC STEP file: it does not start with \"ISO-10303-21;\"");
    }

    const std::string_view head = body.substr(0, std::min(body.size(), kHeaderSearchLimit));
    const std::size_t schemaAt = upper(head).find("FILE_SCHEMA");
    if (schemaAt == std::string::npos) throw FileError(file, "no FILE_SCHEMA in the STEP header");
    const std::size_t open = head.find('\'', schemaAt);
    const std::size_t close = open == std::string_view::npos ? open : head.find('\'', open + 1);
    if (close == std::string_view::npos) throw FileError(file, "FILE_SCHEMA in the STEP header names no schema");
    StepHeader header;
    header.schema = upper(head.substr(open + 1, close - open - 1));

    // IFC++ (2019) implements IFC4 and maps IFC2X3 onto it; IFC4X1..IFC4X3 add entities it does
    // not know, IFC2X2 and older lack ones it expects.
    const bool ifc2x3 = startsWith(header.schema, "IFC2X3");
    const bool ifc4 = header.schema == "IFC4" || startsWith(header.schema, "IFC4_ADD");
    if (!ifc2x3 && !ifc4) {
        throw FileError(file, "schema " + header.schema + " is not supported (IFC2X3 and IFC4 are read)");
    }
    if (ifc2x3) header.schema = "IFC2X3";
    if (ifc4) header.schema = "IFC4";

    if (body.find("DATA;") == std::string_view::npos) {
        throw FileError(file, "no DATA section");
    }
    // A complete file ends with END-ISO-10303-21; (then at most whitespace).
    std::string_view tail = content;
    while (!tail.empty() && std::isspace(static_cast<unsigned char>(tail.back()))) tail.remove_suffix(1);
    if (tail.size() < kEnd.size() || tail.substr(tail.size() - kEnd.size()) != kEnd) {
        throw FileError(file, "truncated: the file does not end with \"END-ISO-10303-21;\"");
    }
    return header;
}

}  // namespace bauvox::importers::ifc
