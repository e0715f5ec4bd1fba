// The RGBA operators between layers on the CPU reference, against the textbook composites
// (VoluViz 3.1, eq. 4.2-4.5, table 4.1), written here from the formulas, not from the renderer.

#include <gtest/gtest.h>

#include <cmath>

#include "RenderTestScenes.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"

using namespace bauvox;
using namespace bauvox::render;

namespace {

const glm::vec3 kTopColour{0.9f, 0.3f, 0.1f};
const glm::vec3 kBottomColour{0.1f, 0.4f, 0.8f};
const glm::vec3 kBackground{0.25f, 0.5f, 0.75f};
constexpr float kTopAlpha = 0.6f;
constexpr float kBottomAlpha = 0.3f;

/// A constant slab layer (2 m cube, value 0.5) whose transfer function is the constant (colour, alpha).
VolumeLayer slabLayer(const std::string& name, RenderMode mode, const glm::vec3& colour, float alpha) {
    VolumeLayer l = test::probeLayer(name, mode, 0.0, 1.0);
    l.transferFunction = TransferFunction({{0.0, glm::dvec3(colour)}}, {{0.0, alpha}});
    l.cloud = CloudSettings{false, 0.5};
    return l;
}

/// Two slabs seen along +x: the top layer's spans y in [-1.5, 0.5], the bottom layer's y in
/// [-0.5, 1.5], so y = -1 shows the top one alone, y = 0 both, y = 1 the bottom one alone.
SceneData twoSlabs(RenderMode mode, RgbaOperator op) {
    auto top = test::constantVolume({21, 21, 21}, 0.5f, 0.1, {-1.0, -1.5, -1.0});
    auto bottom = test::constantVolume({21, 21, 21}, 0.5f, 0.1, {-1.0, -0.5, -1.0});
    VolumeLayer a = slabLayer("top", mode, kTopColour, kTopAlpha);
    a.rgbaOperator = op;
    VolumeLayer b = slabLayer("bottom", mode, kBottomColour, kBottomAlpha);
    SceneData s = test::makeScene({a, b}, {top, bottom}, nullptr, {-5, 0, 0}, {0, 0, 0}, 0.05);
    s.scene.render.background = glm::dvec3(kBackground);
    return s;
}

/// The window position (GL convention) where building point @p p is seen.
glm::vec2 fragmentOf(const FrameSetup& f, const glm::vec3& p) {
    const glm::vec4 clip = f.viewProjection * glm::vec4(p, 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return (ndc * 0.5f + 0.5f) * glm::vec2(static_cast<float>(f.width), static_cast<float>(f.height));
}

/// Premultiplied colour and opacity of a layer.
struct Rgba {
    glm::vec3 premultiplied;
    float alpha;
};

/// A op B, textbook: alpha = a_A F_A + a_B F_B, colour = c_A a_A F_A + c_B a_B F_B (premultiplied),
/// with Porter and Duff's weights; merge: A = 1 - (1 - a_A)(1 - a_B), C = (c_A a_A + c_B a_B) / (a_A + a_B).
Rgba textbook(RgbaOperator op, const glm::vec3& cA, float aA, const glm::vec3& cB, float aB) {
    float fA = 1.0f, fB = 1.0f;
    switch (op) {
        case RgbaOperator::Merge: {
            const float alpha = 1.0f - (1.0f - aA) * (1.0f - aB);
            if (aA + aB <= 0.0f) return {glm::vec3(0.0f), 0.0f};
            return {(cA * aA + cB * aB) / (aA + aB) * alpha, alpha};
        }
        case RgbaOperator::Over: fA = 1.0f, fB = 1.0f - aA; break;
        case RgbaOperator::In: fA = aB, fB = 0.0f; break;
        case RgbaOperator::Out: fA = 1.0f - aB, fB = 0.0f; break;
        case RgbaOperator::Atop: fA = aB, fB = 1.0f - aA; break;
        case RgbaOperator::Xor: fA = 1.0f - aB, fB = 1.0f - aA; break;
    }
    return {cA * aA * fA + cB * aB * fB, aA * fA + aB * fB};
}

glm::vec3 overBackground(const Rgba& c) { return c.premultiplied + kBackground * (1.0f - c.alpha); }

void expectNear(const glm::vec3& got, const glm::vec3& expected, const std::string& what) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], expected[k], 2e-5) << what << ", channel " << k;
}

}  // namespace

TEST(ReferenceRgbaOperators, TwoConstantSlabsGiveTheTextbookComposite) {
    for (const RgbaOperatorTraits& t : kRgbaOperatorTraits) {
        const FrameSetup f = prepareFrame(twoSlabs(RenderMode::Maximum, t.op));
        const auto p = ReferenceRenderer::prepare(f);
        const auto at = [&](float y) {
            const glm::vec2 frag = fragmentOf(f, {0.0f, y, 0.0f});
            return ReferenceRenderer::shadePixel(p, frag.x, frag.y);
        };
        const std::string name(t.name);
        expectNear(at(0.0f), overBackground(textbook(t.op, kTopColour, kTopAlpha, kBottomColour, kBottomAlpha)), name + ": both");
        expectNear(at(-1.0f), overBackground(textbook(t.op, kTopColour, kTopAlpha, kBottomColour, 0.0f)), name + ": the top one alone");
        expectNear(at(1.0f), overBackground(textbook(t.op, kTopColour, 0.0f, kBottomColour, kBottomAlpha)), name + ": the bottom one alone");
    }
    // Spelled out once: the top slab in the bottom one shows only where both are, in the top one's colour.
    const FrameSetup in = prepareFrame(twoSlabs(RenderMode::Maximum, RgbaOperator::In));
    const auto p = ReferenceRenderer::prepare(in);
    const glm::vec2 both = fragmentOf(in, {0.0f, 0.0f, 0.0f}), bottomOnly = fragmentOf(in, {0.0f, 1.0f, 0.0f});
    expectNear(ReferenceRenderer::shadePixel(p, both.x, both.y), kTopColour * 0.18f + kBackground * 0.82f, "in, both");
    expectNear(ReferenceRenderer::shadePixel(p, bottomOnly.x, bottomOnly.y), kBackground, "in, the bottom one alone");
}

