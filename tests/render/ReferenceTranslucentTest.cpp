// Translucent surfaces (glazing, x-rayed parts) over the volumes in the CPU reference: closed forms
// of a pane in front of, behind and inside a constant cloud slab, two panes in order, projections,
// x-ray and the layer limit.

#include <gtest/gtest.h>

#include <cmath>

#include "RenderTestScenes.hpp"
#include "bauvox/core/MeshBuilder.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"

using namespace bauvox;
using namespace bauvox::render;
using RR = ReferenceRenderer;

namespace {

constexpr float kTfOpacity = 0.1f;  // per 0.1 m of cloud

/// The 2 m constant slab (value 0.5) as an unlit cloud of opacity 0.1 per 0.1 m, seen along +x
/// from x = -5, with @p mesh; slab opacity over a path of L metres is 1 - 0.9^(L / 0.1).
SceneData cloudSlab(std::shared_ptr<const Mesh> mesh, RenderMode mode = RenderMode::Cloud) {
    SceneData s = test::slabScene(mode, 1.0, 0.01);
    s.scene.volumes[0].transferFunction.setOpacityKnots({{0.0, kTfOpacity}, {1.0, kTfOpacity}});
    s.scene.volumes[0].cloud = CloudSettings{false, 0.1};
    s.mesh = std::move(mesh);
    if (s.mesh) s.scene.model = ModelSettings{"panes.obj", {}};
    return s;
}

float slabOpacity(float metres) { return 1.0f - std::pow(1.0f - kTfOpacity, metres / 0.1f); }

/// The central pixel (its ray is exactly the view axis, +x).
glm::vec3 centre(const RR::Prepared& p) {
    return RR::tracePixel(p, 0.5f * static_cast<float>(p.frame.width), 0.5f * static_cast<float>(p.frame.height)).colour;
}

/// The cloud's colour (its TF at 0.5), from the slab alone; checks its opacity on the way.
glm::vec3 cloudColour() {
    const RR::Prepared p = RR::prepare(prepareFrame(cloudSlab(nullptr)));
    const RR::LayerResult r = RR::integrateLayer(p, 0, {1, 0, 0}, kNoHit);
    EXPECT_NEAR(r.rgba.a, slabOpacity(2.0f), 1e-4f);
    EXPECT_GT(r.rgba.r, 0.3f);
    return glm::vec3(r.rgba);
}

/// The translucent hits along the view axis, checked against the panes' distances from the eye.
std::vector<RR::TranslucentHit> hitsAlongAxis(const RR::Prepared& p, const std::vector<float>& expectedDistances) {
    const auto hits = RR::translucentHits(p, {1, 0, 0}, kNoHit);
    EXPECT_EQ(hits.size(), expectedDistances.size());
    for (std::size_t i = 0; i < hits.size() && i < expectedDistances.size(); ++i) {
        EXPECT_NEAR(hits[i].distance, expectedDistances[i], 1e-5f);
    }
    return hits;
}

void expectColour(const glm::vec3& actual, const glm::vec3& expected, const char* what) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(actual[k], expected[k], 2e-4f) << what << ", channel " << k;
}

const glm::vec4 kRed{1.0f, 0.1f, 0.1f, 0.4f};
const glm::vec4 kBlue{0.1f, 0.2f, 1.0f, 0.6f};

}  // namespace

TEST(ReferenceTranslucent, PaneInFrontOfACloudAttenuatesIt) {
    const glm::vec3 c = cloudColour();
    const RR::Prepared p = RR::prepare(prepareFrame(cloudSlab(test::panesAt({{-3.0f, kRed}}))));
    const auto hits = hitsAlongAxis(p, {2.0f});
    ASSERT_EQ(hits.size(), 1u);
    EXPECT_FLOAT_EQ(hits[0].opacity, kRed.a);
    const float a = kRed.a, A = slabOpacity(2.0f);
    expectColour(centre(p), a * hits[0].colour + (1 - a) * A * c, "pane, then cloud (background black)");
    EXPECT_FALSE(RR::traceMesh(p, {1, 0, 0}).hit) << "a pane does not end rays";
}

