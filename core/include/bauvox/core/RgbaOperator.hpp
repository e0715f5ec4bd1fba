#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace bauvox {

/// How a layer's RGBA contribution is combined with the composite of the layers below it (after it
/// in the scene's list, as the viewer's layer tree shows them): VoluViz's compositing operators
/// (theory and user guide 3.1, section 4.6.1). With A the layer and B the composite below,
///   alpha = a_A F_A + a_B F_B,   premultiplied colour = c_A a_A F_A + c_B a_B F_B,
/// the weights (F_A, F_B) being Porter and Duff's. Merge is Helgeland's order-free operator,
///   A = 1 - prod(1 - a_i),  C = sum(c_i a_i) / sum(a_i),
/// over every layer of a run of merged layers (and the composite below the run), the default.
enum class RgbaOperator : std::uint8_t {
    Merge,  ///< order-free: no layer has precedence where several overlap
    Over,   ///< F_A = 1, F_B = 1 - a_A: the layer in front of those below
    In,     ///< F_A = a_B, F_B = 0: the layer only where those below are
    Out,    ///< F_A = 1 - a_B, F_B = 0: the layer only where those below are not
    Atop,   ///< F_A = a_B, F_B = 1 - a_A: the visible region of those below, the layer's colour on top
    Xor,    ///< F_A = 1 - a_B, F_B = 1 - a_A: either, not both
};

/// One operator's description: its scene name (docs/scene-format.md) and its label in the viewer.
struct RgbaOperatorTraits {
    RgbaOperator op;
    std::string_view name;
    std::string_view label;
};

/// Every operator, in enum order.
inline constexpr std::array<RgbaOperatorTraits, 6> kRgbaOperatorTraits{{
    {RgbaOperator::Merge, "merge", "Merge (order-free)"},
    {RgbaOperator::Over, "over", "Over"},
    {RgbaOperator::In, "in", "In"},
    {RgbaOperator::Out, "out", "Out"},
    {RgbaOperator::Atop, "atop", "Atop"},
    {RgbaOperator::Xor, "xor", "Xor"},
}};

/// The description of @p op.
constexpr const RgbaOperatorTraits& traits(RgbaOperator op) noexcept { return kRgbaOperatorTraits[static_cast<std::size_t>(op)]; }
/// The scene name of @p op ("atop").
constexpr std::string_view rgbaOperatorName(RgbaOperator op) noexcept { return traits(op).name; }
/// Inverse of rgbaOperatorName; nullopt for an unknown name.
std::optional<RgbaOperator> rgbaOperatorFromName(std::string_view name) noexcept;

/// Porter and Duff's weights (F_A, F_B) of layer A (opacity @p layerAlpha) op the composite B
/// below it (opacity @p belowAlpha). Merge has none (it is not a binary operator): (1, 1).
/// raycast/operators.glsl's porterDuffWeights is the GLSL mirror.
constexpr glm::vec2 porterDuffWeights(RgbaOperator op, float layerAlpha, float belowAlpha) noexcept {
    switch (op) {
        case RgbaOperator::Merge: return {1.0f, 1.0f};
        case RgbaOperator::Over: return {1.0f, 1.0f - layerAlpha};
        case RgbaOperator::In: return {belowAlpha, 0.0f};
        case RgbaOperator::Out: return {1.0f - belowAlpha, 0.0f};
        case RgbaOperator::Atop: return {belowAlpha, 1.0f - layerAlpha};
        case RgbaOperator::Xor: return {1.0f - belowAlpha, 1.0f - layerAlpha};
    }
    return {1.0f, 1.0f};
}

/// The order in which contributions with operators @p ops (the scene's order: the top layer first)
/// are combined: `layer op (the layers below it)` needs the layers below first, so bottom to top;
/// a run of merged layers is order-free and keeps the scene's order, so a scene whose layers all
/// merge sums them as it always did. The GLSL generator and the CPU reference both follow it.
std::vector<std::size_t> compositionOrder(const std::vector<RgbaOperator>& ops);

/// The composite of the contributions combined so far, bottom layer first. It is kept as the merge
/// operator's running sums, so a run of merged layers stays order-free and a scene whose layers all
/// merge is exactly the n-ary merge; a Porter-Duff operator collapses the sums into the one
/// composite it combines with, and the sums restart from it. The CPU reference renderer's; the GLSL
/// mirror is `Merge` with merge/compose in shaders/raycast/operators.glsl.
struct RgbaStack {
    /// sum of the premultiplied colours c_i a_i of the current merge run
    glm::vec3 weighted{0.0f};
    /// sum of the opacities a_i of the current merge run
    float alphaSum = 0.0f;
    /// prod(1 - a_i) of the current merge run
    float keep = 1.0f;

    /// The composite's opacity.
    float alpha() const noexcept { return 1.0f - keep; }
    /// The composite's colour, not premultiplied (black when nothing contributes).
    glm::vec3 colour() const noexcept { return alphaSum > 0.0f ? weighted / alphaSum : glm::vec3(0.0f); }

    /// Combines a contribution with premultiplied colour @p premultiplied and opacity @p alpha
    /// (in [0, 1]) as `contribution op (the stack)`.
    void add(RgbaOperator op, const glm::vec3& premultiplied, float alpha) noexcept {
        if (op == RgbaOperator::Merge) {
            weighted += premultiplied;
            alphaSum += alpha;
            keep *= 1.0f - alpha;
            return;
        }
        const float belowAlpha = this->alpha();
        const glm::vec3 below = colour() * belowAlpha;
        const glm::vec2 f = porterDuffWeights(op, alpha, belowAlpha);
        weighted = premultiplied * f.x + below * f.y;
        alphaSum = alpha * f.x + belowAlpha * f.y;
        keep = 1.0f - alphaSum;
    }
};

}  // namespace bauvox