TEST(ReferenceRgbaOperators, OperatorsApplyToEveryUnboundedModeAlike) {
    // Accumulation, average, minimum and transparent surfaces of the same constant slabs give one (c, a)
    // per layer and ray too; the operator acts on those.
    for (RenderMode mode : {RenderMode::Accumulation, RenderMode::Average, RenderMode::Minimum}) {
        for (RgbaOperator op : {RgbaOperator::Atop, RgbaOperator::Xor}) {
            const FrameSetup f = prepareFrame(twoSlabs(mode, op));
            const auto p = ReferenceRenderer::prepare(f);
            const glm::vec2 frag = fragmentOf(f, {0.0f, 0.0f, 0.0f});
            expectNear(ReferenceRenderer::shadePixel(p, frag.x, frag.y),
                       overBackground(textbook(op, kTopColour, kTopAlpha, kBottomColour, kBottomAlpha)),
                       std::string(renderModeName(mode)) + " " + std::string(rgbaOperatorName(op)));
        }
    }
}

TEST(ReferenceRgbaOperators, ALayerCombinesWithTheMergeOfTheLayersBelowIt) {
    // top over (middle merge bottom): the merge run first, then the operator on its composite.
    SceneData s = twoSlabs(RenderMode::Maximum, RgbaOperator::Over);
    const glm::vec3 middleColour{0.2f, 0.9f, 0.2f};
    constexpr float middleAlpha = 0.5f;
    s.scene.volumes.insert(s.scene.volumes.begin() + 1, slabLayer("middle", RenderMode::Maximum, middleColour, middleAlpha));
    s.volumes.insert(s.volumes.begin() + 1, test::constantVolume({21, 21, 21}, 0.5f, 0.1, glm::dvec3(-1.0)));
    const FrameSetup f = prepareFrame(s);
    const auto p = ReferenceRenderer::prepare(f);
    const glm::vec2 frag = fragmentOf(f, {0.0f, 0.0f, 0.0f});
    const Rgba below = textbook(RgbaOperator::Merge, middleColour, middleAlpha, kBottomColour, kBottomAlpha);
    const Rgba expected = textbook(RgbaOperator::Over, kTopColour, kTopAlpha, below.premultiplied / below.alpha, below.alpha);
    expectNear(ReferenceRenderer::shadePixel(p, frag.x, frag.y), overBackground(expected), "top over (middle merge bottom)");

    // All three merged is the n-ary merge, whatever the order.
    s.scene.volumes[0].rgbaOperator = RgbaOperator::Merge;
    const float alpha = 1.0f - (1.0f - kTopAlpha) * (1.0f - middleAlpha) * (1.0f - kBottomAlpha);
    const glm::vec3 colour = (kTopColour * kTopAlpha + middleColour * middleAlpha + kBottomColour * kBottomAlpha) /
                             (kTopAlpha + middleAlpha + kBottomAlpha);
    for (int turn = 0; turn < 3; ++turn) {
        const FrameSetup merged = prepareFrame(s);
        const auto pm = ReferenceRenderer::prepare(merged);
        expectNear(ReferenceRenderer::shadePixel(pm, frag.x, frag.y), colour * alpha + kBackground * (1.0f - alpha), "merge of three");
        std::rotate(s.scene.volumes.begin(), s.scene.volumes.begin() + 1, s.scene.volumes.end());
        std::rotate(s.volumes.begin(), s.volumes.begin() + 1, s.volumes.end());
    }
}

TEST(ReferenceRgbaOperators, InterleavedCloudsApplyTheOperatorAtEverySample) {
    // Unlit clouds with reference step 0.5 m at 5 cm steps: each sample's opacity is
    // 1 - (1 - a)^0.1; the operator combines the two samples, and the 40 samples of the 2 m path
    // composite to alpha 1 - (1 - A_s)^40 in the sample's colour.
    for (const RgbaOperatorTraits& t : kRgbaOperatorTraits) {
        SceneData s = twoSlabs(RenderMode::Cloud, t.op);
        s.scene.render.compositing = Compositing::Interleaved;
        const FrameSetup f = prepareFrame(s);
        const auto p = ReferenceRenderer::prepare(f);
        const glm::vec2 frag = fragmentOf(f, {0.0f, 0.0f, 0.0f});
        const float aTop = 1.0f - std::pow(1.0f - kTopAlpha, 0.1f), aBottom = 1.0f - std::pow(1.0f - kBottomAlpha, 0.1f);
        const Rgba sample = textbook(t.op, kTopColour, aTop, kBottomColour, aBottom);
        const float alpha = 1.0f - std::pow(1.0f - sample.alpha, 40.0f);
        const glm::vec3 colour = sample.alpha > 0.0f ? sample.premultiplied / sample.alpha : glm::vec3(0.0f);
        const glm::vec3 got = ReferenceRenderer::shadePixel(p, frag.x, frag.y);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], colour[k] * alpha + kBackground[k] * (1.0f - alpha), 1e-4) << t.name << ", channel " << k;
    }
}
