#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneJson.hpp"

using namespace bauvox;
namespace fs = std::filesystem;

namespace {

Scene fullScene(const fs::path& base) {
    Scene s;
    s.name = "round trip";
    s.model = ModelSettings{base / "models" / "house.ifc", {"IfcWindow", "Wall 3"}};
    s.model->xrayParts = {"IfcSlab", "2O2Fr$t4X7Zf8NOew3FLOH"};
    VolumeLayer a;
    a.name = "air velocity";
    a.file = base / "data" / "cfd.vdb";
    a.grid = "air_velocity";
    a.time.frozenStep = 2;
    a.mode = RenderMode::Accumulation;
    a.valueRange = std::array<double, 2>{0.0, 0.75};
    a.transferFunction = TransferFunction({{0.0, {0.1, 0.2, 0.3}}, {0.5, {0.9, 0.8, 0.7}}, {1.0, {1, 1, 1}}},
                                          {{0.0, 0.0}, {0.3, 0.25}, {1.0, 1.0}});
    a.transform[3] = glm::dvec4(1.5, -2.0, 0.25, 1.0);
    a.transform[0][0] = 2.0;
    a.accumulation.scale = 0.125;
    VolumeLayer b;
    b.name = "temperature";
    b.file = base / "data" / "cfd.vdb";
    b.visible = false;
    b.mode = RenderMode::CrossSection;
    b.transferFunction = TransferFunction::preset("cool-warm");
    b.surface.threshold = 21.5;
    b.surface.material = Material{{0.2, 0.4, 0.6}, 0.35, 0.9, 0.8, 0.5, 64.0};
    b.opaqueSurface.threshold = 24.0;
    b.opaqueSurface.material.colour = {1.0, 0.0, 0.0};
    b.maxHits = 5;
    b.cuts[0] = CutPlane{true, 2.5};
    b.cuts[2] = CutPlane{false, 1.25};
    b.cloud = CloudSettings{false, 0.05};
    b.rgbaOperator = RgbaOperator::Atop;
    b.subset = SubsetBox{{0.5, 0.5, 0.0}, {4.0, 3.0, 2.5}};
    b.conditions = {LayerCondition{"air velocity", 0.1, 0.4, false}, LayerCondition{"air velocity", 0.0, 2.0, true}};
    b.contours = ContourSettings{"air velocity", 0.05, 0.01, 2.5, {0.1, 0.2, 0.3, 0.75}};
    a.contours = ContourSettings{"", 0.5, 0.0, 1.5, {1.0, 1.0, 1.0, 1.0}};
    s.volumes = {a, b};
    s.model->material.specular = 0.25;
    s.model->material.colour = {0.5, 0.5, 0.5};
    s.model->overrideColour = true;
    s.clipping.planes = {ClipPlane{true, {2.5, 0, 0}, {1, 0, 0}, true, {"*"}},
                         ClipPlane{false, {0, 0, 1.5}, {0, 0, -1}, false, {"temperature"}}};
    s.clipping.box = ClipBox{true, {0, 0, 0}, {2, 2, 3}, false, true, {"air velocity"}};
    s.render.compositing = Compositing::Interleaved;
    s.render.gpuMemoryMb = 512;
    Camera camera;
    camera.position = {1, 2, 3};
    camera.target = {4, 5, 1};
    camera.fovYDegrees = 55;
    camera.nearPlane = 0.1;
    camera.farPlane = 80;
    s.camera = camera;
    s.light.direction = {0.0, 0.5, 1.0};
    s.light.ambient = 0.2;
    s.light.diffuse = 0.6;
    s.light.headlight = true;
    s.render.width = 320;
    s.render.height = 200;
    s.render.stepSize = 0.02;
    s.render.background = {0.1, 0.2, 0.3};
    s.time.current = 12.5;
    s.time.interpolation = TimeInterpolation::Linear;
    s.volumes[1].time.offset = -2.25;
    return s;
}

/// The reason parseScene gives for @p json (which must be invalid).
std::string errorOf(const std::string& json) {
    try {
        parseScene(json, "/base");
    } catch (const SceneError& e) {
        return e.what();
    }
    return "(no error)";
}

const std::string kMinimalLayer = R"({"name": "a", "file": "a.vdb"})";

std::string withLayers(const std::string& layers) {
    return R"({"bauvox_scene": 1, "volumes": [)" + layers + "]}";
}

}  // namespace

