#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneJson.hpp"

using namespace bauvox;

TEST(ColourTable, RoundTripsEditedAndPresetTables) {
    const TransferFunction edited({{0.0, {0.1, 0.2, 0.3}}, {0.4, {0.9, 0.5, 0.0}}, {1.0, {1.0, 1.0, 1.0}}},
                                  {{0.0, 0.0}, {0.3, 0.05}, {1.0, 0.8}});
    EXPECT_EQ(parseColourTable(colourTableToJson(edited)), edited);
    TransferFunction preset = TransferFunction::preset("jet");
    preset.setOpacityKnots({{0.0, 0.2}, {1.0, 0.2}});
    const std::string json = colourTableToJson(preset);
    EXPECT_NE(json.find("\"preset\": \"jet\""), std::string::npos) << json;
    EXPECT_EQ(parseColourTable(json), preset);

    test::TempDir dir;
    writeColourTableFile(edited, dir / "table.json");
    EXPECT_EQ(readColourTableFile(dir / "table.json"), edited);
    EXPECT_FALSE(std::filesystem::exists(dir / "table.json.part"));
}

TEST(ColourTable, ErrorsNameTheFileAndTheJsonPath) {
    test::TempDir dir;
    const auto expectError = [&](const std::string& text, const std::string& part) {
        std::ofstream(dir / "t.json") << text;
        try {
            readColourTableFile(dir / "t.json");
            ADD_FAILURE() << "accepted: " << text;
        } catch (const FileError& e) {
            const std::string m = e.what();
            EXPECT_EQ(m.rfind((dir / "t.json").string() + ": ", 0), 0u) << m;
            EXPECT_NE(m.find(part), std::string::npos) << m;
        }
    };
    expectError("{\"transfer_function\": {\"preset\": \"jet\"}}", "bauvox_colour_table: missing");
    expectError("{\"bauvox_colour_table\": 2, \"transfer_function\": {\"preset\": \"jet\"}}", "newer");
    expectError("{\"bauvox_colour_table\": 1, \"transfer_function\": {\"colour\": [[0.5, 1, 0, 0], [0.2, 0, 0, 1]]}}",
                "must not decrease");
    expectError("{\"bauvox_colour_table\": 1, \"transfer_function\": {\"preset\": \"jet\"}, \"x\": 1}", "unknown key \"x\"");
    expectError("{\"bauvox_colour_table\": 1,", "invalid JSON");
    EXPECT_THROW(readColourTableFile(dir / "missing.json"), FileError);
}
