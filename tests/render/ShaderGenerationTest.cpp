#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <string>

#include "RaycastProgram.hpp"
#include "RenderTestScenes.hpp"
#include "ShaderInterface.hpp"
#include "ShaderLibrary.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/render/FrameSetup.hpp"

using namespace bauvox;
using namespace bauvox::render;

namespace {

/// A frame of the slab scene with one layer per mode in @p modes (all over the same volume).
FrameSetup frameOf(std::initializer_list<RenderMode> modes, Compositing compositing = Compositing::Merge) {
    SceneData s = test::slabScene(RenderMode::Maximum, 1.0, 0.05);
    s.scene.volumes.clear();
    const auto volume = s.volumes[0];
    s.volumes.clear();
    int i = 0;
    for (RenderMode m : modes) {
        s.scene.volumes.push_back(test::probeLayer("layer " + std::to_string(i++), m, 0.0, 1.0));
        s.volumes.push_back(volume);
    }
    s.scene.render.compositing = compositing;
    return prepareFrame(s, 8, 8);
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

}  // namespace

TEST(RaycastProgram, EachModeCallsItsKernelsWithLiteralArguments) {
    const std::string maximum = generateLayerCode(frameOf({RenderMode::Maximum}));
    EXPECT_NE(maximum.find("compose(m, wholeRay ? alongRayLayer(0, direction, tEnd, REDUCE_MAXIMUM, false, false) : vec4(0.0), RGBA_MERGE);"), std::string::npos) << maximum;
    EXPECT_EQ(maximum.find("behind, "), std::string::npos) << "maximum ends no rays: boundedLayers stays empty";

    const std::string accumulation = generateLayerCode(frameOf({RenderMode::Accumulation}));
    EXPECT_NE(accumulation.find("alongRayLayer(0, direction, tEnd, REDUCE_INTEGRAL, false, false)"), std::string::npos);
    EXPECT_NE(generateLayerCode(frameOf({RenderMode::Average})).find("REDUCE_MEAN"), std::string::npos);
    EXPECT_NE(generateLayerCode(frameOf({RenderMode::Minimum})).find("REDUCE_MINIMUM"), std::string::npos);

    const std::string boundary = generateLayerCode(frameOf({RenderMode::Boundary}));
    EXPECT_NE(boundary.find("    boundedBoundary(0, direction, tEnd, behind, false, false, false);"), std::string::npos) << boundary;
    EXPECT_EQ(boundary.find("compose(m"), std::string::npos) << "boundary contributes nothing along the ray";

    const std::string both = generateLayerCode(frameOf({RenderMode::TransparentOpaqueBoundary}));
    EXPECT_NE(both.find("boundedBoundary(0, direction, tEnd, behind, true, false, false);"), std::string::npos) << both;
    EXPECT_NE(both.find("compose(m, transparentLayer(0, direction, tStart, tStop, false, false), RGBA_MERGE);"), std::string::npos) << both;

    const std::string cut = generateLayerCode(frameOf({RenderMode::CrossSection}));
    EXPECT_NE(cut.find("boundedCrossSection(0, direction, tEnd, behind, false);"), std::string::npos) << cut;

    const std::string cloud = generateLayerCode(frameOf({RenderMode::Cloud}));
    EXPECT_NE(cloud.find("compose(m, cloudLayer(0, direction, tStart, tStop, false, true, false), RGBA_MERGE);"), std::string::npos) << cloud;
}

TEST(RaycastProgram, EveryModeProducesCodeForItsKernelsOnly) {
    for (RenderMode mode : allRenderModes()) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        const std::string code = generateLayerCode(frameOf({mode}));
        const RenderModeTraits& t = traits(mode);
        EXPECT_EQ(count(code, "(0, direction, tEnd, behind"), t.isBounded() ? 1u : 0u) << code;
        EXPECT_EQ(count(code, "compose(m, "), t.isUnbounded() ? 1u : 0u) << code;
    }
}

TEST(RaycastProgram, ProjectionsSpanTheRayAndTheRestIsMarchedPerTranslucentSegment) {
    const std::string code = generateLayerCode(frameOf({RenderMode::Maximum, RenderMode::Cloud, RenderMode::TransparentBoundary}));
    const std::size_t segment = code.find("void segmentLayers(vec3 direction, float tStart, float tStop, float tEnd, bool wholeRay, inout Merge m) {");
    ASSERT_NE(segment, std::string::npos) << code;
    EXPECT_GT(code.find("wholeRay ? alongRayLayer(0, direction, tEnd,"), segment) << "projections: the whole ray, first segment only\n" << code;
    EXPECT_GT(code.find("cloudLayer(1, direction, tStart, tStop,"), segment) << code;
    EXPECT_GT(code.find("transparentLayer(2, direction, tStart, tStop,"), segment) << code;
}

