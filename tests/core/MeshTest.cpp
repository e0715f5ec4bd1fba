#include <gtest/gtest.h>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/MeshBuilder.hpp"
#include "bauvox/core/Scene.hpp"

using namespace bauvox;

TEST(Mesh, BuilderMakesNamedPartsWithOutwardNormals) {
    MeshBuilder b;
    b.beginPart("box", {1, 0, 0, 1}, "IfcSlab");
    b.addBox({0, 0, 0}, {2, 3, 4});
    b.beginPart("ball", {0, 1, 0, 1});
    b.addSphere({10, 0, 0}, 1.0f, 16, 8);
    const Mesh m = b.build();
    ASSERT_EQ(m.parts.size(), 2u);
    EXPECT_EQ(m.parts[0].indexCount, 36u);
    EXPECT_EQ(m.parts[0].type, "IfcSlab");
    EXPECT_EQ(m.parts[1].firstIndex, 36u);
    const Box3 bounds = m.bounds();
    EXPECT_NEAR(bounds.min.x, 0.0, 1e-6);
    EXPECT_NEAR(bounds.max.x, 11.0, 1e-6);
    EXPECT_NEAR(bounds.max.z, 4.0, 1e-6);
    // Each box face's normal points away from the box centre; the triangle winding agrees.
    for (std::uint32_t i = 0; i < 36; i += 3) {
        const glm::vec3 a = m.positions[m.indices[i]], b2 = m.positions[m.indices[i + 1]], c = m.positions[m.indices[i + 2]];
        const glm::vec3 centroid = (a + b2 + c) / 3.0f;
        const glm::vec3 n = m.normals[m.indices[i]];
        EXPECT_GT(glm::dot(n, centroid - glm::vec3(1, 1.5, 2)), 0.0f);
        EXPECT_GT(glm::dot(glm::cross(b2 - a, c - a), n), 0.0f);
    }
    EXPECT_EQ(m.colours[m.indices[40]], glm::vec4(0, 1, 0, 1));
}

TEST(Mesh, HiddenPartsLeaveTheBounds) {
    MeshBuilder b;
    b.beginPart("near", {1, 1, 1, 1});
    b.addBox({0, 0, 0}, {1, 1, 1});
    b.beginPart("far", {1, 1, 1, 1});
    b.addBox({100, 0, 0}, {101, 1, 1});
    Mesh m = b.build();
    m.parts[1].visible = false;
    EXPECT_NEAR(m.bounds().max.x, 1.0, 1e-6);
    EXPECT_NEAR(m.allBounds().max.x, 101.0, 1e-6);
}

TEST(Mesh, PartBoundsCoverOnlyThatPart) {
    MeshBuilder b;
    b.beginPart("near", {1, 1, 1, 1});
    b.addBox({0, 0, 0}, {1, 1, 1});
    b.beginPart("far", {1, 1, 1, 1});
    b.addBox({100, 2, 3}, {101, 4, 6});
    Mesh m = b.build();
    m.parts[1].visible = false;  // hidden parts have bounds too: a hidden room is framed and clipped to
    const Box3 far = m.partBounds(1);
    EXPECT_NEAR(far.min.x, 100.0, 1e-6);
    EXPECT_NEAR(far.min.y, 2.0, 1e-6);
    EXPECT_NEAR(far.max.z, 6.0, 1e-6);
    EXPECT_NEAR(m.partBounds(0).max.x, 1.0, 1e-6);
    EXPECT_TRUE(m.partBounds(2).empty()) << "no such part";
    m.parts[0].indexCount = 0;
    EXPECT_TRUE(m.partBounds(0).empty()) << "a part without triangles";
    // A corrupt range (firstIndex + indexCount past 2^32) stops at the index array's end.
    m.parts[1].indexCount = 0xFFFFFFFFu;
    EXPECT_NEAR(m.partBounds(1).max.x, 101.0, 1e-6);
}

TEST(Mesh, ValidateCatchesInconsistentData) {
    MeshBuilder b;
    b.beginPart("p", {1, 1, 1, 1});
    b.addBox({0, 0, 0}, {1, 1, 1});
    Mesh m = b.build();
    Mesh bad = m;
    bad.indices[5] = 1000;
    EXPECT_THROW(bad.validate(), Error);
    bad = m;
    bad.normals.pop_back();
    EXPECT_THROW(bad.validate(), Error);
    bad = m;
    bad.parts[0].indexCount -= 3;
    EXPECT_THROW(bad.validate(), Error);
}

