#include "bauvox/core/ScalarType.hpp"

#include <array>
#include <utility>

namespace bauvox {

namespace {
constexpr std::array<std::pair<ScalarType, std::string_view>, 8> kNames{{
    {ScalarType::UInt8, "uint8"},
    {ScalarType::Int8, "int8"},
    {ScalarType::UInt16, "uint16"},
    {ScalarType::Int16, "int16"},
    {ScalarType::UInt32, "uint32"},
    {ScalarType::Int32, "int32"},
    {ScalarType::Float32, "float32"},
    {ScalarType::Float64, "float64"},
}};
}  // namespace

std::size_t scalarSize(ScalarType type) noexcept {
    return visitScalarType(type, []<class T>(T) { return sizeof(T); });
}

std::string_view scalarTypeName(ScalarType type) noexcept {
    for (const auto& [t, name] : kNames) {
        if (t == type) return name;
    }
    return "float64";
}

std::optional<ScalarType> scalarTypeFromName(std::string_view name) noexcept {
    for (const auto& [t, n] : kNames) {
        if (n == name) return t;
    }
    return std::nullopt;
}

bool isFloatingPoint(ScalarType type) noexcept {
    return type == ScalarType::Float32 || type == ScalarType::Float64;
}

}  // namespace bauvox