TEST(RaycastProgram, RgbaOperatorsAreCompiledBottomLayerFirst) {
    SceneData s = test::slabScene(RenderMode::Maximum, 1.0, 0.05);
    const auto volume = s.volumes[0];
    s.scene.volumes.clear();
    s.volumes.clear();
    const RgbaOperator ops[] = {RgbaOperator::Atop, RgbaOperator::Merge, RgbaOperator::Merge, RgbaOperator::Xor};
    for (int i = 0; i < 4; ++i) {
        s.scene.volumes.push_back(test::probeLayer("layer " + std::to_string(i), RenderMode::Cloud, 0.0, 1.0));
        s.scene.volumes.back().rgbaOperator = ops[i];
        s.volumes.push_back(volume);
    }
    const std::string code = generateLayerCode(prepareFrame(s, 8, 8));
    const auto at = [&](int layer, const char* op) {
        const std::size_t p = code.find("cloudLayer(" + std::to_string(layer) + ", direction, tStart, tStop, false, true, false), " + op + ");");
        EXPECT_NE(p, std::string::npos) << layer << " " << op << "\n" << code;
        return p;
    };
    // layer 0 atop (1 merge 2 merge (3 xor nothing)): 3 first, the merged run 1, 2 in the scene's order, 0 last.
    const std::size_t p0 = at(0, "RGBA_ATOP"), p1 = at(1, "RGBA_MERGE"), p2 = at(2, "RGBA_MERGE"), p3 = at(3, "RGBA_XOR");
    EXPECT_LT(p3, p1);
    EXPECT_LT(p1, p2);
    EXPECT_LT(p2, p0);

    s.scene.render.compositing = Compositing::Interleaved;
    const std::string interleaved = generateLayerCode(prepareFrame(s, 8, 8));
    EXPECT_NE(interleaved.find("composePremultiplied(c, x.rgb, x.a, RGBA_ATOP);"), std::string::npos) << "per sample\n" << interleaved;
    EXPECT_LT(interleaved.find("composePremultiplied(c, x.rgb, x.a, RGBA_XOR);"), interleaved.find("composePremultiplied(c, x.rgb, x.a, RGBA_ATOP);"));
    EXPECT_EQ(count(interleaved, "compose(m, interleavedClouds(direction, tStart, tStop), RGBA_MERGE);"), 1u) << interleaved;
}

TEST(RaycastProgram, SkippingMaskingAndInterleavingAreCompiledIn) {
    EXPECT_NE(generateLayerCode(frameOf({RenderMode::Maximum}), {true}).find("REDUCE_MAXIMUM, false, true)"), std::string::npos);
    EXPECT_NE(generateLayerCode(frameOf({RenderMode::Maximum}), {true}).find("bool layerSkipsCoarse(int i) { return false; }"), std::string::npos)
        << "no coarse level unless asked for";
    EXPECT_NE(generateLayerCode(frameOf({RenderMode::Cloud, RenderMode::Maximum}), {true, true}, {}, {}, {false, true})
                  .find("bool layerSkipsCoarse(int i) { return false || i == 1; }"),
              std::string::npos)
        << "the coarse level per layer, a constant for a literal index";

    SceneData s = test::slabScene(RenderMode::Maximum, 1.0, 0.05);
    s.scene.clipping.planes.push_back(ClipPlane{true, {0, 0, 0}, {1, 0, 0}, false, {"*"}});
    EXPECT_NE(generateLayerCode(prepareFrame(s, 8, 8)).find("REDUCE_MAXIMUM, true, false)"), std::string::npos) << "masked";

    const std::string interleaved = generateLayerCode(frameOf({RenderMode::Cloud, RenderMode::Cloud, RenderMode::Maximum}, Compositing::Interleaved));
    EXPECT_NE(interleaved.find("vec4 interleavedClouds(vec3 direction, float tStart, float tEnd) {"), std::string::npos);
    EXPECT_EQ(count(interleaved, "compose(m, interleavedClouds(direction, tStart, tStop), RGBA_MERGE);"), 1u);
    EXPECT_EQ(count(interleaved, ": vec4(0.0);\n        composePremultiplied(c, x.rgb, x.a, RGBA_MERGE);"), 2u);
    EXPECT_EQ(interleaved.find("cloudLayer("), std::string::npos) << "interleaved clouds are not also merged one by one";
    EXPECT_NE(interleaved.find("alongRayLayer(2,"), std::string::npos);

    EXPECT_EQ(generateLayerCode(frameOf({RenderMode::Boundary, RenderMode::Cloud})),
              generateLayerCode(frameOf({RenderMode::Boundary, RenderMode::Cloud})))
        << "the same configuration gives the same text (the program cache's key)";
}