TEST(SceneJson, RoundTripKeepsEveryField) {
    const Scene original = fullScene("/projects/room");
    const std::string text = sceneToJson(original, "/projects/room");
    EXPECT_NE(text.find("\"file\": \"data/cfd.vdb\""), std::string::npos) << "paths are written relative:\n" << text;
    const Scene parsed = parseScene(text, "/projects/room");
    EXPECT_EQ(parsed, original) << text;
}

TEST(SceneJson, FileRoundTripResolvesPathsAgainstTheSceneFolder) {
    test::TempDir dir;
    const Scene original = fullScene(dir.path());
    writeSceneFile(original, dir / "scene.json");
    EXPECT_FALSE(fs::exists(dir / "scene.json.part"));
    const Scene read = readSceneFile(dir / "scene.json");
    EXPECT_EQ(read, original);
    EXPECT_EQ(read.volumes[0].file, dir.path() / "data" / "cfd.vdb");
}

TEST(SceneJson, MinimalSceneGetsDefaults) {
    const Scene s = parseScene(withLayers(kMinimalLayer), "/base");
    ASSERT_EQ(s.volumes.size(), 1u);
    EXPECT_EQ(s.volumes[0].file, fs::path("/base/a.vdb"));
    EXPECT_EQ(s.volumes[0].mode, RenderMode::Maximum);
    EXPECT_TRUE(s.volumes[0].visible);
    EXPECT_FALSE(s.volumes[0].valueRange.has_value());
    EXPECT_FALSE(s.camera.has_value());
    EXPECT_FALSE(s.model.has_value());
    EXPECT_EQ(s.render.width, 640);
}

TEST(SceneJson, UnknownModeNamesThePathAndTheMode) {
    const std::string e = errorOf(withLayers(kMinimalLayer + R"(, {"name": "b", "file": "b.vdb", "mode": "boundry"})"));
    EXPECT_EQ(e.rfind(R"(volumes[1].mode: unknown mode "boundry")", 0), 0u) << e;
    EXPECT_NE(e.find("boundary"), std::string::npos) << "lists the known modes: " << e;
}

TEST(SceneJson, EveryModeNameParses) {
    for (RenderMode m : allRenderModes()) {
        const std::string json = withLayers(R"({"name": "a", "file": "a.vdb", "mode": ")" + std::string(renderModeName(m)) + "\"}");
        EXPECT_EQ(parseScene(json, "/").volumes[0].mode, m);
    }
}

TEST(SceneJson, EveryRgbaOperatorRoundTripsAndMergeIsTheDefault) {
    EXPECT_EQ(parseScene(withLayers(kMinimalLayer), "/").volumes[0].rgbaOperator, RgbaOperator::Merge);
    for (const RgbaOperatorTraits& t : kRgbaOperatorTraits) {
        const std::string json = withLayers(R"({"name": "a", "file": "a.vdb", "operator": ")" + std::string(t.name) + "\"}");
        const Scene parsed = parseScene(json, "/");
        EXPECT_EQ(parsed.volumes[0].rgbaOperator, t.op) << t.name;
        EXPECT_EQ(parseScene(sceneToJson(parsed, "/"), "/"), parsed) << t.name;
    }
}