TEST(Mesh, StoreysAreListedOnceInOrder) {
    Mesh m;
    for (const char* storey : {"EG", "OG", "EG", ""}) {
        MeshPart p;
        p.storey = storey;
        m.parts.push_back(p);
    }
    EXPECT_EQ(m.storeys(), (std::vector<std::string>{"EG", "OG"}));
}

TEST(Mesh, HiddenPartPatternsMatchIdNameOrType) {
    MeshPart p;
    p.id = "3rPX_Juz59peXXY6wDJl18";
    p.name = "Wand-Ext-ERDG-1";
    p.type = "IfcWallStandardCase";
    EXPECT_TRUE(partMatches(p, "3rPX_Juz59peXXY6wDJl18"));
    EXPECT_TRUE(partMatches(p, "Wand-Ext-ERDG-1"));
    EXPECT_TRUE(partMatches(p, "IfcWallStandardCase"));
    EXPECT_FALSE(partMatches(p, "IfcWall"));
}

TEST(Mesh, HiddenPartPatternsMatchAWholeStorey) {
    MeshPart p;
    p.name = "Wand-Ext-ERDG-1";
    p.id = "3rPX_Juz59peXXY6wDJl18";
    EXPECT_FALSE(partMatches(p, "0. Erdgeschoss"));
    p.storey = "0. Erdgeschoss";
    EXPECT_TRUE(partMatches(p, "0. Erdgeschoss"));
    EXPECT_FALSE(partMatches(p, "1. Dachgeschoss"));
}

TEST(Mesh, APartMatchesAPatternListWhenAnyPatternMatchesIt) {
    MeshPart p;
    p.name = "Fenster-1";
    p.type = "IfcWindow";
    p.storey = "0. Erdgeschoss";
    EXPECT_FALSE(partMatchesAny(p, {}));
    EXPECT_FALSE(partMatchesAny(p, {"IfcWall", "1. Dachgeschoss"}));
    EXPECT_TRUE(partMatchesAny(p, {"IfcWall", "IfcWindow"}));
    EXPECT_TRUE(partMatchesAny(p, {"0. Erdgeschoss", "IfcWall"}));
}

TEST(Mesh, RoomsAreFoundByNumberNameOrGlobalIdAndMistakesListTheRooms) {
    MeshBuilder b;
    std::vector<std::string> longNames;
    const auto room = [&](const char* number, const char* longName, float x) {
        b.beginPart(number, {1, 1, 1, 1}, "IfcSpace");
        b.addBox({x, 0.0f, 0.0f}, {x + 3.0f, 4.0f, 2.5f});
        longNames.push_back(longName);
    };
    room("0.01", "Living", 0.0f);
    room("0.02", "Kitchen", 3.0f);
    room("1.01", "Kitchen", 6.0f);  // two kitchens
    b.beginPart("Wall", {1, 1, 1, 1}, "IfcWall");
    b.addBox({0, 0, 0}, {1, 1, 1});
    Mesh m = b.build();
    for (std::size_t i = 0; i < 3; ++i) m.parts[i].longName = longNames[i];
    m.parts[0].id = "2O2Fr$t4X7Zf8NOew3FLOH";
    EXPECT_TRUE(m.parts[0].isRoom());
    EXPECT_FALSE(m.parts[3].isRoom());
    EXPECT_EQ(m.findRoom("0.02"), 1u);
    EXPECT_EQ(m.findRoom("Living"), 0u);
    EXPECT_EQ(m.findRoom("living"), 0u) << "case is ignored when nothing matches exactly";
    EXPECT_EQ(m.findRoom("2O2Fr$t4X7Zf8NOew3FLOH"), 0u);
    EXPECT_EQ(m.partBounds(m.findRoom("1.01")).min.x, 6.0);
    try {
        m.findRoom("Kitchen");
        ADD_FAILURE() << "two rooms are named Kitchen";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("several rooms are named \"Kitchen\""), std::string::npos) << e.what();
    }
    try {
        m.findRoom("Wall");
        ADD_FAILURE() << "a wall is not a room";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("its rooms: \"0.01 Living\", \"0.02 Kitchen\", \"1.01 Kitchen\""), std::string::npos) << e.what();
    }
    Mesh noRooms = m;
    for (MeshPart& p : noRooms.parts) p.type = "IfcWall";
    EXPECT_THROW(noRooms.findRoom("0.01"), Error);
}
