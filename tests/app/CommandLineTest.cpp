#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "TestSupport.hpp"
#include "bauvox/core/Image.hpp"

using namespace bauvox;
namespace fs = std::filesystem;

TEST(CommandLine, SamplesThenRenderGiveANonTrivialPicture) {
    test::TempDir dir;
    const auto samples = test::runBauvox({"samples", dir.path().string()});
    ASSERT_EQ(samples.exitCode, 0) << samples.err;
    const fs::path scene = dir / "ventilated-room" / "scene.json";
    EXPECT_NE(samples.out.find(scene.string()), std::string::npos) << samples.out;
    ASSERT_TRUE(fs::exists(scene));

    for (bool reference : {false, true}) {
        const fs::path png = dir / (reference ? "cpu.png" : "gl.png");
        std::vector<std::string> args{"render", scene.string(), "-o", png.string(), "--size", "160x120"};
        if (reference) args.push_back("--reference");
        const auto render = test::runBauvox(args);
        ASSERT_EQ(render.exitCode, 0) << render.err;
        EXPECT_NE(render.out.find(png.string()), std::string::npos) << "prints the PNG's path: " << render.out;
        const Image image = readPng(png);
        EXPECT_EQ(image.width, 160);
        EXPECT_EQ(image.height, 120);
        EXPECT_GT(test::distinctColours(image), 1000u) << "not blank, not uniform";
    }
    EXPECT_LE(test::compareImages(readPng(dir / "gl.png"), readPng(dir / "cpu.png")).meanAbs, 1.5);
}

TEST(CommandLine, ErrorsSayWhatAndExitNonZero) {
    test::TempDir dir;
    const auto missing = test::runBauvox({"render", (dir / "nope.json").string(), "-o", (dir / "x.png").string()});
    EXPECT_EQ(missing.exitCode, 1);
    EXPECT_EQ(missing.err.rfind("bauvox: error: " + (dir / "nope.json").string() + ": ", 0), 0u) << missing.err;

    const auto noOutput = test::runBauvox({"render", "scene.json"});
    EXPECT_EQ(noOutput.exitCode, 2);
    EXPECT_NE(noOutput.err.find("missing -o"), std::string::npos) << noOutput.err;

    const auto badSize = test::runBauvox({"render", "scene.json", "-o", "x.png", "--size", "12by4"});
    EXPECT_EQ(badSize.exitCode, 2);
    EXPECT_NE(badSize.err.find("--size"), std::string::npos) << badSize.err;

    const auto unknownOption = test::runBauvox({"samples", dir.path().string(), "--frobnicate"});
    EXPECT_EQ(unknownOption.exitCode, 2);
    EXPECT_NE(unknownOption.err.find("unknown option --frobnicate"), std::string::npos) << unknownOption.err;

    const auto unknownCommand = test::runBauvox({"fly"});
    EXPECT_EQ(unknownCommand.exitCode, 2);
    EXPECT_NE(unknownCommand.err.find("unknown command"), std::string::npos);
}

TEST(CommandLine, OverridesSwitchALayersModeForAQuickLook) {
    test::TempDir dir;
    ASSERT_EQ(test::runBauvox({"samples", dir.path().string()}).exitCode, 0);
    const std::string scene = (dir / "ventilated-room" / "scene.json").string();
    const auto maximum = test::runBauvox({"render", scene, "-o", (dir / "max.png").string(), "--size", "96x72",
                                          "--only", "air velocity"});
    ASSERT_EQ(maximum.exitCode, 0) << maximum.err;
    const auto boundary = test::runBauvox({"render", scene, "-o", (dir / "iso.png").string(), "--size", "96x72",
                                           "--only", "air velocity", "--layer", "air velocity", "--mode", "boundary",
                                           "--threshold", "0.2"});
    ASSERT_EQ(boundary.exitCode, 0) << boundary.err;
    EXPECT_GT(test::compareImages(readPng(dir / "max.png"), readPng(dir / "iso.png")).meanAbs, 2.0)
        << "the mode override changed the picture";
    const auto unknown = test::runBauvox({"render", scene, "-o", (dir / "x.png").string(), "--layer", "humidity", "--mode", "cloud"});
    EXPECT_EQ(unknown.exitCode, 2);
    EXPECT_NE(unknown.err.find("no layer named \"humidity\" (layers: air velocity, temperature)"), std::string::npos) << unknown.err;
    const auto ambiguous = test::runBauvox({"render", scene, "-o", (dir / "x.png").string(), "--mode", "cloud"});
    EXPECT_EQ(ambiguous.exitCode, 2);
    EXPECT_NE(ambiguous.err.find("--layer NAME"), std::string::npos) << ambiguous.err;
}

TEST(CommandLine, BenchPrintsOneJsonLineWithTheDocumentedKeys) {
    test::TempDir dir;
    ASSERT_EQ(test::runBauvox({"samples", dir.path().string()}).exitCode, 0);
    const auto bench = test::runBauvox({"bench", (dir / "ventilated-room" / "scene.json").string(), "--size", "64x48",
                                        "--frames", "2", "--warmup", "1"});
    ASSERT_EQ(bench.exitCode, 0) << bench.err;
    ASSERT_EQ(std::count(bench.out.begin(), bench.out.end(), '\n'), 1) << bench.out;
    for (const char* key : {"\"size\":[64,48]", "\"frames\":2", "\"ms_median\":", "\"ms_min\":", "\"fps\":",
                            "\"msamples_per_s\":", "\"passes\":{\"mesh\":", "\"volume\":"}) {
        EXPECT_NE(bench.out.find(key), std::string::npos) << key << " in " << bench.out;
    }
}

TEST(CommandLine, HelpAndVersion) {
    const auto help = test::runBauvox({"--help"});
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_NE(help.out.find("render SCENE.json"), std::string::npos);
    const auto version = test::runBauvox({"--version"});
    EXPECT_EQ(version.exitCode, 0);
    EXPECT_EQ(version.out.rfind("bauvox ", 0), 0u);
    const auto renderHelp = test::runBauvox({"render", "--help"});
    EXPECT_EQ(renderHelp.exitCode, 0);
    EXPECT_NE(renderHelp.out.find("--reference"), std::string::npos);
}
