#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/MeshImporter.hpp"

using namespace bauvox;
using namespace bauvox::importers;

namespace {

/// Two named unit cubes in an OBJ with materials: "red" at the origin, "blue" lifted 2 m in z.
void writeTwoCubes(const std::filesystem::path& obj) {
    std::ofstream mtl(obj.parent_path() / "cubes.mtl");
    mtl << "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\nd 1\n";
    std::ofstream out(obj);
    out << "mtllib cubes.mtl\n";
    for (int c = 0; c < 2; ++c) {
        const float z0 = c * 2.0f;
        for (int i = 0; i < 8; ++i) out << "v " << (i & 1) << ' ' << ((i >> 1) & 1) << ' ' << z0 + ((i >> 2) & 1) << "\n";
    }
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {1, 3, 7, 5}, {0, 4, 6, 2}};
    for (int c = 0; c < 2; ++c) {
        out << "o " << (c == 0 ? "RedCube" : "BlueCube") << "\nusemtl " << (c == 0 ? "red" : "blue") << "\n";
        for (const auto& f : faces) {
            out << 'f';
            for (int k : f) out << ' ' << (c * 8 + k + 1);
            out << "\n";
        }
    }
}

const MeshPart* findPart(const Mesh& m, const std::string& name) {
    for (const MeshPart& p : m.parts) {
        if (p.name == name) return &p;
    }
    return nullptr;
}

}  // namespace

TEST(MeshImporter, ObjKeepsObjectsMaterialsAndZUp) {
    test::TempDir dir;
    writeTwoCubes(dir / "cubes.obj");
    const Mesh m = loadMesh(dir / "cubes.obj");
    ASSERT_EQ(m.parts.size(), 2u);
    const MeshPart* red = findPart(m, "RedCube");
    const MeshPart* blue = findPart(m, "BlueCube");
    ASSERT_TRUE(red && blue);
    EXPECT_EQ(red->indexCount, 36u);
    EXPECT_NEAR(red->colour.r, 1.0f, 1e-6f);
    EXPECT_NEAR(blue->colour.b, 1.0f, 1e-6f);
    EXPECT_TRUE(red->type.empty());
    const Box3 b = m.bounds();
    EXPECT_NEAR(b.min.z, 0.0, 1e-6);
    EXPECT_NEAR(b.max.z, 3.0, 1e-6);
    EXPECT_NEAR(b.max.x, 1.0, 1e-6);
    // Normals were generated and are unit length.
    for (const glm::vec3& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-4f);
}

TEST(MeshImporter, YUpOptionRotatesIntoZUp) {
    test::TempDir dir;
    writeTwoCubes(dir / "cubes.obj");
    const Mesh m = loadMesh(dir / "cubes.obj", {.upAxis = UpAxis::Y, .progress = {}});
    const Box3 b = m.bounds();
    // File z (0..3) becomes -y; file y (0..1) becomes z.
    EXPECT_NEAR(b.min.y, -3.0, 1e-6);
    EXPECT_NEAR(b.max.y, 0.0, 1e-6);
    EXPECT_NEAR(b.max.z, 1.0, 1e-6);
}

TEST(MeshImporter, IfcNodeNamesSplitIntoClassNameAndGlobalId) {
    const auto n = parseIfcNodeName("IfcWallStandardCase_Wand-Ext-ERDG-1_3rPX_Juz59peXXY6wDJl18");
    ASSERT_TRUE(n);
    EXPECT_EQ(n->type, "IfcWallStandardCase");
    EXPECT_EQ(n->name, "Wand-Ext-ERDG-1");
    EXPECT_EQ(n->globalId, "3rPX_Juz59peXXY6wDJl18");
    const auto underscores = parseIfcNodeName("IfcBuilding_AC14-FZK-Haus_3IWQtyIG4FKbGBJC6fCb_2");
    ASSERT_TRUE(underscores);
    EXPECT_EQ(underscores->name, "AC14-FZK-Haus");
    EXPECT_FALSE(parseIfcNodeName("IfcMappedItem"));
    EXPECT_FALSE(parseIfcNodeName("$RelAggregates"));
    EXPECT_FALSE(parseIfcNodeName("RedCube"));
}

