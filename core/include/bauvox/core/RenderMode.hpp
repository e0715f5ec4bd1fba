#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace bauvox {

/// How a volume layer is turned into colour along each ray (the prototype's seven shader methods,
/// plus ParaView's minimum and average as siblings of maximum). Everything else about a mode is in
/// its kRenderModeTraits entry below. Append new modes at the end (the table is indexed by the enum).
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

/// The first pass of the ray caster: what a mode does to end rays (the nearest bounded hit of any
/// layer, or the mesh, is t_end and the colour behind everything else).
enum class BoundedKernel : std::uint8_t {
    None,                 ///< the mode ends no rays
    SurfaceCrossing,      ///< the first rising crossing of the layer's surface threshold, lit
    OpaqueSurfaceCrossing,  ///< the same for the opaque surface (transparent-opaque boundary)
    CutPlanes,            ///< the nearest enabled cut plane, in the TF colour
};

/// The second pass: what a mode integrates along the ray up to t_end (combined by the merge operator).
enum class UnboundedKernel : std::uint8_t {
    None,                 ///< the mode contributes nothing along the ray
    AlongRay,             ///< one value per ray (see AlongRayReduction), then the TF
    TransparentSurfaces,  ///< every crossing of the surface threshold, lit and composited front to back
    Cloud,                ///< emission-absorption, optionally lit by the gradient
};

/// How the along-ray kernel reduces the samples of a segment to one value.
enum class AlongRayReduction : std::uint8_t {
    None,      ///< not an along-ray mode
    Integral,  ///< accumulation: scale * sum(v dt)
    Maximum,
    Minimum,
    Mean,      ///< sum(v dt) / sum(dt) over the kept samples
};

/// When a mode needs the layer's precomputed gradient (its lighting normal).
enum class GradientUse : std::uint8_t {
    Never,
    Always,
    WhenCloudLit,  ///< only with CloudSettings::lighting
};

/// Which empty-space skipping a mode can use (GlRenderer decides per frame whether it pays).
enum class EmptySpaceSkipping : std::uint8_t {
    None,
    RunningExtreme,     ///< skip blocks whose value range cannot beat the ray's running extreme
    TransparentBlocks,  ///< skip blocks the transfer function makes fully transparent
};

/// What the viewer's value probe reports for a layer of this mode.
enum class ProbeKind : std::uint8_t {
    ModeValue,           ///< the mode's own value along the ray (maximum, mean, ...)
    ValueAtHit,          ///< the value where the ray hits the surface or the cut
    MaximumAlongRay,     ///< compositing modes have no one value per ray: the maximum stands in
    ValueAtHitElseCrossings,  ///< at the opaque surface; short of it, how many transparent surfaces were crossed
};

/// The layer settings a mode reads (a bit set); the viewer shows the controls of these only.
enum ModeSetting : std::uint16_t {
    kSettingSurfaceThreshold = 1u << 0,  ///< VolumeLayer::surface.threshold
    kSettingSurfaceMaterial = 1u << 1,   ///< VolumeLayer::surface.material (colour and lighting terms)
    kSettingSurfaceOpacity = 1u << 2,    ///< VolumeLayer::surface.material.opacity
    kSettingOpaqueSurface = 1u << 3,     ///< VolumeLayer::opaqueSurface
    kSettingMaxHits = 1u << 4,           ///< VolumeLayer::maxHits
    kSettingCuts = 1u << 5,              ///< VolumeLayer::cuts
    kSettingAccumulation = 1u << 6,      ///< VolumeLayer::accumulation
    kSettingCloud = 1u << 7,             ///< VolumeLayer::cloud
};

/// Everything the renderers, the shader generator, the viewer and the probe need to know about a
/// render mode, in one constexpr entry per mode (kRenderModeTraits). A new mode is its entry, its
/// shader kernel (or an existing one), its CPU mirror and its tests: docs/design.md, "How to add a
/// render mode".
struct RenderModeTraits {
    RenderMode mode;
    /// Stable scene and command-line name ("transparent-boundary").
    std::string_view name;
    /// What the viewer shows ("Transparent boundary").
    std::string_view label;
    BoundedKernel bounded;
    UnboundedKernel unbounded;
    AlongRayReduction reduction;
    GradientUse gradient;
    EmptySpaceSkipping skipping;
    /// ModeSetting bits.
    std::uint16_t settings;
    ProbeKind probe;

