#include "bauvox/core/RenderMode.hpp"

#include <array>
#include <utility>

namespace bauvox {

namespace {
constexpr std::array<std::pair<RenderMode, std::string_view>, 9> kModes{{
    {RenderMode::Accumulation, "accumulation"},
    {RenderMode::Maximum, "maximum"},
    {RenderMode::Minimum, "minimum"},
    {RenderMode::Average, "average"},
    {RenderMode::Boundary, "boundary"},
    {RenderMode::TransparentBoundary, "transparent-boundary"},
    {RenderMode::CrossSection, "cross-section"},
    {RenderMode::TransparentOpaqueBoundary, "transparent-opaque-boundary"},
    {RenderMode::Cloud, "cloud"},
}};
constexpr std::array<RenderMode, 9> kAll{RenderMode::Accumulation, RenderMode::Maximum,
                                         RenderMode::Minimum, RenderMode::Average,
                                         RenderMode::Boundary, RenderMode::TransparentBoundary,
                                         RenderMode::CrossSection, RenderMode::TransparentOpaqueBoundary,
                                         RenderMode::Cloud};
}  // namespace

std::string_view renderModeName(RenderMode mode) noexcept {
    for (const auto& [m, name] : kModes) {
        if (m == mode) return name;
    }
    return "unknown";
}

std::optional<RenderMode> renderModeFromName(std::string_view name) noexcept {
    for (const auto& [m, n] : kModes) {
        if (n == name) return m;
    }
    return std::nullopt;
}

std::span<const RenderMode> allRenderModes() noexcept { return kAll; }

bool isBounded(RenderMode mode) noexcept {
    return mode == RenderMode::Boundary || mode == RenderMode::CrossSection ||
           mode == RenderMode::TransparentOpaqueBoundary;
}

}  // namespace bauvox
