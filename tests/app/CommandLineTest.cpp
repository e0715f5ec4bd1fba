#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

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

TEST(CommandLine, GradientSampleRendersTheSameOnGlAndCpu) {
    test::TempDir dir;
    ASSERT_EQ(test::runBauvox({"samples", dir.path().string()}).exitCode, 0);
    const fs::path scene = dir / "ventilated-room" / "scene-gradient.json";
    ASSERT_TRUE(fs::exists(scene));
    EXPECT_NE(test::readFile(scene).find("\"expression\": \"grad(temperature)\""), std::string::npos);
    for (bool reference : {false, true}) {
        std::vector<std::string> args{"render", scene.string(), "-o", (dir / (reference ? "cpu.png" : "gl.png")).string(), "--size", "96x72"};
        if (reference) args.push_back("--reference");
        const auto render = test::runBauvox(args);
        ASSERT_EQ(render.exitCode, 0) << render.err;
    }
    EXPECT_LE(test::compareImages(readPng(dir / "gl.png"), readPng(dir / "cpu.png")).meanAbs, 1.5);
    // The temperature's own section (same plane and subset) is another picture.
    const auto plain = test::runBauvox({"render", (dir / "ventilated-room" / "scene.json").string(), "-o", (dir / "plain.png").string(), "--size",
                                        "96x72", "--only", "temperature"});
    ASSERT_EQ(plain.exitCode, 0) << plain.err;
    EXPECT_GT(test::compareImages(readPng(dir / "gl.png"), readPng(dir / "plain.png")).meanAbs, 1.0);
}

TEST(CommandLine, DerivedLayerSampleRendersAndItsErrorsNameThePosition) {
    test::TempDir dir;
    ASSERT_EQ(test::runBauvox({"samples", dir.path().string()}).exitCode, 0);
    const fs::path scene = dir / "ventilated-room" / "scene-derived.json";
    ASSERT_TRUE(fs::exists(scene));
    for (bool reference : {false, true}) {
        const fs::path png = dir / (reference ? "cpu.png" : "gl.png");
        std::vector<std::string> args{"render", scene.string(), "-o", png.string(), "--size", "96x72"};
        if (reference) args.push_back("--reference");
        const auto render = test::runBauvox(args);
        ASSERT_EQ(render.exitCode, 0) << render.err;
    }
    EXPECT_LE(test::compareImages(readPng(dir / "gl.png"), readPng(dir / "cpu.png")).meanAbs, 1.5);
    // Without the derived layer (only the temperature section) the picture differs: the plume shows.
    const auto plain = test::runBauvox({"render", scene.string(), "-o", (dir / "plain.png").string(), "--size", "96x72", "--only", "temperature"});
    ASSERT_EQ(plain.exitCode, 0) << plain.err;
    EXPECT_GT(test::compareImages(readPng(dir / "gl.png"), readPng(dir / "plain.png")).meanAbs, 1.0);

    test::writeFile(dir / "bad.json", R"J({"bauvox_scene": 1, "volumes": [
        {"name": "t", "file": "t.vdb"}, {"name": "d", "expression": "abs(t - tref)"}]})J");
    const auto bad = test::runBauvox({"render", (dir / "bad.json").string(), "-o", (dir / "x.png").string()});
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_EQ(bad.err, "bauvox: error: " + (dir / "bad.json").string() +
                           ": volumes[1].expression: at character 9: unknown layer \"tref\" (in \"abs(t - tref)\")\n");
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

    {
        std::ofstream(dir / "empty.json") << R"({"bauvox_scene": 1})";
        for (const char* command : {"render", "bench"}) {
            for (const char* bad : {"lots", "0", "1.5", "16777217"}) {
                SCOPED_TRACE(std::string(command) + " --gpu-memory " + bad);
                std::vector<std::string> args{command, (dir / "empty.json").string(), "--gpu-memory", bad};
                if (std::string(command) == "render") args.insert(args.end(), {"-o", (dir / "x.png").string()});
                const auto badBudget = test::runBauvox(args);
                EXPECT_EQ(badBudget.exitCode, 2);
                EXPECT_NE(badBudget.err.find(std::string("--gpu-memory wants a whole number of MiB, 1..16777216, got \"") + bad + "\""),
                          std::string::npos)
                    << badBudget.err;
            }
        }
    }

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