TEST(MeshImporter, FzkHausLoadsWithPartsStoreysAndZUp) {
    const Mesh m = loadMesh(test::sharedData("ifc/AC14-FZK-Haus.ifc"));
    EXPECT_GE(m.parts.size(), 80u);
    EXPECT_GE(m.triangleCount(), 20000u);
    // The storey names as the file spells them (Assimp dropped their spaces).
    EXPECT_EQ(m.storeys(), (std::vector<std::string>{"0. Erdgeschoss", "1. Dachgeschoss"}));
    const MeshPart* wall = findPart(m, "Wand-Ext-ERDG-1");
    ASSERT_NE(wall, nullptr);
    EXPECT_EQ(wall->type, "IfcWallStandardCase");
    EXPECT_EQ(wall->storey, "0. Erdgeschoss");
    EXPECT_EQ(wall->id, "3rPX_Juz59peXXY6wDJl18");
    std::set<std::string> types;
    for (const MeshPart& p : m.parts) types.insert(p.type);
    for (const char* t : {"IfcWallStandardCase", "IfcWindow", "IfcDoor", "IfcSlab", "IfcBeam", "IfcStair"}) {
        EXPECT_TRUE(types.count(t)) << t;
    }
    // Z is up: the house (with its site) spans about 18 m by 16 m and is about 6 m high to the ridge.
    const Box3 house = m.bounds();
    ASSERT_FALSE(house.empty());
    const glm::dvec3 size = house.size();
    EXPECT_GT(size.x, 8.0);
    EXPECT_GT(size.y, 8.0);
    EXPECT_GT(size.z, 5.0);
    EXPECT_LT(size.z, 10.0);
    EXPECT_LT(size.z, size.x + size.y);
    const Box3 wallBox = [&] {
        Box3 b;
        for (std::uint32_t i = wall->firstIndex; i < wall->firstIndex + wall->indexCount; ++i) b.extend(glm::dvec3(m.positions[m.indices[i]]));
        return b;
    }();
    // A ground-floor wall is taller than it is thick and stands in the lower part of the house.
    EXPECT_NEAR(wallBox.size().z, 2.7, 0.6);
    EXPECT_LT(wallBox.max.z, house.min.z + 0.6 * size.z);
}

TEST(MeshImporter, DuplexLoadsWithPartNames) {
    const Mesh m = loadMesh(test::sharedData("ifc/duplex.ifc"));
    EXPECT_GE(m.parts.size(), 100u);
    EXPECT_GE(m.triangleCount(), 10000u);
    std::set<std::string> types;
    for (const MeshPart& p : m.parts) {
        EXPECT_FALSE(p.name.empty() && p.type.empty());
        types.insert(p.type);
    }
    EXPECT_TRUE(types.count("IfcWallStandardCase"));
    EXPECT_TRUE(types.count("IfcSlab"));
    EXPECT_GE(m.storeys().size(), 2u);
    const Box3 b = m.bounds();
    ASSERT_FALSE(b.empty());
    // Two storeys of a duplex: a few metres high, wider than high.
    EXPECT_GT(b.size().z, 4.0);
    EXPECT_LT(b.size().z, 15.0);
    EXPECT_GT(b.size().x + b.size().y, 2.0 * b.size().z);
    // Glazing is kept, flagged as see-through by its opacity.
    bool seeThrough = false;
    for (const glm::vec4& c : m.colours) seeThrough = seeThrough || Mesh::isTranslucent(c.a);
    EXPECT_TRUE(seeThrough);
}

TEST(MeshImporter, BadFilesGiveFileErrors) {
    test::TempDir dir;
    EXPECT_THROW(loadMesh(dir / "missing.obj"), FileError);
    std::ofstream(dir / "garbage.ifc") << "ISO-10303-21;\nthis is not IFC at all\n";
    try {
        loadMesh(dir / "garbage.ifc");
        FAIL();
    } catch (const FileError& e) {
        EXPECT_EQ(e.file(), dir / "garbage.ifc");
        EXPECT_NE(std::string(e.what()).find("no FILE_SCHEMA"), std::string::npos) << e.what();
    }
    std::ofstream(dir / "empty.obj") << "# nothing here\n";
    EXPECT_THROW(loadMesh(dir / "empty.obj"), FileError);
}