TEST(SceneJson, UnknownRgbaOperatorNamesThePathAndTheOperators) {
    const std::string e = errorOf(withLayers(kMinimalLayer + R"(, {"name": "b", "file": "b.vdb", "operator": "under"})"));
    EXPECT_EQ(e.rfind(R"(volumes[1].operator: unknown operator "under" (known: merge, over, in, out, atop, xor))", 0), 0u) << e;
    const std::string notText = errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "operator": 3})"));
    EXPECT_EQ(notText.rfind("volumes[0].operator: ", 0), 0u) << notText;
    const std::string hostile = errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "operator": "over\u001b[2J"})"));
    EXPECT_EQ(hostile.find('\x1b'), std::string::npos) << hostile;
    EXPECT_NE(hostile.find(R"(unknown operator "over\x1B[2J")"), std::string::npos) << hostile;
}

TEST(SceneJson, ReportsEachKindOfError) {
    EXPECT_EQ(errorOf(R"({"volumes": []})"), "bauvox_scene: missing");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 7})").rfind("bauvox_scene: format version 7 is newer", 0), 0u);
    EXPECT_EQ(errorOf(R"({"bauvox_scene": "1"})"), "bauvox_scene: expected an integer, got a string");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "volums": []})").rfind(R"(volums: unknown key "volums")", 0), 0u);
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a"})")), "volumes[0]: needs a \"file\" or an \"expression\"");
    EXPECT_EQ(errorOf(withLayers(R"({"name": "", "file": "a.vdb"})")), "volumes[0].name: must not be empty");
    EXPECT_EQ(errorOf(withLayers(kMinimalLayer + "," + kMinimalLayer)), R"(volumes[1].name: duplicate layer name "a")");
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "value_range": [2, 1]})")),
              "volumes[0].value_range: must be [min, max] with min < max");
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "value_range": [0, "x"]})")),
              "volumes[0].value_range[1]: expected a number, got a string");
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "transform": [1, 0, 0]})")),
              "volumes[0].transform: expected an array of 16 numbers");
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "transform": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1]})")),
              "volumes[0].transform: must be an invertible affine matrix (row-major, last row 0 0 0 1)");
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "transfer_function": {"preset": "rainbow"}})"))
                  .rfind(R"(volumes[0].transfer_function.preset: unknown preset "rainbow")", 0),
              0u);
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "transfer_function": {"colour": [[0, 0, 0, 0], [0.5, 2, 0, 0]]}})")),
              "volumes[0].transfer_function: colour knot 1: components must be in [0, 1]");
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "accumulation": {"scale": -1}})")),
              "volumes[0].accumulation.scale: must be positive");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "camera": {"position": [0, 0, 0], "target": [0, 0, 0]}})"),
              "camera.target: must differ from the position");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "camera": {"position": [0, 0, 0], "target": [0, 0, 1]}})"),
              "camera: \"up\" must not be zero or parallel to the view direction");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "render": {"size": [0, 10]}})"),
              "render.size[0]: must be between 1 and 16384, got 0");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "light": {"ambient": 1.5}})"), "light.ambient: must be between 0 and 1, got 1.5");
}