    /// The mode ends rays inside the volume (it defines t_end for the unbounded modes).
    constexpr bool isBounded() const noexcept { return bounded != BoundedKernel::None; }
    /// The mode integrates along the ray up to t_end.
    constexpr bool isUnbounded() const noexcept { return unbounded != UnboundedKernel::None; }
    /// The mode reads @p setting.
    constexpr bool uses(ModeSetting setting) const noexcept { return (settings & setting) != 0; }
};

/// The traits of every mode, in enum order (kRenderModeTraits[int(mode)].mode == mode).
inline constexpr std::array<RenderModeTraits, 9> kRenderModeTraits{{
    {RenderMode::Accumulation, "accumulation", "Accumulation", BoundedKernel::None,
     UnboundedKernel::AlongRay, AlongRayReduction::Integral, GradientUse::Never, EmptySpaceSkipping::None,
     kSettingAccumulation, ProbeKind::ModeValue},
    {RenderMode::Maximum, "maximum", "Maximum", BoundedKernel::None, UnboundedKernel::AlongRay,
     AlongRayReduction::Maximum, GradientUse::Never, EmptySpaceSkipping::RunningExtreme, 0, ProbeKind::ModeValue},
    {RenderMode::Minimum, "minimum", "Minimum", BoundedKernel::None, UnboundedKernel::AlongRay,
     AlongRayReduction::Minimum, GradientUse::Never, EmptySpaceSkipping::RunningExtreme, 0, ProbeKind::ModeValue},
    {RenderMode::Average, "average", "Average", BoundedKernel::None, UnboundedKernel::AlongRay,
     AlongRayReduction::Mean, GradientUse::Never, EmptySpaceSkipping::None, 0, ProbeKind::ModeValue},
    {RenderMode::Boundary, "boundary", "Boundary", BoundedKernel::SurfaceCrossing,
     UnboundedKernel::None, AlongRayReduction::None, GradientUse::Always, EmptySpaceSkipping::None,
     kSettingSurfaceThreshold | kSettingSurfaceMaterial, ProbeKind::ValueAtHit},
    {RenderMode::TransparentBoundary, "transparent-boundary", "Transparent boundary",
     BoundedKernel::None, UnboundedKernel::TransparentSurfaces, AlongRayReduction::None, GradientUse::Always,
     EmptySpaceSkipping::None, kSettingSurfaceThreshold | kSettingSurfaceMaterial | kSettingSurfaceOpacity | kSettingMaxHits,
     ProbeKind::MaximumAlongRay},
    {RenderMode::CrossSection, "cross-section", "Cross-section", BoundedKernel::CutPlanes,
     UnboundedKernel::None, AlongRayReduction::None, GradientUse::Never, EmptySpaceSkipping::None, kSettingCuts,
     ProbeKind::ValueAtHit},
    {RenderMode::TransparentOpaqueBoundary, "transparent-opaque-boundary", "Transparent-opaque boundary",
     BoundedKernel::OpaqueSurfaceCrossing, UnboundedKernel::TransparentSurfaces,
     AlongRayReduction::None, GradientUse::Always, EmptySpaceSkipping::None,
     kSettingSurfaceThreshold | kSettingSurfaceMaterial | kSettingSurfaceOpacity | kSettingMaxHits | kSettingOpaqueSurface,
     ProbeKind::ValueAtHitElseCrossings},
    {RenderMode::Cloud, "cloud", "Cloud", BoundedKernel::None, UnboundedKernel::Cloud,
     AlongRayReduction::None, GradientUse::WhenCloudLit, EmptySpaceSkipping::TransparentBlocks,
     kSettingCloud | kSettingSurfaceMaterial, ProbeKind::MaximumAlongRay},
}};

/// The traits of @p mode.
constexpr const RenderModeTraits& traits(RenderMode mode) noexcept {
    return kRenderModeTraits[static_cast<std::size_t>(mode)];
}

/// Stable scene/command-line name: "accumulation", "maximum", "minimum", "average", "boundary",
/// "transparent-boundary", "cross-section", "transparent-opaque-boundary", "cloud".
constexpr std::string_view renderModeName(RenderMode mode) noexcept { return traits(mode).name; }
/// Inverse of renderModeName; nullopt for an unknown name.
std::optional<RenderMode> renderModeFromName(std::string_view name) noexcept;
/// Every mode, in enum order.
std::span<const RenderMode> allRenderModes() noexcept;
/// True for the modes whose rays end inside the volume (boundary, cross-section,
/// transparent-opaque boundary): they define the ray end t_end for the unbounded ones.
constexpr bool isBounded(RenderMode mode) noexcept { return traits(mode).isBounded(); }

}  // namespace bauvox