TEST(ReferenceTranslucent, CloudInFrontOfAPaneCoversIt) {
    const glm::vec3 c = cloudColour();
    const RR::Prepared p = RR::prepare(prepareFrame(cloudSlab(test::panesAt({{3.0f, kRed}}))));
    const auto hits = hitsAlongAxis(p, {8.0f});
    ASSERT_EQ(hits.size(), 1u);
    const float a = kRed.a, A = slabOpacity(2.0f);
    expectColour(centre(p), A * c + (1 - A) * a * hits[0].colour, "cloud, then pane");
}

TEST(ReferenceTranslucent, PaneInsideACloudSplitsItsSegment) {
    const glm::vec3 c = cloudColour();
    const RR::Prepared p = RR::prepare(prepareFrame(cloudSlab(test::panesAt({{0.0f, kRed}}))));
    const auto hits = hitsAlongAxis(p, {5.0f});
    ASSERT_EQ(hits.size(), 1u);
    const float a = kRed.a, half = slabOpacity(1.0f);
    expectColour(centre(p), half * c + (1 - half) * (a * hits[0].colour + (1 - a) * half * c), "half cloud, pane, half cloud");
}

TEST(ReferenceTranslucent, TwoPanesCompositeInDepthOrder) {
    const glm::vec3 c = cloudColour();
    const float A = slabOpacity(2.0f);
    const RR::Prepared p = RR::prepare(prepareFrame(cloudSlab(test::panesAt({{-2.0f, kBlue}, {-3.0f, kRed}}))));
    const auto hits = hitsAlongAxis(p, {2.0f, 3.0f});
    ASSERT_EQ(hits.size(), 2u);
    EXPECT_FLOAT_EQ(hits[0].opacity, kRed.a) << "nearest first";
    const glm::vec3 red = hits[0].colour, blue = hits[1].colour;
    expectColour(centre(p), kRed.a * red + (1 - kRed.a) * (kBlue.a * blue + (1 - kBlue.a) * A * c), "red, blue, cloud");

    const RR::Prepared swapped = RR::prepare(prepareFrame(cloudSlab(test::panesAt({{-3.0f, kBlue}, {-2.0f, kRed}}))));
    const auto swappedHits = hitsAlongAxis(swapped, {2.0f, 3.0f});
    ASSERT_EQ(swappedHits.size(), 2u);
    const glm::vec3 expected = kBlue.a * swappedHits[0].colour +
                               (1 - kBlue.a) * (kRed.a * swappedHits[1].colour + (1 - kRed.a) * A * c);
    expectColour(centre(swapped), expected, "blue, red, cloud");
    EXPECT_GT(glm::length(centre(swapped) - centre(p)), 0.05f) << "the order matters";
}

TEST(ReferenceTranslucent, ProjectionsSpanTheWholeRayInFrontOfThePanes) {
    // Maximum of the slab (0.5) with the TF at opacity 0.5: the projection is merged over what lies
    // behind, panes included, wherever along the ray the panes are.
    for (float x : {-3.0f, 0.0f, 3.0f}) {
        SCOPED_TRACE(x);
        SceneData s = cloudSlab(test::panesAt({{x, kRed}}), RenderMode::Maximum);
        s.scene.volumes[0].transferFunction.setOpacityKnots({{0.0, 0.5}, {1.0, 0.5}});
        const RR::Prepared p = RR::prepare(prepareFrame(s));
        const RR::LayerResult projection = RR::integrateLayer(p, 0, {1, 0, 0}, kNoHit);
        ASSERT_TRUE(projection.contributes);
        EXPECT_NEAR(projection.value, 0.5f, 1e-6f);
        const auto hits = hitsAlongAxis(p, {x + 5.0f});
        ASSERT_EQ(hits.size(), 1u);
        const float a = projection.rgba.a;
        expectColour(centre(p), a * glm::vec3(projection.rgba) + (1 - a) * kRed.a * hits[0].colour, "projection over the pane");
    }
}