TEST(SceneJson, ReportsErrorsInModeParametersClippingAndConditions) {
    const std::string two = kMinimalLayer + R"(, {"name": "b", "file": "b.vdb")";
    EXPECT_EQ(errorOf(withLayers(two + R"(, "conditions": [{"layer": "c", "range": [0, 1]}]})")),
              R"(volumes[1].conditions[0].layer: unknown layer "c")");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "conditions": [{"layer": "b", "range": [0, 1]}]})")),
              "volumes[1].conditions[0].layer: a layer cannot be conditioned on itself");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "conditions": [{"layer": "a", "range": [2, 1]}]})")),
              "volumes[1].conditions[0].range: must be [min, max] with min <= max");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "conditions": [{"layer": "a", "range": [0, 1], "outside": "maybe"}]})")),
              R"(volumes[1].conditions[0].outside: must be "hide" or "show", got "maybe")");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "subset": {"min": [0, 0, 0], "max": [1, 0, 1]}})")),
              "volumes[1].subset: needs min < max on every axis");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "cross_section": {"w": {}}})")).rfind(R"(volumes[1].cross_section.w: unknown key "w")", 0), 0u);
    EXPECT_EQ(errorOf(withLayers(two + R"(, "surface": {"shininess": 0.5}})")),
              "volumes[1].surface.shininess: must be between 1 and 1024, got 0.5");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "max_hits": 0})")), "volumes[1].max_hits: must be between 1 and 64, got 0");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "volumes": [)" + kMinimalLayer +
                      R"(], "clipping": {"planes": [{"point": [0, 0, 0], "normal": [0, 0, 0]}]}})"),
              "clipping.planes[0].normal: must not be the zero vector");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "volumes": [)" + kMinimalLayer +
                      R"(], "clipping": {"planes": [{"point": [0, 0, 0], "normal": [1, 0, 0], "layers": ["x"]}]}})"),
              R"(clipping.planes[0].layers[0]: unknown layer "x")");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "clipping": {"box": {"min": [0, 0, 0], "max": [1, 1, 1], "remove": "all"}}})"),
              R"(clipping.box.remove: must be "inside" or "outside", got "all")");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "render": {"compositing": "over"}})"),
              R"(render.compositing: must be "merge" or "interleaved", got "over")");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "render": {"gpu_memory_mb": 0}})").rfind("render.gpu_memory_mb: ", 0), 0u)
        << errorOf(R"({"bauvox_scene": 1, "render": {"gpu_memory_mb": 0}})");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "render": {"gpu_memory_mb": "lots"}})").rfind("render.gpu_memory_mb: ", 0), 0u);
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "render": {"gpu_memory_mb": 1.5}})").rfind("render.gpu_memory_mb: ", 0), 0u);
}

TEST(SceneJson, ContoursAreReadWithDefaultsAndChecked) {
    const std::string two = kMinimalLayer + R"(, {"name": "b", "file": "b.vdb")";
    const Scene s = parseScene(withLayers(two + R"(, "contours": {"step": 0.5}})"), "/base");
    ASSERT_TRUE(s.volumes[1].contours);
    EXPECT_EQ(*s.volumes[1].contours, (ContourSettings{"", 0.5, 0.0, 1.5, {0.0, 0.0, 0.0, 1.0}})) << "this layer, black, 1.5 px";
    EXPECT_FALSE(s.volumes[0].contours) << "absent: no contours";
    const Scene rgb = parseScene(withLayers(two + R"(, "contours": {"layer": "a", "step": 2, "base": -1, "width_px": 20, "colour": [1, 0.5, 0]}})"), "/base");
    EXPECT_EQ(*rgb.volumes[1].contours, (ContourSettings{"a", 2.0, -1.0, 20.0, {1.0, 0.5, 0.0, 1.0}}));
    EXPECT_EQ(errorOf(withLayers(two + R"(, "contours": {"layer": "c", "step": 1}})")), R"(volumes[1].contours.layer: unknown layer "c")");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "contours": {"layer": "", "step": 1}})")),
              R"(volumes[1].contours.layer: must not be empty (leave "layer" out to contour this layer))");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "contours": {}})")), "volumes[1].contours.step: missing");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "contours": {"step": 0}})")), "volumes[1].contours.step: must be positive");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "contours": {"step": -0.5}})")), "volumes[1].contours.step: must be positive");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "contours": {"step": 1, "width_px": 0}})")), "volumes[1].contours.width_px: must be positive");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "contours": {"step": 1, "width_px": 20.5}})")), "volumes[1].contours.width_px: must be at most 20 pixels, got 20.5");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "contours": {"step": 1, "colour": [1, 0]}})")), "volumes[1].contours.colour: must be [r, g, b] or [r, g, b, a]");
    EXPECT_EQ(errorOf(withLayers(two + R"(, "contours": {"step": 1, "colour": [1, 0, 2]}})")).rfind("volumes[1].contours.colour[2]: must be between 0 and 1", 0), 0u);
    EXPECT_EQ(errorOf(withLayers(two + R"(, "contours": {"step": 1, "levels": 3}})")).rfind(R"(volumes[1].contours.levels: unknown key "levels")", 0), 0u);
}

