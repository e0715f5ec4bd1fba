#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "TestSupport.hpp"

using namespace bauvox;
namespace fs = std::filesystem;

namespace {

const char* kHeader = "name,local_x,local_y,local_z,building_x,building_y,building_z\n";

/// Corners of a 1 x 1 x 1 m cube, local millimetres -> building metres shifted by (10, 20, 0).
std::string cubeControlPoints(bool misPick) {
    std::string text = kHeader;
    for (int i = 0; i < 8; ++i) {
        const int x = i & 1, y = (i >> 1) & 1, z = (i >> 2) & 1;
        const double dx = misPick && i == 6 ? 0.05 : 0.0;
        text += std::string("C").append(std::to_string(i)) + "," + std::to_string(1000 * x) + "," + std::to_string(1000 * y) + "," +
                std::to_string(1000 * z) + "," + std::to_string(10 + x + dx) + "," + std::to_string(20 + y) + "," +
                std::to_string(z) + "\n";
    }
    return text;
}

}  // namespace

TEST(MeasurementCommands, RegisterPrintsResidualsAndJsonWithoutAVolume) {
    test::TempDir dir;
    const fs::path cp = test::writeFile(dir / "cp.csv", cubeControlPoints(false));
    const auto table = test::runBauvox({"register", "--points", cp.string()});
    ASSERT_EQ(table.exitCode, 0) << table.err;
    EXPECT_NE(table.out.find("residual [m]"), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("C7"), std::string::npos);
    EXPECT_NE(table.out.find("model similarity, 8 points: RMS 0.000000 m"), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("scale 0.001"), std::string::npos) << table.out;

    const auto json = test::runBauvox({"register", "--points", cp.string(), "--model", "affine", "--json"});
    ASSERT_EQ(json.exitCode, 0) << json.err;
    EXPECT_EQ(json.out.rfind("{\"model\":\"affine\",\"matrix\":[0.001", 0), 0u) << json.out;
    for (const char* key : {"\"scale\":", "\"rms\":", "\"residuals\":[{\"name\":\"C0\",\"residual\":", "\"suspect\":false"}) {
        EXPECT_NE(json.out.find(key), std::string::npos) << key;
    }
}