TEST(ReferenceTranslucent, XrayedPartIsDrawnAtTheXrayOpacity) {
    const glm::vec3 c = cloudColour();
    SceneData s = cloudSlab(test::wallAt(-3.0f));
    const RR::Prepared opaque = RR::prepare(prepareFrame(s));
    ASSERT_TRUE(RR::traceMesh(opaque, {1, 0, 0}).hit);
    const glm::vec3 wall = centre(opaque);
    EXPECT_TRUE(RR::translucentHits(opaque, {1, 0, 0}, kNoHit).empty());

    s.scene.model->xrayParts = {"IfcWall"};
    const FrameSetup f = prepareFrame(s);
    ASSERT_EQ(f.partXray, std::vector<std::uint8_t>{1});
    const RR::Prepared xray = RR::prepare(f);
    EXPECT_FALSE(RR::traceMesh(xray, {1, 0, 0}).hit) << "an x-rayed part does not end rays";
    const auto hits = hitsAlongAxis(xray, {1.99f, 2.01f});  // the wall's two faces
    ASSERT_EQ(hits.size(), 2u);
    for (const auto& h : hits) EXPECT_FLOAT_EQ(h.opacity, Mesh::kXrayOpacity);
    expectColour(hits[0].colour, wall, "lit as the opaque wall is");
    const float x = Mesh::kXrayOpacity;
    const glm::vec3 expected = x * hits[0].colour + (1 - x) * (x * hits[1].colour + (1 - x) * slabOpacity(2.0f) * c);
    expectColour(centre(xray), expected, "two x-rayed faces, then the cloud");

    s.scene.model->hiddenParts = {"wall"};
    const RR::Prepared hidden = RR::prepare(prepareFrame(s));
    EXPECT_TRUE(RR::translucentHits(hidden, {1, 0, 0}, kNoHit).empty()) << "hidden wins over x-ray";
}

TEST(ReferenceTranslucent, OpaqueSurfacesHideThePanesBehindThem) {
    auto mesh = std::make_shared<Mesh>(*test::panesAt({{-2.0f, kRed}}));
    const Mesh wall = *test::wallAt(-3.0f);
    const std::uint32_t base = static_cast<std::uint32_t>(mesh->positions.size());
    MeshPart part = wall.parts[0];
    part.firstIndex = static_cast<std::uint32_t>(mesh->indices.size());
    mesh->positions.insert(mesh->positions.end(), wall.positions.begin(), wall.positions.end());
    mesh->normals.insert(mesh->normals.end(), wall.normals.begin(), wall.normals.end());
    mesh->colours.insert(mesh->colours.end(), wall.colours.begin(), wall.colours.end());
    for (std::uint32_t i : wall.indices) mesh->indices.push_back(base + i);
    mesh->parts.push_back(part);
    mesh->validate();
    const RR::Prepared both = RR::prepare(prepareFrame(cloudSlab(mesh)));
    const RR::Prepared wallOnly = RR::prepare(prepareFrame(cloudSlab(test::wallAt(-3.0f))));
    EXPECT_TRUE(RR::translucentHits(both, {1, 0, 0}, RR::traceMesh(both, {1, 0, 0}).distance).empty());
    expectColour(centre(both), centre(wallOnly), "the wall alone");
}

TEST(ReferenceTranslucent, SurfacesPastTheLayerLimitAreNotDrawn) {
    std::vector<test::Pane> panes;
    for (int i = 0; i < kMaxTranslucentLayers + 2; ++i) panes.push_back({-4.5f + 0.2f * static_cast<float>(i), kRed});
    const RR::Prepared all = RR::prepare(prepareFrame(cloudSlab(test::panesAt(panes))));
    EXPECT_EQ(RR::translucentHits(all, {1, 0, 0}, kNoHit).size(), static_cast<std::size_t>(kMaxTranslucentLayers));
    panes.resize(kMaxTranslucentLayers);
    const RR::Prepared limit = RR::prepare(prepareFrame(cloudSlab(test::panesAt(panes))));
    expectColour(centre(all), centre(limit), "the nearest kMaxTranslucentLayers panes");
}

