// Small pieces of the viewer with no window: legend ticks, colour conversion, hidden-part
// patterns, import kind guessing, value formatting.

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "TestSupport.hpp"
#include "bauvox/core/MeshBuilder.hpp"
#include "bauvox/core/Volume.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"
#include "viewer/ImportDialog.hpp"
#include "viewer/ValueProbe.hpp"
#include "viewer/panels/ModelPanel.hpp"
#include "viewer/widgets/ColourMath.hpp"
#include "viewer/widgets/LegendTicks.hpp"

using namespace bauvox;
using namespace bauvox::app;

TEST(LegendTicks, NiceNumbersInsideTheRange) {
    EXPECT_EQ(niceTicks(0.0, 0.8, 5), (std::vector<double>{0.0, 0.2, 0.4, 0.6, 0.8}));
    EXPECT_EQ(niceTicks(17.0, 26.0, 5), (std::vector<double>{18.0, 20.0, 22.0, 24.0, 26.0}));
    const auto many = niceTicks(-3.7, 1234.5, 8);
    ASSERT_FALSE(many.empty());
    EXPECT_LE(many.size(), 8u);
    EXPECT_GE(many.front(), -3.7);
    EXPECT_LE(many.back(), 1234.5);
    for (std::size_t i = 1; i < many.size(); ++i) EXPECT_NEAR(many[i] - many[i - 1], 200.0, 1e-9);
    EXPECT_EQ(niceTicks(-0.3, 0.3, 3), (std::vector<double>{-0.2, 0.0, 0.2})) << "zero is exactly zero";
    EXPECT_TRUE(niceTicks(1.0, 1.0, 5).empty());
    EXPECT_TRUE(niceTicks(0.0, std::nan(""), 5).empty());
}

TEST(LegendTicks, LabelsShowTheDigitsTheSpacingNeeds) {
    EXPECT_EQ(formatTick(0.4, 0.2), "0.4");
    EXPECT_EQ(formatTick(20.0, 2.0), "20");
    EXPECT_EQ(formatTick(0.05, 0.05), "0.05");
    EXPECT_EQ(formatTick(2e-6, 1e-6), "2e-06");
    EXPECT_EQ(formatTick(3e7, 1e7), "3e+07");
}

TEST(ColourMath, HsvRoundTripsAndKnownColours) {
    EXPECT_EQ(rgbToHsv({1, 0, 0}), glm::dvec3(0, 1, 1));
    EXPECT_NEAR(rgbToHsv({0, 1, 0}).x, 1.0 / 3.0, 1e-12);
    EXPECT_EQ(rgbToHsv({0.5, 0.5, 0.5}), glm::dvec3(0, 0, 0.5)) << "greys have hue 0";
    for (const glm::dvec3 c : {glm::dvec3(0.2, 0.7, 0.4), glm::dvec3(0.9, 0.1, 0.6), glm::dvec3(0.3, 0.3, 0.8), glm::dvec3(1, 1, 0)}) {
        EXPECT_LT(glm::length(hsvToRgb(rgbToHsv(c)) - c), 1e-12);
    }
}

namespace {

Mesh modelWithClasses() {
    Mesh m;
    const auto part = [](std::string name, std::string type, std::string id) {
        MeshPart p;
        p.name = std::move(name);
        p.type = std::move(type);
        p.id = std::move(id);
        return p;
    };
    m.parts = {part("Wall 1", "IfcWall", "w1"), part("Wall 2", "IfcWall", "w2"), part("Window", "IfcWindow", "n1"),
               part("Roof", "IfcRoof", "r1"), part("Slab", "IfcSlab", "s1")};
    return m;
}

std::vector<bool> hiddenBy(const Mesh& m, const std::vector<std::string>& patterns) {
    std::vector<bool> hidden;
    for (const MeshPart& p : m.parts) {
        hidden.push_back(std::any_of(patterns.begin(), patterns.end(), [&](const std::string& s) { return partMatches(p, s); }));
    }
    return hidden;
}

}  // namespace

TEST(HiddenPartPatterns, HideExactlyTheFlaggedPartsUsingClassesWhereWhole) {
    const Mesh m = modelWithClasses();
    const std::vector<bool> hidden{true, true, false, true, false};
    const auto patterns = partPatterns(m, hidden, {});
    EXPECT_EQ(hiddenBy(m, patterns), hidden);
    EXPECT_EQ(patterns, (std::vector<std::string>{"IfcRoof", "IfcWall"})) << "whole classes by name";
    const std::vector<bool> oneWall{false, true, false, false, false};
    EXPECT_EQ(partPatterns(m, oneWall, {}), std::vector<std::string>{"w2"});
    EXPECT_TRUE(partPatterns(m, std::vector<bool>(5, false), {"IfcWall"}).empty()) << "showing all drops the class";
}

