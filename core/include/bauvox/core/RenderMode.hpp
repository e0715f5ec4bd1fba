#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace bauvox {

/// How a volume layer is turned into colour along each ray (the prototype's seven shader methods,
/// plus ParaView's minimum and average as siblings of maximum). The numeric values are shared
/// with the GLSL code (the renderer emits them as #defines), so append new modes at the end.
enum class RenderMode : std::uint8_t {
    Accumulation = 0,               ///< 1: integral of the value along the segment, then the TF
    Maximum = 1,                    ///< 2: largest value along the segment, then the TF
    Minimum = 2,                    ///< smallest value along the segment, then the TF
    Average = 3,                    ///< mean value along the segment, then the TF
    Boundary = 4,                   ///< 3: first threshold crossing, lit, opaque
    TransparentBoundary = 5,        ///< 4: every crossing, lit, composited
    CrossSection = 6,               ///< 5: TF colour on axis-aligned cut planes, opaque
    TransparentOpaqueBoundary = 7,  ///< 6: a transparent and an opaque threshold
    Cloud = 8,                      ///< 7: emission-absorption compositing with gradient lighting
};

/// Stable scene/command-line name: "accumulation", "maximum", "minimum", "average", "boundary",
/// "transparent-boundary", "cross-section", "transparent-opaque-boundary", "cloud".
std::string_view renderModeName(RenderMode mode) noexcept;
/// Inverse of renderModeName; nullopt for an unknown name.
std::optional<RenderMode> renderModeFromName(std::string_view name) noexcept;
/// Every mode, in enum order.
std::span<const RenderMode> allRenderModes() noexcept;
/// True for the modes whose rays end inside the volume (boundary, cross-section,
/// transparent-opaque boundary): they define the ray end t_end for the unbounded ones.
bool isBounded(RenderMode mode) noexcept;

}  // namespace bauvox
