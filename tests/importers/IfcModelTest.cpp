#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/IfcModel.hpp"
#include "bauvox/importers/MeshImporter.hpp"

using namespace bauvox;
using namespace bauvox::importers;

namespace {

Box3 partBounds(const Mesh& m, const MeshPart& p) {
    Box3 b;
    for (std::uint32_t i = p.firstIndex; i < p.firstIndex + p.indexCount; ++i) b.extend(glm::dvec3(m.positions[m.indices[i]]));
    return b;
}

/// Box around the drawn (visible) parts: the building as the viewer shows it.
Box3 drawnBounds(const Mesh& m) { return m.bounds(); }

std::map<std::string, int> classCounts(const Mesh& m) {
    std::map<std::string, int> counts;
    for (const MeshPart& p : m.parts) ++counts[p.type];
    return counts;
}

const MeshPart* findPart(const Mesh& m, const std::string& name) {
    for (const MeshPart& p : m.parts) {
        if (p.name == name) return &p;
    }
    return nullptr;
}

/// Distance along the ray to the nearest triangle of @p part, or infinity (Moeller-Trumbore).
double rayHit(const Mesh& m, const MeshPart& part, const glm::dvec3& origin, const glm::dvec3& dir) {
    double best = std::numeric_limits<double>::infinity();
    for (std::uint32_t i = part.firstIndex; i + 2 < part.firstIndex + part.indexCount; i += 3) {
        const glm::dvec3 a(m.positions[m.indices[i]]), b(m.positions[m.indices[i + 1]]), c(m.positions[m.indices[i + 2]]);
        const glm::dvec3 e1 = b - a, e2 = c - a, p = glm::cross(dir, e2);
        const double det = glm::dot(e1, p);
        if (std::abs(det) < 1e-12) continue;
        const glm::dvec3 s = origin - a;
        const double u = glm::dot(s, p) / det;
        const glm::dvec3 q = glm::cross(s, e1);
        const double v = glm::dot(dir, q) / det;
        const double t = glm::dot(e2, q) / det;
        if (u >= 0 && v >= 0 && u + v <= 1 && t > 0) best = std::min(best, t);
    }
    return best;
}

void expectFileError(const std::filesystem::path& file, const std::string& fragment) {
    try {
        loadIfcModel(file);
        ADD_FAILURE() << file << " loaded; expected an error containing \"" << fragment << "\"";
    } catch (const FileError& e) {
        EXPECT_EQ(e.file(), file);
        EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
        EXPECT_NE(e.reason().find(fragment), std::string::npos) << e.what();
    }
}

}  // namespace