TEST(HiddenPartPatterns, KeepPatternsThatMatchNoPart) {
    const Mesh m = modelWithClasses();
    const auto patterns = partPatterns(m, {false, false, true, false, false}, {"IfcFurniture", "w1"});
    EXPECT_EQ(patterns, (std::vector<std::string>{"IfcFurniture", "IfcWindow"}));
}

TEST(ModelRooms, ARoomClipsEveryLayerToItsBoundsAndKeepsTheWalls) {
    MeshBuilder b;
    b.beginPart("Wall", {1, 1, 1, 1}, "IfcWall");
    b.addBox({-1, -1, 0}, {0, 5, 3});
    b.beginPart("R-101", {1, 1, 1, 1}, "IfcSpace");
    b.addBox({0, 0, 0}, {4, 5, 2.8f});
    const Mesh m = b.build();
    EXPECT_FALSE(m.parts[0].isRoom());
    ASSERT_TRUE(m.parts[1].isRoom());
    const auto box = roomClipBox(m, 1);
    ASSERT_TRUE(box.has_value());
    EXPECT_NEAR(box->min.x, 0.0, 1e-6);
    EXPECT_NEAR(box->max.x, 4.0, 1e-6);
    EXPECT_NEAR(box->max.z, 2.8, 1e-6);
    EXPECT_FALSE(box->removeInside) << "keeps only the inside";
    EXPECT_FALSE(box->clipsModel) << "the walls around the room stay";
    EXPECT_EQ(box->layers, std::vector<std::string>{"*"});
    EXPECT_FALSE(roomClipBox(m, 7).has_value());
}

TEST(ModelDetails, EverythingTheModelSaysAboutAPart) {
    MeshPart p;
    p.type = "IfcWallStandardCase";
    p.predefinedType = "SOLIDWALL";
    p.name = "Wand-Ext-ERDG-1";
    p.id = "2XPyKWY018sA1ygZKgQPtU";
    p.storey = "Erdgeschoss";
    p.objectType = "Basic Wall:Exterior - 300mm";
    p.materials = {"Putz", "Ziegel"};
    p.propertySets = {{"Pset_WallCommon", {{"IsExternal", "true", ""}, {"ThermalTransmittance", "0.24", "W/(m²K)"}}}};
    p.quantitySets = {{"BaseQuantities", {{"NetVolume", "2.34", "m³"}}}};
    const QString text = describePart(p);
    for (const char* line : {"Class: IfcWallStandardCase (SOLIDWALL)", "Name: Wand-Ext-ERDG-1", "GlobalId: 2XPyKWY018sA1ygZKgQPtU",
                             "Storey: Erdgeschoss", "Type: Basic Wall:Exterior - 300mm", "Materials: Putz, Ziegel", "Pset_WallCommon",
                             "    IsExternal = true", "    ThermalTransmittance = 0.24 W/(m²K)", "BaseQuantities", "    NetVolume = 2.34 m³"}) {
        EXPECT_TRUE(text.split(QLatin1Char('\n')).contains(QString::fromUtf8(line))) << line << "\n" << text.toStdString();
    }
    EXPECT_FALSE(text.contains(QStringLiteral("Long name"))) << "empty fields are left out";
    MeshPart obj;
    obj.name = "person";
    obj.id = "root/person";
    EXPECT_EQ(describePart(obj), QStringLiteral("Name: person\nNode: root/person"));
}

TEST(ImportDialog, KindsAndFiltersComeFromTheImportersClassification) {
    using Kind = ImportRequest::Kind;
    EXPECT_EQ(guessImportKind(test::sharedData("ifc/AC14-FZK-Haus.ifc")), Kind::BuildingModel);
    EXPECT_EQ(guessImportKind(test::sharedData("pointcloud/bunny.ply")), Kind::BuildingModel) << "a PLY with faces";
    EXPECT_EQ(guessImportKind(test::sharedData("pointcloud/bunny.pcd")), Kind::Measurement);
    EXPECT_EQ(guessImportKind(test::sharedData("gpr/gssi_single/FILE____032.DZT")), Kind::Measurement);
    EXPECT_EQ(guessImportKind(test::sharedData("gpr/gprmax_synthetic/cylinder_Bscan_2D.h5")), Kind::Measurement);
    EXPECT_EQ(guessImportKind(test::sharedData("volume/hdf5/PMA_1x1x1.h5")), Kind::Volume) << "HDF5 that is not gprMax output";
    EXPECT_EQ(guessImportKind(test::sharedData("volume/headsq/quarter.nhdr")), Kind::Volume);
    EXPECT_EQ(guessImportKind("no-such-file.obj"), Kind::Volume) << "unreadable: the volume page reports why";

    // Every extension the importers list for a use is in the dialog's filter for it, and only there.
    const QString all = importFileFilter().section(QStringLiteral(";;"), 0, 0);
    for (const Kind use : {Kind::Volume, Kind::Measurement, Kind::BuildingModel}) {
        const QString filter = fileFilterFor(use);
        const auto extensions = importers::extensionsFor(use);
        ASSERT_FALSE(extensions.empty());
        for (const std::string& ext : extensions) {
            const QString pattern = QStringLiteral("*") + QString::fromStdString(ext);
            EXPECT_TRUE(filter.contains(pattern + QLatin1Char(' ')) || filter.contains(pattern + QLatin1Char(')'))) << ext;
            EXPECT_TRUE(all.contains(pattern)) << ext;
        }
    }
    EXPECT_TRUE(fileFilterFor(Kind::Measurement).contains(QStringLiteral("*.dzt")));
    EXPECT_FALSE(fileFilterFor(Kind::Volume).contains(QStringLiteral("*.dzt")));
    EXPECT_TRUE(fileFilterFor(Kind::BuildingModel).contains(QStringLiteral("*.ifc")));
}

