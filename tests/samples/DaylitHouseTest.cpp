// The daylit-house sample: its daylight factor against closed forms and a finer integration, its
// volume and scene as written.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <numbers>

#include "TestSupport.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/samples/Samples.hpp"

using namespace bauvox;
using namespace bauvox::samples::daylit_house;

namespace {

/// A room lit by one south window (wall 0) from u0 to u1, z0 to z1.
Room southRoom(double u0, double u1, double z0, double z1) {
    return Room{"test", {0.0, 0.0, 0.0}, {6.0, 10.0, 2.6}, {Window{"w", 0, u0, u1, z0, z1}}};
}

}  // namespace

TEST(DaylitHouse, UniformSkyMatchesTheConfigurationFactorOfAPerpendicularRectangle) {
    // A horizontal element at height z0 straight in front of the window's lower-left corner sees
    // the window (a x h at distance d to the outer face) without the reveal cutting in, and under a
    // uniform sky receives pi L F with F = (atan(a/d) - d/sqrt(d^2+h^2) atan(a/sqrt(d^2+h^2))) / (2 pi).
    const double a = 2.0, h = 1.5;
    for (double depth : {0.5, 2.0, 4.0}) {
        const Room room = southRoom(1.0, 1.0 + a, 1.0, 1.0 + h);
        const double d = depth + kExteriorWall;
        const double s = std::sqrt(d * d + h * h);
        const double F = (std::atan(a / d) - d / s * std::atan(a / s)) / (2.0 * std::numbers::pi);
        const double expected = 100.0 * kGlazingTransmittance * F;
        const double got = daylightFactor(room, {1.0, depth, 1.0}, 0.005, Sky::Uniform);
        EXPECT_NEAR(got, expected, 2e-3 * expected) << "depth " << depth;
    }
}

TEST(DaylitHouse, TheRevealShadesGrazingViewsAndTheFloorBelowTheSillSeesLess) {
    const Room room = southRoom(1.0, 4.6, 0.9, 2.3);
    // Beside the window, close to the wall: every ray to the glazing hits the reveal first.
    EXPECT_EQ(daylightFactor(room, {5.5, 0.05, 1.5}), 0.0);
    // Above the window's head no ray to it rises: no sky.
    EXPECT_EQ(daylightFactor(room, {2.8, 1.0, 2.4}), 0.0);
    // In front of it, the daylight factor falls with depth into the room.
    double previous = 1e9;
    for (double y : {0.5, 1.0, 2.0, 4.0, 8.0}) {
        const double df = daylightFactor(room, {2.8, y, 0.8});
        EXPECT_GT(df, 0.0);
        EXPECT_LT(df, previous) << "at y = " << y;
        previous = df;
    }
}

TEST(DaylitHouse, TheSampleCellSizeIsWithinHalfAPercentOfAFineIntegration) {
    // The volume's cells (0.1 m) against 0.01 m cells, at every room's grid of points at least
    // 0.5 m from the windows' walls: the error docs/samples.md states.
    double worst = 0.0;
    for (const Room& room : rooms()) {
        for (double x = room.min.x + 0.5; x < room.max.x - 0.4; x += 1.1) {
            for (double y = room.min.y + 0.5; y < room.max.y - 0.4; y += 1.3) {
                const glm::dvec3 p{x, y, room.min.z + 0.8};
                const double coarse = daylightFactor(room, p), fine = daylightFactor(room, p, 0.01);
                ASSERT_GT(fine, 0.0) << room.name;
                worst = std::max(worst, std::abs(coarse - fine) / fine);
            }
        }
    }
    EXPECT_LT(worst, 0.005);
    std::printf("daylit house: worst relative error of 0.1 m cells on the work planes: %.4f\n", worst);
}

