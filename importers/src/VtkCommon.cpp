#include "VtkCommon.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"

namespace bauvox::importers::detail {

namespace {
template <class T> double load(const std::byte* bytes) noexcept {
    T t;
    std::memcpy(&t, bytes, sizeof t);
    return static_cast<double>(t);
}
}  // namespace

ArraySelection parseArraySelection(std::string_view text) {
    ArraySelection s{std::string(text), -1};
    if (text.size() >= 3 && text.back() == ']') {
        const auto open = text.rfind('[');
        if (open != std::string_view::npos && open > 0) {
            int k = -1;
            const std::string_view digits = text.substr(open + 1, text.size() - open - 2);
            const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), k);
            if (ec == std::errc{} && p == digits.data() + digits.size() && k >= 0 && k < 1000) {
                s.name = std::string(text.substr(0, open));
                s.component = k;
            }
        }
    }
    return s;
}

std::size_t chooseArray(const std::filesystem::path& file, const std::vector<VtkArrayInfo>& arrays,
                        const ArraySelection& selection, std::size_t defaultIndex) {
    if (arrays.empty()) throw FileError(file, "has no point-data arrays");
    std::size_t index = defaultIndex;
    if (!selection.name.empty()) {
        const auto it = std::find_if(arrays.begin(), arrays.end(), [&](const VtkArrayInfo& a) { return a.name == selection.name; });
        if (it == arrays.end()) {
            std::string names;
            for (const VtkArrayInfo& a : arrays) names += (names.empty() ? "" : ", ") + escapeForMessage(a.name);
            throw FileError(file, "no point-data array named " + quoteForMessage(selection.name) + " (arrays: " + names + ")");
        }
        index = static_cast<std::size_t>(it - arrays.begin());
    }
    if (selection.component >= arrays[index].components) {
        throw FileError(file, "array " + quoteForMessage(arrays[index].name) + " has " + std::to_string(arrays[index].components) +
                                  " component(s); component " + std::to_string(selection.component) + " does not exist");
    }
    return index;
}

ScalarType reducedType(io::SampleType type) noexcept {
    switch (type) {
        case io::SampleType::UInt32:
        case io::SampleType::Int32:
        case io::SampleType::UInt64:
        case io::SampleType::Int64:
        case io::SampleType::Float64: return ScalarType::Float64;
        case io::SampleType::UInt8:
        case io::SampleType::Int8:
        case io::SampleType::UInt16:
        case io::SampleType::Int16:
        case io::SampleType::Float32:
        case io::SampleType::Bit: return ScalarType::Float32;
    }
    return ScalarType::Float32;
}

void pushBinaryValues(std::span<const std::byte> bytes, io::SampleType type, io::Endian order, std::uint64_t count,
                      TupleReducer& reducer) {
    if (type == io::SampleType::Bit) {
        for (std::uint64_t i = 0; i < count; ++i) {
            const auto byte = std::to_integer<unsigned>(bytes[static_cast<std::size_t>(i / 8)]);
            reducer.push(static_cast<double>((byte >> (7 - i % 8)) & 1u));
        }
        return;
    }
    const std::size_t size = io::sampleSize(type);
    std::byte v[8];
    for (std::uint64_t i = 0; i < count; ++i) {
        std::memcpy(v, bytes.data() + i * size, size);
        if (order != io::kNativeEndian) std::reverse(v, v + size);
        double value = 0;
        switch (type) {
            case io::SampleType::UInt8: value = load<std::uint8_t>(v); break;
            case io::SampleType::Int8: value = load<std::int8_t>(v); break;
            case io::SampleType::UInt16: value = load<std::uint16_t>(v); break;
            case io::SampleType::Int16: value = load<std::int16_t>(v); break;
            case io::SampleType::UInt32: value = load<std::uint32_t>(v); break;
            case io::SampleType::Int32: value = load<std::int32_t>(v); break;
            case io::SampleType::UInt64: value = load<std::uint64_t>(v); break;
            case io::SampleType::Int64: value = load<std::int64_t>(v); break;
            case io::SampleType::Float32: value = load<float>(v); break;
            case io::SampleType::Float64: value = load<double>(v); break;
            case io::SampleType::Bit: break;
        }
        reducer.push(value);
    }
}

}  // namespace bauvox::importers::detail