TEST(ValueProbe, DescribesEachKindOfValue) {
    ValueProbe::LayerValue v;
    v.name = "air velocity";
    v.unit = "m/s";
    v.hit = true;
    v.value = 0.4234;
    v.mode = RenderMode::Maximum;
    EXPECT_EQ(ValueProbe::describe(v), "air velocity 0.423 m/s (maximum)");
    v.kind = ValueProbe::Kind::AtHit;
    v.mode = RenderMode::Boundary;
    EXPECT_EQ(ValueProbe::describe(v), "air velocity 0.423 m/s at the surface");
    v.kind = ValueProbe::Kind::MaximumAlongRay;
    v.visible = false;
    EXPECT_EQ(ValueProbe::describe(v), "air velocity max 0.423 m/s along the ray [hidden]");
    v.hit = false;
    EXPECT_EQ(ValueProbe::describe(v), "air velocity – [hidden]");
}

TEST(ValueProbe, ALitLayerIsProbedWithoutItsGradientAndGivesTheReferencesValues) {
    // A boundary (lit) layer over a radial field 1 - |p| (sphere of radius 0.5 at the threshold
    // 0.5): the probe prepares no gradient (a large layer's would cost seconds on the GUI thread),
    // and its hit value and point are those of the reference prepared with the gradient.
    auto volume = std::make_shared<Volume>(Dims3{33, 33, 33}, ScalarType::Float32);
    volume->setSpacing(glm::dvec3(1.0 / 16.0));
    volume->setOrigin(glm::dvec3(-1.0));
    auto values = volume->mutableValues<float>();
    for (std::int64_t z = 0; z < 33; ++z)
        for (std::int64_t y = 0; y < 33; ++y)
            for (std::int64_t x = 0; x < 33; ++x) {
                const glm::dvec3 p = glm::dvec3(x, y, z) / 16.0 - 1.0;
                values[static_cast<std::size_t>((z * 33 + y) * 33 + x)] = static_cast<float>(1.0 - glm::length(p));
            }
    volume->setName("field");
    VolumeLayer layer = test::probeLayer("field", RenderMode::Boundary, 0.0, 1.0);
    layer.surface.threshold = 0.5;
    const SceneData data = test::makeScene({layer}, {volume}, nullptr, {0, -3, 0}, {0, 0, 0}, 0.01, 48);

    ValueProbe probe;
    probe.update(data, {0}, 48, 48);
    ASSERT_TRUE(probe.ready());
    EXPECT_EQ(probe.gradientBytes(), 0u);
    const ValueProbe::Result r = probe.probe(24.0f, 24.0f);
    ASSERT_EQ(r.layers.size(), 1u);
    ASSERT_TRUE(r.layers[0].hit);

    const render::FrameSetup frame = render::prepareFrame(data, 48, 48);
    ASSERT_TRUE(frame.layers[0].needsGradient) << "the layer is lit: the view needs its gradient";
    const auto lit = render::ReferenceRenderer::prepare(frame);
    ASSERT_FALSE(lit.gradients[0].empty());
    const glm::vec3 d = lit.frame.rays.direction(24.0f, 24.0f);
    const auto hit = render::ReferenceRenderer::boundedHit(lit, 0, d, render::kNoHit);
    ASSERT_TRUE(hit.hit);
    EXPECT_FLOAT_EQ(static_cast<float>(r.layers[0].value), hit.value);
    ASSERT_TRUE(r.layers[0].layerPoint);
    EXPECT_LT(glm::distance(*r.layers[0].layerPoint, glm::dvec3(lit.frame.rays.eye + hit.distance * d)), 1e-6);
    EXPECT_NEAR(glm::length(*r.layers[0].layerPoint), 0.5, 0.02) << "the hit lies on the sphere |p| = 0.5";
}
