#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/Scene.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/core/SceneSchema.hpp"

using namespace bauvox;

namespace {

/// How the docs write a number: integers without a point, others as %g.
std::string formatNumber(double v) {
    if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

/// The table rows of the section of docs/scene-format.md headed "### `object`" (or ####).
std::vector<std::string> sectionRows(const std::string& doc, std::string_view object) {
    std::vector<std::string> rows;
    std::istringstream lines(doc);
    std::string line;
    bool inside = false;
    // Built by appending: GCC 12 warns falsely (-Wrestrict) on "`" + std::string(...).
    std::string heading(1, '`');
    heading.append(object).push_back('`');
    while (std::getline(lines, line)) {
        if (line.rfind("#", 0) == 0) {
            inside = (line.rfind("### ", 0) == 0 || line.rfind("#### ", 0) == 0) && line.find(heading) != std::string::npos &&
                     line.substr(line.find(' ') + 1) == heading;
            continue;
        }
        if (inside && line.rfind("| ", 0) == 0) rows.push_back(line);
    }
    return rows;
}

std::vector<std::string> cells(const std::string& row) {
    std::vector<std::string> out;
    std::size_t start = 1;
    while (start < row.size()) {
        const std::size_t end = row.find(" |", start);
        if (end == std::string::npos) break;
        out.push_back(row.substr(start, end - start));
        start = end + 2;
    }
    return out;
}

}  // namespace

TEST(SceneSchema, DocsStateEveryBoundedNumbersDefaultAndRange) {
    std::ifstream in(std::string(BAUVOX_SOURCE_DIR) + "/docs/scene-format.md");
    ASSERT_TRUE(in) << "docs/scene-format.md";
    const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const schema::NumberField* f : schema::kNumberFields) {
        SCOPED_TRACE(std::string(f->object) + "." + std::string(f->key));
        const std::vector<std::string> rows = sectionRows(doc, f->object);
        ASSERT_FALSE(rows.empty()) << "no table under ### `" << f->object << "`";
        const std::string key = "`" + std::string(f->key) + "`";
        const auto row = std::find_if(rows.begin(), rows.end(), [&](const std::string& r) { return r.find(key) != std::string::npos; });
        ASSERT_NE(row, rows.end()) << "no row names " << key;
        const std::vector<std::string> c = cells(*row);
        ASSERT_GE(c.size(), 4u) << *row;
        if (!std::isnan(f->defaultValue)) {
            EXPECT_NE(c[2].find(formatNumber(f->defaultValue)), std::string::npos) << "default " << formatNumber(f->defaultValue) << " in: " << *row;
        }
        std::string range = f->max >= schema::kUnbounded ? (f->minExclusive ? "> " : ">= ") + formatNumber(f->min)
                                                          : formatNumber(f->min) + ".." + formatNumber(f->max);
        if (f->smallestNonZero > 0) range = "0, or " + formatNumber(f->smallestNonZero) + ".." + formatNumber(f->max);
        EXPECT_NE(row->find(range), std::string::npos) << "range " << range << " in: " << *row;
    }
}

TEST(SceneSchema, DefaultsOfTheSceneTypesAreTheSchemas) {
    const VolumeLayer layer;
    EXPECT_EQ(layer.maxHits, schema::kMaxHits.defaultValue);
    EXPECT_EQ(layer.time.offset, schema::kTimeOffset.defaultValue);
    EXPECT_FALSE(layer.time.frozenStep) << "derived: follows the scene's time";
    EXPECT_EQ(layer.cloud.referenceStep, schema::kCloudReferenceStep.defaultValue);
    EXPECT_FALSE(layer.accumulation.scale) << "derived: automatic";
    const Scene scene;
    EXPECT_EQ(scene.render.width, schema::kRenderWidth.defaultValue);
    EXPECT_EQ(scene.render.height, schema::kRenderHeight.defaultValue);
    EXPECT_EQ(scene.render.stepSize, schema::kRenderStep.defaultValue);
    EXPECT_EQ(scene.light.ambient, schema::kLightAmbient.defaultValue);
    EXPECT_EQ(scene.light.diffuse, schema::kLightDiffuse.defaultValue);
    EXPECT_EQ(Camera{}.fovYDegrees, schema::kFovY.defaultValue);
    EXPECT_EQ(scene.time.current, schema::kTimeCurrent.defaultValue);
}

TEST(SceneSchema, TheParserEnforcesEachRangeAtItsEnds) {
    const auto layerWith = [](const std::string& json) {
        return R"({"bauvox_scene": 1, "volumes": [{"name": "a", "file": "a.vdb", )" + json + "}]}";
    };
    EXPECT_NO_THROW(parseScene(layerWith(R"("max_hits": 64)"), "s.json"));
    EXPECT_NO_THROW(parseScene(layerWith(R"("max_hits": 1)"), "s.json"));
    EXPECT_THROW(parseScene(layerWith(R"("max_hits": 65)"), "s.json"), SceneError);
    EXPECT_THROW(parseScene(layerWith(R"("max_hits": 0)"), "s.json"), SceneError);
    EXPECT_THROW(parseScene(layerWith(R"("accumulation": {"scale": 0})"), "s.json"), SceneError);
    EXPECT_NO_THROW(parseScene(layerWith(R"("accumulation": {"scale": 1e-9})"), "s.json"));
    EXPECT_NO_THROW(parseScene(layerWith(R"("surface": {"shininess": 1024})"), "s.json"));
    EXPECT_THROW(parseScene(layerWith(R"("surface": {"shininess": 1025})"), "s.json"), SceneError);
    EXPECT_THROW(parseScene(R"({"bauvox_scene": 1, "camera": {"position": [0,0,0], "target": [1,0,0], "fov_y_deg": 171}})", "s.json"),
                 SceneError);
}