TEST(SceneJson, DefaultModeParametersAreNotWritten) {
    const Scene s = parseScene(withLayers(kMinimalLayer), "/base");
    const std::string text = sceneToJson(s, "/base");
    for (const char* key : {"surface", "opaque_surface", "cross_section", "cloud", "operator", "subset", "conditions", "clipping", "contours"}) {
        EXPECT_EQ(text.find(std::string("\"") + key + "\""), std::string::npos) << key << " in\n" << text;
    }
}

TEST(SceneJson, SyntaxErrorsGiveLineAndColumn) {
    const std::string e = errorOf("{\n  \"bauvox_scene\": 1,\n  \"volumes\": [,]\n}");
    EXPECT_EQ(e.rfind("invalid JSON at line 3, column ", 0), 0u) << e;
}

TEST(SceneJson, FileErrorsNameTheFile) {
    test::TempDir dir;
    try {
        readSceneFile(dir / "missing.json");
        FAIL();
    } catch (const FileError& e) {
        EXPECT_EQ(e.file(), dir / "missing.json");
    }
    std::ofstream(dir / "bad.json") << withLayers(R"({"name": "a", "file": "a.vdb", "mode": "boundry"})");
    try {
        readSceneFile(dir / "bad.json");
        FAIL();
    } catch (const FileError& e) {
        const std::string expected = (dir / "bad.json").string() + R"(: volumes[0].mode: unknown mode "boundry")";
        EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u) << e.what();
    }
}

TEST(SceneJson, HostileNumbersAreRefusedWithTheirPath) {
    // A step of a picometre would ask for billions of samples per ray: refused, not clamped.
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "volumes": [], "render": {"step": 1e-12}})"),
              "render.step: must be 0 (automatic) or at least 1e-06 m");
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "cloud": {"reference_step": 1e-9}})")),
              "volumes[0].cloud.reference_step: must be 0 (automatic) or at least 1e-06 m");
    EXPECT_EQ(parseScene(R"({"bauvox_scene": 1, "volumes": [], "render": {"step": 0}})", "/base").render.stepSize, 0.0);
    EXPECT_EQ(parseScene(R"({"bauvox_scene": 1, "volumes": [], "render": {"step": 1e-6}})", "/base").render.stepSize, 1e-6);
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "volumes": [], "render": {"size": [100000, 100]}})").rfind("render.size", 0), 0u);
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "time_step": 1e12})")).rfind("volumes[0].time_step", 0), 0u);
}

TEST(SceneJson, HugeFilesAndNonFilesAreRefusedBeforeReading) {
    test::TempDir dir;
    // Sparse: the size is there without writing 65 MiB.
    { std::ofstream(dir / "huge.json") << withLayers(kMinimalLayer); }
    std::filesystem::resize_file(dir / "huge.json", (std::uintmax_t{64} << 20) + 1);
    try {
        readSceneFile(dir / "huge.json");
        FAIL();
    } catch (const FileError& e) {
        EXPECT_EQ(e.file(), dir / "huge.json");
        EXPECT_NE(std::string(e.what()).find("at most 64 MiB"), std::string::npos) << e.what();
    }
    ASSERT_EQ(::mkfifo((dir / "pipe.json").c_str(), 0600), 0);
    try {
        readSceneFile(dir / "pipe.json");  // would block forever if it were opened
        FAIL();
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    }
}

TEST(SceneJson, NumbersBeyondADoubleAreAnErrorNotACrash) {
    // nlohmann reports these as out_of_range, not as a parse error (found by fuzz_scene_json).
    const std::string e = errorOf(R"({"bauvox_scene": 1, "volumes": [], "render": {"step": 1e400}})");
    EXPECT_EQ(e.rfind("invalid JSON: ", 0), 0u) << e;
    EXPECT_NE(e.find("1e400"), std::string::npos) << e;
}