TEST(CommandLine, RenderAtATimeSaysWhichStepsEachLayerShows) {
    // A raw series of three constant steps (0.2, 0.5, 0.8 at 0, 10 and 20 s) as two layers, one offset
    // by +10 s and one frozen at step 0.
    test::TempDir dir;
    std::string bytes;
    for (float value : {0.2f, 0.5f, 0.8f}) {
        for (int i = 0; i < 8 * 8 * 8; ++i) bytes.append(reinterpret_cast<const char*>(&value), sizeof value);
    }
    test::writeFile(dir / "series.raw", bytes);
    test::writeFile(dir / "series.raw.json", R"({"bauvox_raw": 1, "dims": [8, 8, 8], "scalar_type": "float32",
        "spacing": [0.1, 0.1, 0.1], "time_steps": 3, "times": [0, 10, 20]})");
    test::writeFile(dir / "scene.json", R"({"bauvox_scene": 1,
        "volumes": [{"name": "now", "file": "series.raw", "mode": "average", "value_range": [0, 1]},
                    {"name": "later", "file": "series.raw", "mode": "average", "value_range": [0, 1], "time": {"offset": 10}},
                    {"name": "start", "file": "series.raw", "mode": "average", "value_range": [0, 1], "time": {"frozen": 0}, "visible": true}],
        "camera": {"position": [0.35, 0.35, 3], "target": [0.35, 0.35, 0.35], "up": [0, 1, 0]},
        "render": {"background": [0, 0, 0]}})");
    const auto at = [&](const std::string& time, const std::string& interpolation, const std::string& png) {
        return test::runBauvox({"render", (dir / "scene.json").string(), "-o", (dir / png).string(), "--size", "32x32",
                                "--reference", "--time", time, "--interpolation", interpolation});
    };
    const auto nearest = at("4", "nearest", "nearest.png");
    ASSERT_EQ(nearest.exitCode, 0) << nearest.err;
    EXPECT_NE(nearest.err.find("layer \"now\": t = 4 s: step 0 (t = 0)"), std::string::npos) << nearest.err;
    EXPECT_NE(nearest.err.find("layer \"later\": t = 14 s: step 1 (t = 10)"), std::string::npos) << nearest.err;
    EXPECT_NE(nearest.err.find("layer \"start\": frozen at step 0 (t = 0 s)"), std::string::npos) << nearest.err;
    const auto linear = at("4", "linear", "linear.png");
    ASSERT_EQ(linear.exitCode, 0) << linear.err;
    EXPECT_NE(linear.err.find("layer \"now\": t = 4 s: steps 0 (t = 0) and 1 (t = 10) blended 0.6 : 0.4"), std::string::npos) << linear.err;
    EXPECT_GT(test::compareImages(readPng(dir / "nearest.png"), readPng(dir / "linear.png")).meanAbs, 1.0) << "the blend shows";
    const auto late = at("100", "linear", "late.png");
    EXPECT_NE(late.err.find("layer \"now\": t = 100 s: step 2 (t = 20)"), std::string::npos) << "held at the last step: " << late.err;
    // Playback visits 4 scene times: "now" at 0, 10, 20 s, "later" (offset 10) at -10, 0, 10 s; "start" is frozen.
    const auto bench = test::runBauvox({"bench", (dir / "scene.json").string(), "--time-series", "--size", "32x32", "--frames", "4"});
    ASSERT_EQ(bench.exitCode, 0) << bench.err;
    for (const char* key : {"\"time_series\":{\"steps\":4", "\"steps_per_s\":", "\"playback_vs_render\":", "\"prefetched\":"}) {
        EXPECT_NE(bench.out.find(key), std::string::npos) << key << " in " << bench.out;
    }
    const auto bad = at("soon", "linear", "x.png");
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.err.find("--time wants a number"), std::string::npos) << bad.err;
    const auto badInterpolation = at("1", "cubic", "x.png");
    EXPECT_EQ(badInterpolation.exitCode, 2);
    EXPECT_NE(badInterpolation.err.find("--interpolation wants nearest or linear"), std::string::npos) << badInterpolation.err;
}