TEST(RaycastProgram, DerivedLayersAreCompiledIntoFunctionsOfTheBuildingPoint) {
    EXPECT_NE(generateLayerCode(frameOf({RenderMode::Maximum})).find("bool layerIsDerived(int i) { return false; }"), std::string::npos)
        << "a frame without derived layers samples only textures";
    // m (frame layer 0) reads the derived layer d (3) and the file layer b (2); d reads a (1) and b.
    VolumeLayer m = test::probeLayer("m", RenderMode::Maximum, 0.0, 1.0);
    m.expression = "mask(d, 0, 1) * b";
    VolumeLayer d = test::probeLayer("d", RenderMode::Maximum, 0.0, 1.0);
    d.expression = "a - b";
    d.visible = false;
    VolumeLayer a = test::probeLayer("a", RenderMode::Maximum, 0.0, 1.0);
    VolumeLayer b = test::probeLayer("b", RenderMode::Maximum, 0.0, 1.0);
    a.visible = b.visible = false;
    SceneData s = test::makeScene({m, d, a, b}, {nullptr, nullptr, test::sphereVolume(), test::sphereVolume()}, nullptr, {-4, 0, 0}, {0, 0, 0});
    evaluateDerivedLayers(s);
    const FrameSetup f = prepareFrame(s, 8, 8);
    ASSERT_EQ(f.layers.size(), 4u);
    EXPECT_EQ(f.layers[1].name, "d");
    const std::string code = generateLayerCode(f);
    EXPECT_NE(code.find("bool layerIsDerived(int i) { return false || i == 0 || i == 1; }"), std::string::npos) << code;
    EXPECT_NE(code.find("float o0 = derivedOperand1(p);"), std::string::npos) << "the nested derived operand, box-tested";
    EXPECT_NE(code.find("float o1 = operandValue(2, p);"), std::string::npos);
    EXPECT_NE(code.find("return exprMul(exprMask(o0, 0.0, 1.0), o1);"), std::string::npos) << code;
    EXPECT_NE(code.find("return exprSub(o0, o1);"), std::string::npos);
    EXPECT_NE(code.find("if (i == 0) return derivedAt0((u_layers[0].indexToBuilding * vec4(q, 1.0)).xyz);"), std::string::npos);
}

TEST(RaycastProgram, DerivativesAndEarlierStepsCallTheirHelpersAndDoNotDependOnTheTime) {
    // d (frame layer 0) reads a (1), a one step earlier (2) and two steps earlier (3).
    VolumeLayer d = test::probeLayer("d", RenderMode::Maximum, 0.0, 1.0);
    d.expression = "grad(a) + laplacian(a) * rate(a) - prev(a, 2)";
    d.file.clear();
    VolumeLayer a = test::probeLayer("a", RenderMode::Maximum, 0.0, 1.0);
    a.visible = false;
    const auto series = test::timeSeries({test::sphereVolume(0.5), test::sphereVolume(0.6), test::sphereVolume(0.7), test::sphereVolume(0.8)});
    std::string first;
    for (double time : {0.0, 1.0, 3.0}) {
        SCOPED_TRACE(time);
        SceneData s = test::makeScene({d, a}, {nullptr, series}, nullptr, {-4, 0, 0}, {0, 0, 0});
        s.scene.time.current = time;
        evaluateDerivedLayers(s);
        const FrameSetup f = prepareFrame(s, 8, 8);
        ASSERT_EQ(f.layers.size(), 4u);
        const std::string code = generateLayerCode(f);
        EXPECT_NE(code.find("return exprSub(exprAdd(operandGradient(1, p), exprMul(operandLaplacian(1, p), rateOfChange(1, 2, p))), earlierValue(3, p));"),
                  std::string::npos)
            << code;
        if (first.empty()) first = code;
        EXPECT_EQ(code, first) << "the steps (and whether they exist) are uniforms: playing recompiles nothing";
    }
}