TEST(SceneJson, FileContentInMessagesIsEscaped) {
    // A key with a terminal escape (valid JSON: \u001b), a mode name with a bell, broken UTF-8, invalid JSON
    // whose last-read bytes are control characters: every message is printable, valid UTF-8.
    const std::string key = errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "\u001b[2Jx": 1})"));
    EXPECT_EQ(key.find('\x1b'), std::string::npos) << key;
    EXPECT_NE(key.find("volumes[0].\\x1B[2Jx: unknown key"), std::string::npos) << key;
    const std::string mode = errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "mode": "max\u0007"})"));
    EXPECT_NE(mode.find("unknown mode \"max\\x07\""), std::string::npos) << mode;
    const std::string utf8 = errorOf(withLayers("{\"name\": \"a\", \"file\": \"a.vdb\", \"mode\": \"\xff\"}"));
    EXPECT_NE(utf8.find("last read: '\"\\xFF'"), std::string::npos) << "JSON refuses broken UTF-8, quoting it escaped: " << utf8;
    const std::string broken = errorOf(std::string("{\"bauvox_scene\": 1, \x01\x1b[31m", 23));
    EXPECT_EQ(broken.find('\x1b'), std::string::npos) << broken;
    EXPECT_EQ(broken.find('\x01'), std::string::npos) << broken;
    for (const std::string& m : {key, mode, utf8, broken}) {
        for (const char c : m) EXPECT_TRUE(static_cast<unsigned char>(c) >= 0x20) << m;
    }
}

TEST(SceneJson, TimeLineRoundTripsAndOldTimeStepsAreFrozen) {
    const Scene s = parseScene(R"({"bauvox_scene": 1, "time": {"current": 30, "interpolation": "linear"}, "volumes": [
        {"name": "a", "file": "a.vdb", "time": {"offset": -5}},
        {"name": "b", "file": "b.vdb", "time": {"frozen": 2}},
        {"name": "c", "file": "c.vdb", "time_step": 3},
        {"name": "d", "file": "d.vdb"}]})",
                               "/base");
    EXPECT_EQ(s.time.current, 30.0);
    EXPECT_EQ(s.time.interpolation, TimeInterpolation::Linear);
    EXPECT_EQ(s.volumes[0].time.offset, -5.0);
    EXPECT_FALSE(s.volumes[0].time.frozenStep);
    EXPECT_EQ(s.volumes[1].time.frozenStep, std::optional<std::size_t>(2));
    EXPECT_EQ(s.volumes[2].time.frozenStep, std::optional<std::size_t>(3)) << "an old scene's time_step is a frozen step";
    EXPECT_EQ(s.volumes[3].time, LayerTime{}) << "follows the time line";
    const std::string text = sceneToJson(s, "/base");
    EXPECT_EQ(text.find("time_step"), std::string::npos) << "written as time.frozen:\n" << text;
    EXPECT_EQ(parseScene(text, "/base"), s) << text;

    const std::string plain = sceneToJson(parseScene(withLayers(kMinimalLayer), "/base"), "/base");
    EXPECT_EQ(plain.find("\"time\""), std::string::npos) << "the default time line is not written:\n" << plain;
}

TEST(SceneJson, TimeLineErrorsNameThePath) {
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "time": {"current": 0, "interpolation": "cubic"}})"),
              R"(time.interpolation: must be "nearest" or "linear", got "cubic")");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "time": {"current": "soon"}})"), "time.current: expected a number, got a string");
    EXPECT_EQ(errorOf(R"({"bauvox_scene": 1, "time": {"now": 1}})").rfind(R"(time.now: unknown key "now")", 0), 0u);
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "time": {"frozen": -1}})")),
              "volumes[0].time.frozen: must be between 0 and 1000000, got -1");
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "time": {"frozen": 1.5}})")),
              "volumes[0].time.frozen: expected an integer, got a number");
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "time": {"offset": 2e9}})")),
              "volumes[0].time.offset: must be between -1e+09 and 1e+09, got 2e+09");
    EXPECT_EQ(errorOf(withLayers(R"({"name": "a", "file": "a.vdb", "time": {"frozen": 1}, "time_step": 2})")),
              R"(volumes[0].time_step: give either "time_step" or "time": {"frozen": ...}, not both)");
}