TEST(ReferenceTranslucent, PickSelectsThePaneInFrontAndTheWallBesideAndBehindIt) {
    // A 1 m pane at x = -3.5 in front of a 4 m wall at x = -2, seen from x = -5.
    MeshBuilder b;
    b.beginPart("pane", kRed, "IfcWindow");
    b.addQuad({-3.5f, -0.5f, -0.5f}, {-3.5f, 0.5f, -0.5f}, {-3.5f, 0.5f, 0.5f}, {-3.5f, -0.5f, 0.5f});
    b.beginPart("wall", {0.5f, 0.5f, 0.5f, 1.0f}, "IfcWall");
    b.addBox({-2.01f, -2.0f, -2.0f}, {-1.99f, 2.0f, 2.0f});
    SceneData s = cloudSlab(std::make_shared<const Mesh>(b.build()));
    const glm::vec3 throughPane{1, 0, 0};
    const glm::vec3 besidePane = glm::normalize(glm::vec3(1, 0, 0.5f));  // z = 0.75 at the pane, 1.5 at the wall
    const auto pick = [](const RR::Prepared& p, const glm::vec3& d, float tEnd = kNoHit) {
        return RR::pickPart(p, d, RR::traceMesh(p, d), tEnd);
    };

    const RR::Prepared both = RR::prepare(prepareFrame(s));
    RR::PickedPart picked = pick(both, throughPane);
    ASSERT_TRUE(picked.hit);
    EXPECT_EQ(picked.part, 0u) << "the pane, not the wall it does not hide";
    EXPECT_TRUE(picked.translucent);
    EXPECT_NEAR(picked.distance, 1.5f, 1e-5f);
    picked = pick(both, besidePane);
    ASSERT_TRUE(picked.hit);
    EXPECT_EQ(picked.part, 1u);
    EXPECT_FALSE(picked.translucent);
    EXPECT_NEAR(picked.distance, 2.99f * glm::length(glm::vec3(1, 0, 0.5f)), 1e-4f);
    EXPECT_FALSE(pick(both, throughPane, 1.0f).hit) << "a layer's surface 1 m away ends the ray before the pane";
    EXPECT_EQ(pick(both, {-1, 0, 0}).hit, false) << "nothing behind the eye";

    // X-rayed, the wall is selected where no pane is in front of it, still as a translucent part.
    s.scene.model->xrayParts = {"IfcWall"};
    const RR::Prepared xray = RR::prepare(prepareFrame(s));
    EXPECT_EQ(pick(xray, throughPane).part, 0u);
    picked = pick(xray, besidePane);
    ASSERT_TRUE(picked.hit);
    EXPECT_EQ(picked.part, 1u);
    EXPECT_TRUE(picked.translucent);

    // With the pane hidden the click reaches the wall behind it.
    s.scene.model->xrayParts.clear();
    s.scene.model->hiddenParts = {"pane"};
    const RR::Prepared wallOnly = RR::prepare(prepareFrame(s));
    picked = pick(wallOnly, throughPane);
    ASSERT_TRUE(picked.hit);
    EXPECT_EQ(picked.part, 1u);
    EXPECT_FALSE(picked.translucent);
    EXPECT_NEAR(picked.distance, 2.99f, 1e-5f);
}

TEST(ReferenceMesh, RaysAlongAQuadsSharedDiagonalHitIt) {
    // An oblique quad whose two triangles share the diagonal a-c: rays from the eye through points of
    // it must meet one of them (GL's fill rule draws exactly one), not slip between them by rounding.
    const glm::vec3 a(-3.0f, -1.7f, -2.1f), b(-3.1f, 2.3f, -1.9f), c(-2.6f, 1.9f, 2.2f), d(-3.3f, -2.0f, 1.8f);
    MeshBuilder builder;
    builder.beginPart("quad", {0.8f, 0.8f, 0.8f, 1.0f}, "IfcWall");
    builder.addQuad(a, b, c, d);
    const RR::Prepared p = RR::prepare(prepareFrame(cloudSlab(std::make_shared<const Mesh>(builder.build()))));
    const glm::vec3 eye = p.frame.rays.eye;
    int misses = 0;
    constexpr int kRays = 2001;
    for (int k = 1; k < kRays; ++k) {
        const glm::vec3 onDiagonal = a + (c - a) * (static_cast<float>(k) / static_cast<float>(kRays));
        const glm::vec3 dir = glm::normalize(onDiagonal - eye);
        const RR::MeshHit hit = RR::traceMesh(p, dir);
        if (!hit.hit) {
            ++misses;
            continue;
        }
        EXPECT_NEAR(hit.distance, glm::length(onDiagonal - eye), 1e-4f) << k;
    }
    EXPECT_EQ(misses, 0) << "of " << kRays - 1 << " rays through the diagonal";
}
