#include "bauvox/core/RenderMode.hpp"

namespace bauvox {

namespace {

/// The table is indexed by the enum: each entry must sit at its mode's number.
constexpr bool tableInEnumOrder() {
    for (std::size_t i = 0; i < kRenderModeTraits.size(); ++i) {
        if (static_cast<std::size_t>(kRenderModeTraits[i].mode) != i) return false;
    }
    return true;
}
static_assert(tableInEnumOrder(), "kRenderModeTraits must list the modes in enum order");

constexpr std::array<RenderMode, kRenderModeTraits.size()> allModes() {
    std::array<RenderMode, kRenderModeTraits.size()> out{};
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = kRenderModeTraits[i].mode;
    return out;
}
constexpr std::array<RenderMode, kRenderModeTraits.size()> kAll = allModes();

}  // namespace

std::optional<RenderMode> renderModeFromName(std::string_view name) noexcept {
    for (const RenderModeTraits& t : kRenderModeTraits) {
        if (t.name == name) return t.mode;
    }
    return std::nullopt;
}

std::span<const RenderMode> allRenderModes() noexcept { return kAll; }

}  // namespace bauvox