TEST(SceneJson, AnimationRoundTripsEveryField) {
    const Scene s = parseScene(R"({"bauvox_scene": 1, "volumes": [{"name": "air", "file": "a.vdb"}], "animation": {
        "fps": 30, "duration": 2.5,
        "camera": [{"at": 0, "position": [8, -6, 5], "target": [2, 2, 1], "up": [0, 0, 1], "fov_y_deg": 40},
                   {"at": 1.5, "position": [6, -3, 3], "target": [2, 2, 1]}],
        "actions": [{"action": "orbit", "start": 0, "end": 2, "degrees": -90},
                    {"action": "fly_to", "start": 2, "end": 2.5, "position": [2, -1, 2], "target": [2, 2, 1], "fov_y_deg": 60}],
        "time": [{"at": 0, "value": 0}, {"at": 2.5, "value": 600}],
        "opacity": [{"layer": "air", "keys": [{"at": 0, "value": 0}, {"at": 1, "value": 1}]}]}})",
                               "/base");
    ASSERT_TRUE(s.animation);
    const Animation& a = *s.animation;
    EXPECT_EQ(a.fps, 30);
    EXPECT_EQ(a.frameCount, 75);
    EXPECT_EQ(a.duration, std::optional<double>(2.5));
    ASSERT_EQ(a.camera.size(), 2u);
    EXPECT_EQ(a.camera[1].at, 1.5);
    EXPECT_EQ(a.camera[0].view.fovYDegrees, 40.0);
    EXPECT_EQ(a.camera[1].view.fovYDegrees, schema::kFovY.defaultValue);
    ASSERT_EQ(a.actions.size(), 2u);
    EXPECT_EQ(a.actions[0].kind, CameraActionKind::Orbit);
    EXPECT_EQ(a.actions[0].degrees, -90.0);
    EXPECT_EQ(a.actions[1].kind, CameraActionKind::FlyTo);
    EXPECT_EQ(a.actions[1].view.position, glm::dvec3(2, -1, 2));
    EXPECT_EQ(a.actions[1].view.fovYDegrees, 60.0);
    ASSERT_EQ(a.time.size(), 2u);
    EXPECT_EQ(a.time[1].value, 600.0);
    ASSERT_EQ(a.opacity.size(), 1u);
    EXPECT_EQ(a.opacity[0].layer, "air");
    EXPECT_EQ(a.opacity[0].keys[1].at, 1.0);
    const std::string text = sceneToJson(s, "/base");
    EXPECT_EQ(parseScene(text, "/base"), s) << text;

    const Scene byFrames = parseScene(R"({"bauvox_scene": 1, "animation": {"frames": 12}})", "/base");
    ASSERT_TRUE(byFrames.animation);
    EXPECT_EQ(byFrames.animation->frameCount, 12);
    EXPECT_EQ(byFrames.animation->fps, 25);
    EXPECT_FALSE(byFrames.animation->duration);
    const std::string framesText = sceneToJson(byFrames, "/base");
    EXPECT_NE(framesText.find("\"frames\": 12"), std::string::npos) << framesText;
    EXPECT_EQ(parseScene(framesText, "/base"), byFrames);
    EXPECT_EQ(sceneToJson(parseScene(withLayers(kMinimalLayer), "/base"), "/base").find("animation"), std::string::npos);
}

