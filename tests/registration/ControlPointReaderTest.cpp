#include <gtest/gtest.h>

#include <fstream>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/registration/ControlPointReader.hpp"

using namespace bauvox;
using namespace bauvox::registration;
namespace fs = std::filesystem;

namespace {

std::string errorOf(const fs::path& file) {
    try {
        readControlPoints(file);
    } catch (const FileError& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(ControlPointReader, ReadsCsvWithColumnsInAnyOrderAndExtraColumnsIgnored) {
    test::TempDir dir;
    const auto file = test::writeFile(dir / "cp.csv",
                            "# picked on 2024-05-02\n"
                            "building_x,building_y,building_z,name,comment,local_x,local_y,local_z\r\n"
                            "10.5,2,0.25,A,\"corner, north-west\",0,0,0\r\n"
                            "\n"
                            "11.7,2,0.25,B,,1.2,0,0\r\n"
                            "11.7,2.8,0.25,C,x,1.2,0.8,+0\r\n");
    const ControlPointFile read = readControlPoints(file);
    ASSERT_EQ(read.points.size(), 3u);
    EXPECT_FALSE(read.model);
    EXPECT_EQ(read.points[0].name, "A");
    EXPECT_EQ(read.points[0].building, glm::dvec3(10.5, 2.0, 0.25));
    EXPECT_EQ(read.points[2].local, glm::dvec3(1.2, 0.8, 0.0));
}

TEST(ControlPointReader, ReadsSemicolonSeparatedCsv) {
    test::TempDir dir;
    const auto file = test::writeFile(dir / "cp.txt", "name;local_x;local_y;local_z;building_x;building_y;building_z\nA;1;2;3;4;5;6\n");
    EXPECT_EQ(readControlPoints(file).points.at(0).building, glm::dvec3(4, 5, 6));
}

TEST(ControlPointReader, CsvErrorsNameFileLineAndColumn) {
    test::TempDir dir;
    const std::string header = "name,local_x,local_y,local_z,building_x,building_y,building_z\n";
    const auto garbage = test::writeFile(dir / "garbage.csv", header + "A,0,0,0,1,1,1\nB,1,1.2.3,0,2,2,2\n");
    EXPECT_EQ(errorOf(garbage), garbage.string() + ": line 3: local_y: \"1.2.3\" is not a number");

    const auto shortRow = test::writeFile(dir / "short.csv", header + "A,0,0,0,1,1\n");
    EXPECT_NE(errorOf(shortRow).find("line 2: has 6 fields, column \"building_z\" is missing"), std::string::npos) << errorOf(shortRow);

    const auto duplicate = test::writeFile(dir / "dup.csv", header + "A,0,0,0,1,1,1\nA,1,0,0,2,1,1\n");
    EXPECT_NE(errorOf(duplicate).find("line 3: control point \"A\" is already given on line 2"), std::string::npos);

    const auto noColumn = test::writeFile(dir / "nocol.csv", "name,x,y,z,building_x,building_y,building_z\n");
    EXPECT_NE(errorOf(noColumn).find("line 1: the header lacks the column \"local_x\""), std::string::npos);

    const auto empty = test::writeFile(dir / "empty.csv", "");
    EXPECT_NE(errorOf(empty).find("is empty"), std::string::npos);

    const auto noPoints = test::writeFile(dir / "nopoints.csv", header);
    EXPECT_NE(errorOf(noPoints).find("no control points"), std::string::npos);

    const auto infinite = test::writeFile(dir / "inf.csv", header + "A,0,0,1e999,1,1,1\n");
    EXPECT_NE(errorOf(infinite).find("line 2: local_z: \"1e999\" is not a number"), std::string::npos);

    EXPECT_NE(errorOf(dir / "missing.csv").find("no such file"), std::string::npos);
}

TEST(ControlPointReader, ReadsJsonWithModel) {
    test::TempDir dir;
    const auto file = test::writeFile(dir / "cp.json", R"({"model": "rigid", "control_points": [
        {"name": "A", "local": [0, 0, 0], "building": [1, 2, 3]},
        {"name": "B", "local": [1, 0, 0], "building": [2, 2, 3]},
        {"name": "C", "local": [0, 1, 0], "building": [1, 3, 3]}]})");
    const ControlPointFile read = readControlPoints(file);
    ASSERT_TRUE(read.model);
    EXPECT_EQ(*read.model, RegistrationModel::Rigid);
    ASSERT_EQ(read.points.size(), 3u);
    EXPECT_EQ(read.points[2].building, glm::dvec3(1, 3, 3));
}

TEST(ControlPointReader, JsonErrorsNameFileAndLineOrPath) {
    test::TempDir dir;
    const auto syntax = test::writeFile(dir / "syntax.json", "{\n  \"control_points\": [\n    {\"name\": \"A\",, }\n  ]\n}\n");
    EXPECT_NE(errorOf(syntax).find(syntax.string() + ": invalid JSON at line 3"), std::string::npos) << errorOf(syntax);

    const auto badValue = test::writeFile(dir / "bad.json", R"({"control_points": [
        {"name": "A", "local": [0, 0, 0], "building": [1, 2, 3]},
        {"name": "B", "local": [1, 0], "building": [2, 2, 3]},
        {"name": "C", "local": [0, 1, 0], "building": [1, 3, 3]}]})");
    EXPECT_EQ(errorOf(badValue), badValue.string() + ": control_points[1].local: expected an array of 3 numbers");

    const auto tooFew = test::writeFile(dir / "few.json", R"({"model": "affine", "control_points": [
        {"name": "A", "local": [0, 0, 0], "building": [1, 2, 3]}]})");
    EXPECT_NE(errorOf(tooFew).find("control_points: the affine model needs at least 4 control points, got 1"), std::string::npos);

    const auto unknownModel = test::writeFile(dir / "model.json", R"({"model": "projective", "control_points": []})");
    EXPECT_NE(errorOf(unknownModel).find("model: unknown model \"projective\""), std::string::npos);
}
