#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <type_traits>

namespace bauvox {

/// The element type of a volume's voxels. The names (scalarTypeName) are the ones used in
/// `bauvox info --json` and in file sidecars, and are stable.
enum class ScalarType : std::uint8_t { UInt8, Int8, UInt16, Int16, UInt32, Int32, Float32, Float64 };

/// Bytes per voxel of @p type.
std::size_t scalarSize(ScalarType type) noexcept;

/// Stable lower-case name: "uint8", "int8", "uint16", "int16", "uint32", "int32", "float32", "float64".
std::string_view scalarTypeName(ScalarType type) noexcept;

/// Inverse of scalarTypeName; nullopt for an unknown name.
std::optional<ScalarType> scalarTypeFromName(std::string_view name) noexcept;

/// True for Float32 and Float64 (the types that can hold NaN, used as "no data").
bool isFloatingPoint(ScalarType type) noexcept;

/// The C++ type of each ScalarType, for generic code: ScalarTraits<ScalarType::UInt16>::Type is
/// std::uint16_t. scalarTypeOf<T>() is the reverse mapping.
template <ScalarType S> struct ScalarTraits;
template <> struct ScalarTraits<ScalarType::UInt8> { using Type = std::uint8_t; };
template <> struct ScalarTraits<ScalarType::Int8> { using Type = std::int8_t; };
template <> struct ScalarTraits<ScalarType::UInt16> { using Type = std::uint16_t; };
template <> struct ScalarTraits<ScalarType::Int16> { using Type = std::int16_t; };
template <> struct ScalarTraits<ScalarType::UInt32> { using Type = std::uint32_t; };
template <> struct ScalarTraits<ScalarType::Int32> { using Type = std::int32_t; };
template <> struct ScalarTraits<ScalarType::Float32> { using Type = float; };
template <> struct ScalarTraits<ScalarType::Float64> { using Type = double; };

template <class T> constexpr ScalarType scalarTypeOf() noexcept {
    if constexpr (std::is_same_v<T, std::uint8_t>) return ScalarType::UInt8;
    else if constexpr (std::is_same_v<T, std::int8_t>) return ScalarType::Int8;
    else if constexpr (std::is_same_v<T, std::uint16_t>) return ScalarType::UInt16;
    else if constexpr (std::is_same_v<T, std::int16_t>) return ScalarType::Int16;
    else if constexpr (std::is_same_v<T, std::uint32_t>) return ScalarType::UInt32;
    else if constexpr (std::is_same_v<T, std::int32_t>) return ScalarType::Int32;
    else if constexpr (std::is_same_v<T, float>) return ScalarType::Float32;
    else {
        static_assert(std::is_same_v<T, double>, "not a voxel scalar type");
        return ScalarType::Float64;
    }
}

/// Calls @p f with a value of the C++ type that @p type stands for (f(std::uint8_t{}) etc.), so a
/// generic lambda can be instantiated once per scalar type: visitScalarType(t, [&]<class T>(T) {...}).
template <class F> decltype(auto) visitScalarType(ScalarType type, F&& f) {
    switch (type) {
        case ScalarType::UInt8: return f(std::uint8_t{});
        case ScalarType::Int8: return f(std::int8_t{});
        case ScalarType::UInt16: return f(std::uint16_t{});
        case ScalarType::Int16: return f(std::int16_t{});
        case ScalarType::UInt32: return f(std::uint32_t{});
        case ScalarType::Int32: return f(std::int32_t{});
        case ScalarType::Float32: return f(float{});
        case ScalarType::Float64: break;
    }
    return f(double{});
}

}  // namespace bauvox