TEST(SceneJson, AnimationErrorsNameThePath) {
    const auto animation = [](const std::string& body) {
        return errorOf(R"({"bauvox_scene": 1, "volumes": [{"name": "air", "file": "a.vdb"}], "animation": )" + body + "}");
    };
    EXPECT_EQ(animation(R"({"fps": 25})"), R"(animation: needs the video's length: "duration" (seconds) or "frames")");
    EXPECT_EQ(animation(R"({"frames": 10, "duration": 1})"), R"(animation: give either "duration" or "frames", not both)");
    EXPECT_EQ(animation(R"({"frames": 0})"), "animation.frames: must be between 1 and 1000000, got 0");
    EXPECT_EQ(animation(R"({"fps": 29.97, "frames": 3})"), "animation.fps: expected an integer, got a number");
    EXPECT_EQ(animation(R"({"fps": 25, "duration": 1.02})").rfind("animation.duration: a duration of 1.02 s at 25 frames/s is 25.5 frames", 0), 0u);
    EXPECT_EQ(animation(R"({"duration": 0})"), "animation.duration: must be positive");
    EXPECT_EQ(animation(R"({"frames": 5, "camera": [{"at": 1, "position": [0, 0, 0], "target": [1, 0, 0]},
                                                    {"at": 1, "position": [0, 0, 1], "target": [1, 0, 0]}]})"),
              "animation.camera[1].at: keyframe times must increase: 1 s follows 1 s");
    EXPECT_EQ(animation(R"({"frames": 5, "camera": [{"at": 0, "position": [0, 0, 0], "target": [0, 0, 0]}]})"),
              "animation.camera[0].target: must differ from the position");
    EXPECT_EQ(animation(R"({"frames": 5, "camera": [{"at": 0, "position": [0, 0, 0], "target": [0, 0, 1]}]})"),
              R"(animation.camera[0]: "up" must not be zero or parallel to the view direction)");
    EXPECT_EQ(animation(R"({"frames": 5, "camera": [{"at": -1, "position": [0, 0, 0], "target": [1, 0, 0]}]})"),
              "animation.camera[0].at: must be between 0 and 86400, got -1");
    EXPECT_EQ(animation(R"({"frames": 5, "actions": [{"action": "zoom", "start": 0, "end": 1}]})"),
              R"(animation.actions[0].action: unknown action "zoom" (known: orbit, fly_to))");
    EXPECT_EQ(animation(R"({"frames": 5, "actions": [{"action": "orbit", "start": 2, "end": 1}]})"),
              "animation.actions[0].end: must be after start (2 s)");
    EXPECT_EQ(animation(R"({"frames": 5, "actions": [{"action": "orbit", "start": 0, "end": 1, "position": [1, 2, 3]}]})")
                  .rfind(R"(animation.actions[0].position: unknown key "position")", 0),
              0u);
    EXPECT_EQ(animation(R"({"frames": 5, "actions": [{"action": "fly_to", "start": 0, "end": 1}]})"),
              "animation.actions[0].position: missing");
    EXPECT_EQ(animation(R"({"frames": 5, "opacity": [{"layer": "ghost", "keys": [{"at": 0, "value": 1}]}]})"),
              R"(animation.opacity[0].layer: unknown layer "ghost")");
    EXPECT_EQ(animation(R"({"frames": 5, "opacity": [{"layer": "air", "keys": [{"at": 0, "value": 1.5}]}]})"),
              "animation.opacity[0].keys[0].value: must be between 0 and 1, got 1.5");
    EXPECT_EQ(animation(R"({"frames": 5, "opacity": [{"layer": "air", "keys": []}]})"),
              "animation.opacity[0].keys: expected at least 1 elements, got 0");
    EXPECT_EQ(animation(R"({"frames": 5, "opacity": [{"layer": "air", "keys": [{"at": 0, "value": 1}]},
                                                     {"layer": "air", "keys": [{"at": 0, "value": 1}]}]})"),
              R"(animation.opacity[1].layer: a second opacity track for layer "air")");
    EXPECT_EQ(animation(R"({"frames": 5, "time": [{"at": 2, "value": 0}, {"at": 1, "value": 1}]})"),
              "animation.time[1].at: keyframe times must increase: 1 s follows 2 s");
}