TEST(MeasurementCommands, RegisterFlagsAMisPickedPoint) {
    test::TempDir dir;
    const fs::path cp = test::writeFile(dir / "cp.csv", cubeControlPoints(true));
    const auto r = test::runBauvox({"register", "--points", cp.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("SUSPECT"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("control point \"C6\" fits far worse than the others"), std::string::npos) << r.err;
}

TEST(MeasurementCommands, ImportThenRegisterWritesAPlacedVolume) {
    test::TempDir dir;
    std::string xyz;
    for (int i = 0; i <= 20; ++i) {
        for (int j = 0; j <= 20; ++j) xyz += std::to_string(50 * i) + " " + std::to_string(50 * j) + " 500 " + std::to_string(i + j) + "\n";
    }
    const fs::path cloud = test::writeFile(dir / "scan.xyz", xyz);
    const auto import = test::runBauvox({"import", cloud.string(), "-o", (dir / "scan.vdb").string(), "--field", "column4",
                                         "--voxel-size", "100", "--radius", "80"});
    ASSERT_EQ(import.exitCode, 0) << import.err;
    EXPECT_NE(import.err.find("coverage 100.00 %"), std::string::npos) << import.err;
    EXPECT_NE(import.out.find((dir / "scan.vdb").string()), std::string::npos);

    const fs::path cp = test::writeFile(dir / "cp.csv", cubeControlPoints(false));
    const auto reg = test::runBauvox({"register", (dir / "scan.vdb").string(), "--points", cp.string(), "-o",
                                      (dir / "placed.vdb").string(), "--json"});
    ASSERT_EQ(reg.exitCode, 0) << reg.err;
    ASSERT_TRUE(fs::exists(dir / "placed.vdb"));
    const auto scale = reg.out.find("\"scale\":");
    ASSERT_NE(scale, std::string::npos) << reg.out;
    EXPECT_NEAR(std::stod(reg.out.substr(scale + 8)), 0.001, 1e-12) << reg.out;
}

TEST(MeasurementCommands, ImportsAGeoradarProfileAndExplainsBadInput) {
    test::TempDir dir;
    const auto ok = test::runBauvox({"import", test::sharedData("gpr/gssi_single/FILE____032.DZT").string(), "-o",
                                     (dir / "dune.vdb").string(), "--envelope"});
    ASSERT_EQ(ok.exitCode, 0) << ok.err;
    EXPECT_NE(ok.err.find("georadar: 1 line(s), velocity 0.1224 m/ns"), std::string::npos) << ok.err;

    const auto laz = test::runBauvox({"import", test::sharedData("pointcloud/autzen_trim.laz").string(), "-o", (dir / "x.vdb").string()});
    EXPECT_EQ(laz.exitCode, 1);
    EXPECT_NE(laz.err.find("compressed LAS is not supported, decompress it first"), std::string::npos) << laz.err;

    const auto noOutput = test::runBauvox({"import", "scan.xyz"});
    EXPECT_EQ(noOutput.exitCode, 2);
    EXPECT_NE(noOutput.err.find("missing -o OUT.vdb"), std::string::npos);
    const auto badKernel = test::runBauvox({"import", "scan.xyz", "-o", "x.vdb", "--kernel", "cubic"});
    EXPECT_EQ(badKernel.exitCode, 2);
    EXPECT_NE(badKernel.err.find("--kernel is shepard or gaussian"), std::string::npos);

    const fs::path line = test::writeFile(dir / "line.csv", std::string(kHeader) + "A,0,0,0,0,0,0\nB,1,1,1,1,1,1\nC,2,2,2,2,2,2\n");
    const auto collinear = test::runBauvox({"register", "--points", line.string()});
    EXPECT_EQ(collinear.exitCode, 1);
    EXPECT_EQ(collinear.err.rfind("bauvox: error: " + line.string() + ": the control points are collinear", 0), 0u) << collinear.err;
    const auto noPoints = test::runBauvox({"register"});
    EXPECT_EQ(noPoints.exitCode, 2);
    EXPECT_NE(noPoints.err.find("missing --points"), std::string::npos);
    const auto help = test::runBauvox({"register", "--help"});
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_NE(help.out.find("leave-one-out"), std::string::npos);
}

TEST(MeasurementCommands, InfoAndImportOfASensorGrid) {
    test::TempDir dir;
    std::string pts, res;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 5; ++i) {
            pts += std::to_string(0.5 * i) + " " + std::to_string(0.5 * j) + " 0.8 0 0 1\n";
            res += std::to_string(i + 10 * j) + "\t" + std::to_string(100 + i) + "\n";
        }
    }
    test::writeFile(dir / "room.pts", pts);
    const fs::path result = test::writeFile(dir / "room.ill", res);
    const auto info = test::runBauvox({"info", result.string(), "--json"});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find("\"kind\":\"sensor-grid\",\"format\":\"ill\""), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("\"sensors\":20,\"columns\":2,\"timesteps\":2"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("\"planar\":true,\"plane_axis\":\"z\""), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("\"range\":[0.0,104.0]"), std::string::npos) << info.out;

    const auto import = test::runBauvox({"import", result.string(), "-o", (dir / "room.vdb").string()});
    ASSERT_EQ(import.exitCode, 0) << import.err;
    const auto volume = test::runBauvox({"info", (dir / "room.vdb").string(), "--json"});
    EXPECT_NE(volume.out.find("\"dims\":[5,4,2]"), std::string::npos) << volume.out;
    EXPECT_NE(volume.out.find("\"timesteps\":2"), std::string::npos) << volume.out;

    test::writeFile(dir / "room.pts", pts + "3 3 0.8 0 0 1\n");
    const auto mismatch = test::runBauvox({"info", result.string()});
    EXPECT_EQ(mismatch.exitCode, 1);
    EXPECT_NE(mismatch.err.find("bauvox: error: " + result.string() + ": has 20 result rows, but "), std::string::npos) << mismatch.err;
    EXPECT_NE(mismatch.err.find("has 21 sensors"), std::string::npos) << mismatch.err;
}

TEST(MeasurementCommands, AnAnnualSensorGridKeepsItsHoursInAnH5File) {
    // 8760 times are more than the 64 KiB an HDF5 1.0 attribute may hold.
    test::TempDir dir;
    test::writeFile(dir / "year.pts", "0 0 0.8 0 0 1\n1 0 0.8 0 0 1\n0 1 0.8 0 0 1\n1 1 0.8 0 0 1\n");
    std::string row;
    for (int h = 0; h < 8760; ++h) {
        if (h) row += ' ';
        row += std::to_string(h % 24);
    }
    const fs::path ill = test::writeFile(dir / "year.ill", row + "\n" + row + "\n" + row + "\n" + row + "\n");
    const auto import = test::runBauvox({"import", ill.string(), "-o", (dir / "year.h5").string()});
    ASSERT_EQ(import.exitCode, 0) << import.err;
    const auto info = test::runBauvox({"info", (dir / "year.h5").string(), "--json"});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find("\"timesteps\":8760,\"times\":[1800.0,5400.0,"), std::string::npos) << info.out.substr(0, 400);
    EXPECT_NE(info.out.find("31534200.0]"), std::string::npos);  // (8759 + 0.5) x 3600 s
}
