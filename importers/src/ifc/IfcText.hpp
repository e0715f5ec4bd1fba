#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace bauvox::importers::ifc {

/// IFC++ decodes STEP strings (\X2\ escapes included) into wchar_t code points; bauvox speaks UTF-8.
inline std::string toUtf8(const std::wstring& text) {
    std::string out;
    out.reserve(text.size());
    for (const wchar_t wc : text) {
        auto c = static_cast<std::uint32_t>(wc);
        if (c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) c = 0xFFFD;  // not a code point
        if (c < 0x80) {
            out += static_cast<char>(c);
        } else if (c < 0x800) {
            out += static_cast<char>(0xC0 | (c >> 6));
            out += static_cast<char>(0x80 | (c & 0x3F));
        } else if (c < 0x10000) {
            out += static_cast<char>(0xE0 | (c >> 12));
            out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (c & 0x3F));
        } else {
            out += static_cast<char>(0xF0 | (c >> 18));
            out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
            out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (c & 0x3F));
        }
    }
    return out;
}

/// The UTF-8 text of an optional IFC++ string attribute (IfcLabel, IfcText, IfcIdentifier,
/// IfcGloballyUniqueId: all hold m_value); empty when the attribute is unset.
template <typename StringType>
std::string textOf(const std::shared_ptr<StringType>& attribute) {
    return attribute ? toUtf8(attribute->m_value) : std::string();
}

}  // namespace bauvox::importers::ifc