TEST(ShaderLibrary, ExpandsIncludesOnceAndPutsTheDefinesAfterVersion) {
    const std::string code = generateLayerCode(frameOf({RenderMode::Maximum}));
    const std::string source = ShaderLibrary::load("raycast.frag", shader::shaderDefines(), {{"layers", code}});
    EXPECT_EQ(source.rfind("#version 450 core\n#define ", 0), 0u);
    EXPECT_EQ(source.find("#include"), std::string::npos);
    EXPECT_EQ(source.find("#pragma bauvox insert"), std::string::npos);
    EXPECT_EQ(count(source, "struct Layer {"), 1u) << "each file once";
    EXPECT_NE(source.find(code), std::string::npos);
    EXPECT_THROW(ShaderLibrary::load("raycast.frag", shader::shaderDefines()), Error) << "an insertion point left unfilled";
    EXPECT_THROW(ShaderLibrary::load("no-such.frag", ""), Error);
}

TEST(ShaderInterface, ShadersUseNamesNotNumbersAndEveryNameIsDefined) {
    const std::string defines = shader::shaderDefines();
    const std::string layers = generateLayerCode(frameOf({RenderMode::Maximum}));
    const std::regex bareNumber(R"((location|binding)\s*=\s*[0-9])");
    const std::regex name(R"(\b(LOC|UNIT|BINDING|ATTRIB|OUT|REDUCE|LAYER)_[A-Z_]+\b)");
    for (const auto& [file, insertions] : std::initializer_list<std::pair<std::string, std::map<std::string, std::string>>>{
             {"raycast.frag", {{"layers", layers}}}, {"fullscreen.vert", {}}, {"mesh.vert", {}}, {"mesh.frag", {}}}) {
        SCOPED_TRACE(file);
        const std::string source = ShaderLibrary::load(file, "", insertions);
        EXPECT_FALSE(std::regex_search(source, bareNumber)) << "a bare location or binding number";
        for (auto it = std::sregex_iterator(source.begin(), source.end(), name); it != std::sregex_iterator(); ++it) {
            EXPECT_NE(defines.find("#define " + it->str() + " "), std::string::npos) << it->str() << " is not defined";
        }
    }
    EXPECT_NE(defines.find("#define LOC_RAYCAST_EYE " + std::to_string(shader::kRaycastEye) + "\n"), std::string::npos);
    EXPECT_NE(defines.find("#define UNIT_OPAQUE_FROM " + std::to_string(shader::kUnitOpaqueFrom) + "\n"), std::string::npos);
    EXPECT_EQ(shader::kTextureUnitCount, 4 + 3 * kMaxLayers + 2) << "mesh targets, tables, per-layer textures, the translucent layers";
}

TEST(RaycastProgram, ContoursAreCompiledInForTheLayersThatHaveThem) {
    const std::string none = generateLayerCode(frameOf({RenderMode::CrossSection}));
    EXPECT_NE(none.find("bool layerHasContours(int i) { return false; }"), std::string::npos) << none;
    // Layer 0 contoured by itself, layer 1 (a boundary) by the derived layer 2 (hidden).
    SceneData s = test::slabScene(RenderMode::CrossSection, 1.0, 0.05);
    s.scene.volumes[0].contours = ContourSettings{"", 0.1, 0.0, 1.5, {0.0, 0.0, 0.0, 1.0}};
    VolumeLayer boundary = test::probeLayer("boundary", RenderMode::Boundary, 0.0, 1.0);
    boundary.contours = ContourSettings{"twice", 0.2, 0.0, 1.5, {0.0, 0.0, 0.0, 1.0}};
    VolumeLayer twice = test::probeLayer("twice", RenderMode::Maximum, 0.0, 2.0);
    twice.expression = "slab * 2";
    twice.visible = false;
    s.scene.volumes.push_back(boundary);
    s.scene.volumes.push_back(twice);
    s.volumes.push_back(s.volumes[0]);
    s.volumes.push_back(nullptr);
    evaluateDerivedLayers(s);
    const FrameSetup f = prepareFrame(s, 8, 8);
    ASSERT_EQ(f.layers.size(), 3u);
    EXPECT_EQ(f.layers[0].contours.source, 0);
    EXPECT_EQ(f.layers[1].contours.source, 2);
    const std::string code = generateLayerCode(f);
    EXPECT_NE(code.find("return false || i == 0 || i == 1; }"), std::string::npos) << code;
    EXPECT_NE(code.find("if (i == 0) return operandValue(0, p);"), std::string::npos) << code;
    EXPECT_NE(code.find("if (i == 1) return derivedOperand2(p);"), std::string::npos) << code;
}