TEST(IfcModel, Ifc4HouseReadsWithMillimetresConvertedToMetres) {
    const IfcModel model = loadIfcModel(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc"));
    EXPECT_EQ(model.schema, "IFC4");
    EXPECT_EQ(model.lengthUnit, "MILLIMETRE");
    EXPECT_DOUBLE_EQ(model.metresPerUnit, 0.001);
    const auto classes = classCounts(model.mesh);
    for (const char* t : {"IfcWallStandardCase", "IfcDoor", "IfcSlab", "IfcPlate", "IfcStairFlight"}) EXPECT_TRUE(classes.count(t)) << t;
    EXPECT_FALSE(classes.count("IfcOpeningElement"));
    // A one-storey house with a pitched roof: metres, not millimetres.
    const Box3 b = drawnBounds(model.mesh);
    ASSERT_FALSE(b.empty());
    EXPECT_GT(b.size().z, 3.0);
    EXPECT_LT(b.size().z, 15.0);
    EXPECT_LT(b.size().x, 40.0);
    EXPECT_EQ(model.failedProducts, 0u);
    for (const MeshPart& p : model.mesh.parts) {
        EXPECT_FALSE(p.id.empty());
        EXPECT_EQ(p.id.size(), 22u) << p.id;  // IFC GlobalIds are 22 characters
    }
}

TEST(IfcModel, Ifc4BlenderBimHouseReadsRoofsAndWindows) {
    const IfcModel model = loadIfcModel(test::sharedData("ifc/ISSUE_171_IfcSurfaceCurveSweptAreaSolid.ifc"));
    EXPECT_EQ(model.schema, "IFC4");
    const auto classes = classCounts(model.mesh);
    EXPECT_GE(classes.count("IfcWindow") ? classes.at("IfcWindow") : 0, 10);
    EXPECT_TRUE(classes.count("IfcWall") || classes.count("IfcWallStandardCase"));
    EXPECT_GE(model.mesh.triangleCount(), 3000u);
    EXPECT_FALSE(model.storeys.empty());
}

// IfcOpeningElement is never a part, and the wall around a window has a hole where the window is.
TEST(IfcModel, OpeningsAreCutOutOfWalls) {
    const IfcModel model = loadIfcModel(test::sharedData("ifc/AC14-FZK-Haus.ifc"));
    const Mesh& m = model.mesh;
    EXPECT_FALSE(classCounts(m).count("IfcOpeningElement"));
    int windowsChecked = 0;
    for (const MeshPart& window : m.parts) {
        if (window.type != "IfcWindow") continue;
        const Box3 wb = partBounds(m, window);
        const glm::dvec3 centre = (wb.min + wb.max) * 0.5;
        for (const MeshPart& wall : m.parts) {
            if (wall.type != "IfcWallStandardCase") continue;
            const Box3 b = partBounds(m, wall);
            const glm::dvec3 size = b.size();
            const int thin = size.x < size.y ? 0 : 1;  // FZK's walls run along x or y
            glm::dvec3 inside = centre;
            inside[thin] = b.min[thin] - 1.0;
            const bool windowInWallPlane = centre[1 - thin] > b.min[1 - thin] && centre[1 - thin] < b.max[1 - thin] &&
                                           centre.z > b.min.z && centre.z < b.max.z &&
                                           centre[thin] >= b.min[thin] - 0.05 && centre[thin] <= b.max[thin] + 0.05;
            if (!windowInWallPlane) continue;
            glm::dvec3 dir(0.0);
            dir[thin] = 1.0;
            // Through the window's centre the wall is open; 30 cm beside the window it is not.
            EXPECT_TRUE(std::isinf(rayHit(m, wall, inside, dir))) << wall.name << " is closed at window " << window.name;
            glm::dvec3 beside = inside;
            beside.z = wb.max.z + 0.3;
            if (beside.z < b.max.z - 0.05) {
                EXPECT_FALSE(std::isinf(rayHit(m, wall, beside, dir))) << wall.name << " above window " << window.name;
            }
            ++windowsChecked;
        }
    }
    EXPECT_GE(windowsChecked, 5);
}

// Both readers place the IFC2x3 models the same way: same bounds, same storeys.
TEST(IfcModel, Ifc2x3BoundsAgreeWithAssimp) {
    for (const char* name : {"ifc/AC14-FZK-Haus.ifc", "ifc/duplex.ifc"}) {
        const auto file = test::sharedData(name);
        const IfcModel model = loadIfcModel(file);
        EXPECT_EQ(model.schema, "IFC2X3");
        const Mesh assimp = loadMeshThroughAssimp(file);
        Box3 ours;
        for (const MeshPart& p : model.mesh.parts) {
            if (p.type != "IfcSpace") ours.extend(partBounds(model.mesh, p));
        }
        Box3 theirs;
        for (const MeshPart& p : assimp.parts) {
            if (p.type != "IfcSpace") theirs.extend(partBounds(assimp, p));
        }
        for (int a = 0; a < 3; ++a) {
            EXPECT_NEAR(ours.min[a], theirs.min[a], 0.001) << name << " axis " << a;
            EXPECT_NEAR(ours.max[a], theirs.max[a], 0.001) << name << " axis " << a;
        }
        // Assimp drops the spaces from node names ("0. Erdgeschoss" becomes "0.Erdgeschoss").
        std::set<std::string> ourStoreys, theirStoreys;
        for (std::string s : model.mesh.storeys()) {
            s.erase(std::remove(s.begin(), s.end(), ' '), s.end());
            ourStoreys.insert(s);
        }
        for (const auto& s : assimp.storeys()) theirStoreys.insert(s);
        EXPECT_EQ(ourStoreys, theirStoreys) << name;
    }
}

TEST(IfcModel, FzkHausStoreysByElevationWithWallsInThem) {
    const IfcModel model = loadIfcModel(test::sharedData("ifc/AC14-FZK-Haus.ifc"));
    ASSERT_EQ(model.storeys.size(), 2u);
    EXPECT_EQ(model.storeys[0].name, "0. Erdgeschoss");
    EXPECT_EQ(model.storeys[1].name, "1. Dachgeschoss");
    EXPECT_LT(model.storeys[0].elevation, model.storeys[1].elevation);
    const MeshPart* wall = findPart(model.mesh, "Wand-Ext-ERDG-1");
    ASSERT_NE(wall, nullptr);
    EXPECT_EQ(wall->type, "IfcWallStandardCase");
    EXPECT_EQ(wall->storey, "0. Erdgeschoss");
    EXPECT_EQ(wall->id, "3rPX_Juz59peXXY6wDJl18");
    EXPECT_EQ(model.mesh.storeys(), (std::vector<std::string>{"0. Erdgeschoss", "1. Dachgeschoss"}));
}

// Every part knows the spatial structure above it: project > site > building > storey.
TEST(IfcModel, PartsKnowTheirBuildingSiteAndProject) {
    const IfcModel house = loadIfcModel(test::sharedData("ifc/AC14-FZK-Haus.ifc"));
    for (const MeshPart& p : house.mesh.parts) {
        EXPECT_EQ(p.project, "Projekt") << p.name;
        EXPECT_EQ(p.site, "Gel\u00e4nde") << p.name;  // 'Gel\S\dnde' in the file: ISO 8859-1 ä
        // The site's own terrain sits above the building, not in it.
        EXPECT_EQ(p.building, p.type == "IfcSite" ? "" : "AC14-FZK-Haus") << p.name << " " << p.type;
    }
    // Office_A's building has neither Name nor LongName: it is still a level, by its kind.
    const IfcModel office = loadIfcModel(test::sharedData("ifc/Office_A_20110811.ifc"));
    std::set<std::string> buildings, sites, projects;
    for (const MeshPart& p : office.mesh.parts) {
        if (p.storey.empty()) continue;
        buildings.insert(p.building);
        sites.insert(p.site);
        projects.insert(p.project);
    }
    EXPECT_EQ(buildings, std::set<std::string>{"Building"});
    EXPECT_EQ(sites, std::set<std::string>{"Default"});
    EXPECT_EQ(projects, std::set<std::string>{"Project Number"});
}

// Colours come from the IFC surface styles; glazing keeps its transparency.
TEST(IfcModel, StyleColoursAndGlazingTransparency) {
    const IfcModel model = loadIfcModel(test::sharedData("ifc/duplex.ifc"));
    std::set<std::tuple<int, int, int>> colours;
    bool glazing = false;
    for (const MeshPart& p : model.mesh.parts) {
        for (std::uint32_t i = p.firstIndex; i < p.firstIndex + p.indexCount; ++i) {
            const glm::vec4 c = model.mesh.colours[model.mesh.indices[i]];
            colours.emplace(int(c.r * 255), int(c.g * 255), int(c.b * 255));
            if (p.type == "IfcWindow" && Mesh::isTranslucent(c.a)) glazing = true;
        }
    }
    EXPECT_GE(colours.size(), 5u);
    EXPECT_TRUE(glazing);
}

TEST(IfcModel, SpacesAreKeptHiddenInTheirStoreys) {
    const IfcModel model = loadIfcModel(test::sharedData("ifc/Office_A_20110811.ifc"));
    int spaces = 0;
    for (const MeshPart& p : model.mesh.parts) {
        if (p.type != "IfcSpace") {
            continue;
        }
        ++spaces;
        EXPECT_FALSE(p.visible) << p.name;
        EXPECT_FALSE(p.storey.empty()) << p.name;
        EXPECT_GT(partBounds(model.mesh, p).size().z, 1.0) << p.name;
    }
    EXPECT_EQ(spaces, 99);
    ASSERT_EQ(model.storeys.size(), 3u);  // Level 1, Level 2 and the roof
    EXPECT_EQ(model.storeys[2].name, "Roof");
}

TEST(IfcModel, LoadMeshReadsIfcThroughIfcPlusPlus) {
    // Assimp 5.2 refuses IFC4; loadMesh does not.
    const Mesh m = loadMesh(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc"));
    EXPECT_GT(m.parts.size(), 10u);
    EXPECT_TRUE(isMeshFile("house.IFC"));
}

TEST(IfcModel, GeometryIfcPlusPlusCannotConvertIsReported) {
    // The slab's outline is an IfcIndexedPolyCurve, which this IFC++ does not convert: it is the
    // model's only product, so nothing is left to draw.
    expectFileError(test::sharedData("ifc/slab-openings.ifc"), "1 products with geometry IFC++ could not convert");
}

TEST(IfcModel, BadFilesGiveFileErrorsNamingTheFile) {
    test::TempDir dir;
    const std::string house = test::readFile(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc"));
    ASSERT_GT(house.size(), 10000u);
    expectFileError(dir / "missing.ifc", "no such file");
    expectFileError(test::writeFile(dir / "empty.ifc", ""), "empty file");
    expectFileError(test::writeFile(dir / "garbage.ifc", "this is not IFC at all\n"), "not an IFC STEP file");
    expectFileError(test::writeFile(dir / "zipped.ifc", std::string("PK\x03\x04", 4) + "rest"), "ifcZIP");
    expectFileError(test::writeFile(dir / "half.ifc", house.substr(0, house.size() / 2)), "truncated");
    std::string ifc4x3 = house;
    ifc4x3.replace(ifc4x3.find("'IFC4'"), 6, "'IFC4X3'");
    expectFileError(test::writeFile(dir / "ifc4x3.ifc", ifc4x3), "schema IFC4X3 is not supported");
    const std::string header = house.substr(0, house.find("DATA;"));
    expectFileError(test::writeFile(dir / "nodata.ifc", header + "END-ISO-10303-21;\n"), "no DATA section");
    expectFileError(test::writeFile(dir / "unknown.ifc", header + "DATA;\n#1=IFCNOSUCHTHING('x');\nENDSEC;\nEND-ISO-10303-21;\n"),
                    "cannot read model");
    expectFileError(test::writeFile(dir / "noproject.ifc", header + "DATA;\n#1=IFCCARTESIANPOINT((0.,0.,0.));\nENDSEC;\nEND-ISO-10303-21;\n"),
                    "no IfcProject");
}

// IFC++ dereferences an opening's ObjectPlacement unchecked (found by fuzzing: a placement
// reference of the wrong type); such an opening is left uncut and reported instead.
TEST(IfcModel, OpeningWithoutPlacementIsReportedNotCut) {
    test::TempDir dir;
    std::string house = test::readFile(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc"));
    const std::string opening = "#119=IFCOPENINGELEMENT('2SFAmcP6j7ngFXHkheLGEs',#5,$,$,$,#118,";
    const std::size_t at = house.find(opening);
    ASSERT_NE(at, std::string::npos);
    // ObjectPlacement #118 -> $ (spliced, not replace(): GCC 12 warns falsely on that, -Wrestrict)
    house = house.substr(0, at + opening.size() - 5) + "$" + house.substr(at + opening.size() - 1);
    const IfcModel model = loadIfcModel(test::writeFile(dir / "opening-without-placement.ifc", house));
    EXPECT_GT(model.mesh.parts.size(), 10u);
    const bool reported = std::any_of(model.messages.begin(), model.messages.end(), [](const std::string& m) {
        return m.find("#119: opening without an ObjectPlacement: not cut") != std::string::npos;
    });
    EXPECT_TRUE(reported);
}

// IFC++ also reads a polyline's first point unchecked (found by fuzzing): a point reference of the
// wrong type (here the axis representation #287) is dropped and reported.
TEST(IfcModel, PolylinePointOfTheWrongTypeIsDropped) {
    test::TempDir dir;
    std::string house = test::readFile(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc"));
    const std::string polyline = "#290=IFCPOLYLINE((#288,#289));";
    const std::size_t at = house.find(polyline);
    ASSERT_NE(at, std::string::npos);
    house = house.substr(0, at) + "#290=IFCPOLYLINE((#287,#289));" + house.substr(at + polyline.size());
    const IfcModel model = loadIfcModel(test::writeFile(dir / "polyline-wrong-point.ifc", house));
    EXPECT_GT(model.mesh.parts.size(), 10u);
    const bool reported = std::any_of(model.messages.begin(), model.messages.end(), [](const std::string& m) {
        return m.find("#290: polyline point missing") != std::string::npos;
    });
    EXPECT_TRUE(reported);
}

// And an opening's representations unchecked (found by fuzzing): opening #311's shape names itself
// instead of its IfcShapeRepresentation #291.
TEST(IfcModel, OpeningRepresentationOfTheWrongTypeIsDropped) {
    test::TempDir dir;
    std::string house = test::readFile(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc"));
    const std::string shape = "#292=IFCPRODUCTDEFINITIONSHAPE($,$,(#291));";
    const std::size_t at = house.find(shape);
    ASSERT_NE(at, std::string::npos);
    ASSERT_NE(house.find("IFCOPENINGELEMENT('1RBjKX3ZvFfwXeqVcf3G6M',#5,$,$,$,#310,#292,"), std::string::npos);
    house = house.substr(0, at) + "#292=IFCPRODUCTDEFINITIONSHAPE($,$,(#292));" + house.substr(at + shape.size());
    const IfcModel model = loadIfcModel(test::writeFile(dir / "opening-wrong-representation.ifc", house));
    EXPECT_GT(model.mesh.parts.size(), 10u);
    const bool reported = std::any_of(model.messages.begin(), model.messages.end(), [](const std::string& m) {
        return m.find("#292: representation missing") != std::string::npos;
    });
    EXPECT_TRUE(reported);
}

// Cut anywhere inside the DATA section and closed again, or with references broken, a file
// either still gives a model (what survived) or a FileError; IFC++ must never take the process down.
TEST(IfcModel, CutAndCorruptedDataSectionsAreSurvived) {
    test::TempDir dir;
    const std::string house = test::readFile(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc"));
    const std::size_t data = house.find("DATA;") + 5;
    int loaded = 0, refused = 0;
    for (int k = 1; k <= 12; ++k) {
        const std::size_t cut = data + (house.size() - data) * static_cast<std::size_t>(k) / 13;
        const auto file = test::writeFile(dir / ("cut" + std::to_string(k) + ".ifc"),
                                          house.substr(0, cut) + "\nENDSEC;\nEND-ISO-10303-21;\n");
        try {
            const IfcModel m = loadIfcModel(file);
            EXPECT_GT(m.messageCount, 0u) << "cut at " << cut << " went unnoticed";
            ++loaded;
        } catch (const FileError& e) {
            EXPECT_EQ(e.file(), file);
            ++refused;
        }
    }
    EXPECT_EQ(loaded + refused, 12);
    // Every reference to a point redirected to an entity that does not exist.
    std::string broken = house;
    for (std::size_t at = broken.find("IFCPOLYLINE((#", data); at != std::string::npos;
         at = broken.find("IFCPOLYLINE((#", at + 1)) {
        broken.replace(at + 13, 1, "#99999");
    }
    const auto file = test::writeFile(dir / "broken-refs.ifc", broken);
    try {
        const IfcModel m = loadIfcModel(file);
        EXPECT_GT(m.messageCount, 0u);
    } catch (const FileError& e) {
        EXPECT_EQ(e.file(), file);
    }
}

namespace {

const MeshPropertySet* findSet(const std::vector<MeshPropertySet>& sets, const std::string& name) {
    for (const MeshPropertySet& s : sets) {
        if (s.name == name) return &s;
    }
    return nullptr;
}

const MeshProperty* findProperty(const MeshPropertySet& set, const std::string& name) {
    for (const MeshProperty& p : set.properties) {
        if (p.name == name) return &p;
    }
    return nullptr;
}

}  // namespace

// IFC4, millimetres: materials through a layer set usage, the predefined type, and lengths in
// the property sets converted to metres.
TEST(IfcModel, PartsCarryMaterialsAndPredefinedTypes) {
    const IfcModel model = loadIfcModel(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc"));
    const MeshPart* wall = findPart(model.mesh, "South wall");
    ASSERT_NE(wall, nullptr);
    EXPECT_EQ(wall->predefinedType, "STANDARD");
    EXPECT_EQ(wall->materials, (std::vector<std::string>{"Brick"}));
    const MeshPart* roof = findPart(model.mesh, "South roof");
    ASSERT_NE(roof, nullptr);
    EXPECT_EQ(roof->type, "IfcSlab");
    EXPECT_EQ(roof->predefinedType, "ROOF");
}

// IFC2x3 (Revit): property sets with booleans, the type name, and rooms with their long names
// and areas.
TEST(IfcModel, PropertySetsQuantitiesAndRoomsOfARevitOffice) {
    const IfcModel model = loadIfcModel(test::sharedData("ifc/Office_A_20110811.ifc"));
    int walls = 0, external = 0;
    for (const MeshPart& p : model.mesh.parts) {
        if (p.type != "IfcWallStandardCase" && p.type != "IfcWall") continue;
        const MeshPropertySet* common = findSet(p.propertySets, "Pset_WallCommon");
        if (!common) continue;
        const MeshProperty* isExternal = findProperty(*common, "IsExternal");
        ASSERT_NE(isExternal, nullptr) << p.name;
        EXPECT_TRUE(isExternal->value == "true" || isExternal->value == "false") << isExternal->value;
        ++walls;
        external += isExternal->value == "true";
        EXPECT_FALSE(p.objectType.empty()) << p.name;  // Revit's family and type
        EXPECT_FALSE(p.materials.empty()) << p.name;
    }
    EXPECT_GE(walls, 50);
    EXPECT_GT(external, 0);
    EXPECT_LT(external, walls);

    const MeshPart* office = findPart(model.mesh, "203");
    ASSERT_NE(office, nullptr);
    EXPECT_EQ(office->type, "IfcSpace");
    EXPECT_EQ(office->longName, "OPEN OFFICE");
    EXPECT_FALSE(office->visible);
    const MeshPropertySet* areas = findSet(office->quantitySets, "GSA Space Areas");
    ASSERT_NE(areas, nullptr);
    const MeshProperty* area = findProperty(*areas, "GSA BIM Area");
    ASSERT_NE(area, nullptr);
    EXPECT_EQ(area->unit, "m²");
    // The quantity agrees with the room's footprint (its box in plan, which a rectangular-ish room fills).
    const Box3 box = partBounds(model.mesh, *office);
    const double footprint = box.size().x * box.size().y;
    EXPECT_GT(std::stod(area->value), 0.3 * footprint);
    EXPECT_LE(std::stod(area->value), footprint * 1.01);
}

TEST(IfcModel, FzkRoomsHaveLongNamesAndStoreys) {
    const IfcModel model = loadIfcModel(test::sharedData("ifc/AC14-FZK-Haus.ifc"));
    std::set<std::string> rooms;
    for (const MeshPart& p : model.mesh.parts) {
        if (p.type != "IfcSpace") continue;
        rooms.insert(p.longName);
        EXPECT_FALSE(p.storey.empty()) << p.longName;
    }
    EXPECT_TRUE(rooms.count("Wohnen"));
    EXPECT_TRUE(rooms.count("Flur"));
}

// Georeferencing is recorded as the files state it, never applied (docs/formats.md).
TEST(IfcModel, TrueNorthAndTheSitePositionOfRealModels) {
    const IfcModel fzk = loadIfcModel(test::sharedData("ifc/AC14-FZK-Haus.ifc"));
    ASSERT_TRUE(fzk.georeference.trueNorthDegrees);
    EXPECT_EQ(*fzk.georeference.trueNorthDegrees, 0.0) << "(6.1e-17, 1) is north along +Y";
    ASSERT_TRUE(fzk.georeference.latitude && fzk.georeference.longitude);
    EXPECT_NEAR(*fzk.georeference.latitude, 52.0 + 31.0 / 60.0, 1e-12);   // (52,31,0)
    EXPECT_NEAR(*fzk.georeference.longitude, 13.0 + 24.0 / 60.0, 1e-12);  // (13,24,0)
    EXPECT_FALSE(fzk.georeference.elevation);
    EXPECT_FALSE(fzk.georeference.mapConversion) << "IFC2X3 has no IfcMapConversion";

    const IfcModel office = loadIfcModel(test::sharedData("ifc/Office_A_20110811.ifc"));
    ASSERT_TRUE(office.georeference.latitude && office.georeference.longitude);
    // (42,21,30,344238) and (-71,-3,-35,-194702): millionths of a second, one sign for all parts.
    EXPECT_NEAR(*office.georeference.latitude, 42.0 + 21.0 / 60.0 + 30.344238 / 3600.0, 1e-12);
    EXPECT_NEAR(*office.georeference.longitude, -(71.0 + 3.0 / 60.0 + 35.194702 / 3600.0), 1e-12);
    ASSERT_TRUE(office.georeference.elevation);
    EXPECT_EQ(*office.georeference.elevation, 0.0);
}

TEST(IfcModel, Ifc4MapConversionAndARotatedTrueNorth) {
    test::TempDir dir;
    std::string house = test::readFile(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc"));
    const std::string north = "#6=IFCDIRECTION((0.,1.));";
    const std::size_t at = house.find(north);
    ASSERT_NE(at, std::string::npos);
    house = house.substr(0, at) + "#6=IFCDIRECTION((-1.,0.));" + house.substr(at + north.size());
    const std::size_t end = house.rfind("ENDSEC;");
    ASSERT_NE(end, std::string::npos);
    // The 'Model' context is #11; a map grid turned 30 degrees from the model's x axis.
    house = house.substr(0, end) +
            "#90001=IFCPROJECTEDCRS('EPSG:25832',$,$,$,$,$,$);\n"
            "#90002=IFCMAPCONVERSION(#11,#90001,500123.5,5400456.25,101.5,0.8660254037844387,0.5,0.9996);\n" +
            house.substr(end);
    const IfcModel model = loadIfcModel(test::writeFile(dir / "georeferenced.ifc", house));
    ASSERT_TRUE(model.georeference.trueNorthDegrees);
    EXPECT_NEAR(*model.georeference.trueNorthDegrees, 90.0, 1e-12) << "north along -X: a quarter turn counter-clockwise";
    ASSERT_TRUE(model.georeference.mapConversion);
    const auto& m = *model.georeference.mapConversion;
    EXPECT_EQ(m.eastings, 500123.5);
    EXPECT_EQ(m.northings, 5400456.25);
    EXPECT_EQ(m.orthogonalHeight, 101.5);
    EXPECT_NEAR(m.xAxisRotationDegrees, 30.0, 1e-9);
    EXPECT_EQ(m.scale, 0.9996);
    EXPECT_EQ(m.targetCrs, "EPSG:25832");
    // Recorded, not applied: the geometry is where the unreferenced file has it (bounds: carve's
    // CSG may order triangles differently from run to run, docs/formats.md).
    const IfcModel plain = loadIfcModel(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc"));
    EXPECT_EQ(model.mesh.parts.size(), plain.mesh.parts.size());
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(model.mesh.bounds().min[a], plain.mesh.bounds().min[a], 1e-9) << a;
        EXPECT_NEAR(model.mesh.bounds().max[a], plain.mesh.bounds().max[a], 1e-9) << a;
    }
}