TEST(DaylitHouse, TheVolumeCoversTheRoomsAndTheSceneLoads) {
    test::TempDir dir;
    const SceneData data = importers::loadSceneFile(write(dir.path() / "daylit-house"));
    ASSERT_EQ(data.volumes.size(), 2u);
    const Volume& v = *data.volumes[0];
    EXPECT_EQ(v.unit(), "%");
    std::size_t finite = 0, missing = 0;
    double highest = 0.0;
    for (std::uint64_t z = 0; z < v.dims()[2]; ++z) {
        const double height = v.origin().z + static_cast<double>(z) * v.spacing().z;
        const bool inRoom = (height >= 0.1 - 1e-9 && height <= 2.5 + 1e-9) || (height >= kUpperFloor + 0.1 - 1e-9 && height <= kUpperFloor + 2.5 + 1e-9);
        for (std::uint64_t y = 0; y < v.dims()[1]; ++y) {
            for (std::uint64_t x = 0; x < v.dims()[0]; ++x) {
                const double value = v.valueAt(x, y, z);
                const double px = v.origin().x + static_cast<double>(x) * v.spacing().x;
                const bool inWall = std::abs(px - 0.5 * kLength) < 0.075;
                if (inRoom && !inWall) {
                    ASSERT_TRUE(std::isfinite(value)) << x << " " << y << " " << z;
                    ASSERT_GE(value, 0.0);
                    highest = std::max(highest, value);
                    ++finite;
                } else {
                    ASSERT_TRUE(std::isnan(value)) << "slab or wall at " << x << " " << y << " " << z;
                    ++missing;
                }
            }
        }
    }
    EXPECT_GT(finite, 30000u);
    EXPECT_GT(missing, 0u);
    EXPECT_GT(highest, 10.0) << "right behind the glazing";
    // The model, read back through IFC++ from the IFC4 file: classes, storeys, see-through
    // glazing, the rooms hidden with their long names; the scene cuts the model, not the layers.
    ASSERT_NE(data.mesh, nullptr);
    std::map<std::string, std::size_t> classes;
    std::set<std::string> ids;
    for (const MeshPart& p : data.mesh->parts) {
        ++classes[p.type];
        ids.insert(p.id);
        EXPECT_FALSE(p.storey.empty()) << p.name;
        if (p.type == "IfcWindow") {
            EXPECT_TRUE(Mesh::isTranslucent(p.colour.a)) << p.name;
        }
        if (p.type == "IfcSlab") {
            EXPECT_EQ(p.predefinedType, p.name == "Slab-Attic" ? "ROOF" : "FLOOR") << p.name;
        }
        if (p.type == "IfcSpace") {
            EXPECT_FALSE(p.visible) << p.name;
            EXPECT_EQ(p.storey, p.name.rfind("0.", 0) == 0 ? "Ground floor" : "Upper floor") << p.name;
            EXPECT_FALSE(p.longName.empty());
        }
    }
    EXPECT_EQ(classes, (std::map<std::string, std::size_t>{{"IfcRoof", 1}, {"IfcSlab", 3}, {"IfcSpace", 4}, {"IfcWall", 12}, {"IfcWindow", 10}}));
    EXPECT_EQ(ids.size(), data.mesh->parts.size()) << "GlobalIds are unique";
    for (const std::string& id : ids) EXPECT_EQ(id.size(), 22u) << id;
    ASSERT_EQ(data.scene.clipping.planes.size(), 1u);
    EXPECT_TRUE(data.scene.clipping.planes[0].clipsModel);
    EXPECT_TRUE(data.scene.clipping.planes[0].layers.empty());
}

TEST(DaylitHouse, TheIfcFileIsTheSameBytesEveryRun) {
    test::TempDir dir;
    std::vector<std::size_t> storey;
    const Mesh model = buildIfcModel(storey);
    ASSERT_EQ(storey.size(), model.parts.size());
    const auto read = [](const std::filesystem::path& f) {
        std::ifstream in(f, std::ios::binary);
        std::ostringstream s;
        s << in.rdbuf();
        return s.str();
    };
    std::filesystem::create_directories(dir / "a");
    std::filesystem::create_directories(dir / "b");
    samples::writeIfc4(model, {{"Ground floor", 0.0}, {"Upper floor", kUpperFloor}}, storey, dir / "a" / "house.ifc", "Daylit house");
    samples::writeIfc4(model, {{"Ground floor", 0.0}, {"Upper floor", kUpperFloor}}, storey, dir / "b" / "house.ifc", "Daylit house");
    const std::string a = read(dir / "a" / "house.ifc");
    EXPECT_EQ(a, read(dir / "b" / "house.ifc"));
    EXPECT_NE(a.find("IFCCARTESIANPOINT((-0.3,-0.3,-0.3))"), std::string::npos) << "float coordinates in their shortest form";
    EXPECT_EQ(a.rfind("ISO-10303-21;\n", 0), 0u);
    EXPECT_NE(a.find("FILE_SCHEMA(('IFC4'));"), std::string::npos);
    std::vector<std::size_t> wrong(storey.size() - 1, 0);
    EXPECT_THROW(samples::writeIfc4(model, {{"Ground floor", 0.0}}, wrong, dir / "c.ifc", "x"), Error);
    Mesh garbled = model;
    garbled.parts[0].predefinedType = "FLOOR.,#1=X(";  // would break the STEP file
    EXPECT_THROW(samples::writeIfc4(garbled, {{"Ground floor", 0.0}, {"Upper floor", kUpperFloor}}, storey, dir / "d.ifc", "x"), Error);
    EXPECT_FALSE(std::filesystem::exists(dir / "d.ifc"));
    EXPECT_FALSE(std::filesystem::exists(dir / "c.ifc"));
}
