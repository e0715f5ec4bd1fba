// Bad-input harness for the measurement readers: truncations at many lengths and random byte
// corruption of real and synthetic files. Every outcome must be a successful read or a bauvox
// Error (FileError, LimitError) with a message naming the file; never a crash, a hang, another
// exception type, or an allocation past the memory cap (which is lowered for this test).

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <functional>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/DztFile.hpp"
#include "bauvox/importers/GprMaxFile.hpp"
#include "bauvox/importers/GprSurvey.hpp"
#include "bauvox/importers/PointCloudReader.hpp"
#include "bauvox/importers/SensorGrid.hpp"
#include "bauvox/registration/ControlPointReader.hpp"

using namespace bauvox;
namespace fs = std::filesystem;

namespace {

/// xorshift64*: deterministic on every platform.
struct Random {
    std::uint64_t state;
    std::uint64_t next() {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        return state * 0x2545F4914F6CDD1DULL;
    }
};

struct Outcome {
    int read = 0, refused = 0;
};

/// Feeds @p reader mutated copies of @p original written to @p name in @p dir.
Outcome fuzz(const test::TempDir& dir, const std::string& name, const std::string& original,
             const std::function<void(const fs::path&)>& reader, int truncations, int corruptions, bool headerOnly = false) {
    Outcome outcome;
    const fs::path file = dir / name;
    const auto attempt = [&](const std::string& bytes, const std::string& what) {
        std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
        try {
            reader(file);
            ++outcome.read;
        } catch (const Error& e) {
            ++outcome.refused;
            // A survey's errors may name one of its line files, which lie in the same folder.
            const bool namesAFile = std::string(e.what()).rfind(dir.path().string(), 0) == 0;
            EXPECT_TRUE(namesAFile || dynamic_cast<const LimitError*>(&e) != nullptr)
                << what << ": the message does not name the file: " << e.what();
        } catch (const std::exception& e) {
            ADD_FAILURE() << what << ": escaped as " << typeid(e).name() << ": " << e.what();
        }
    };
    for (int i = 0; i < truncations; ++i) {
        const std::size_t length = original.size() * static_cast<std::size_t>(i) / static_cast<std::size_t>(truncations);
        attempt(original.substr(0, length), name + " truncated to " + std::to_string(length));
    }
    Random random{0x9E3779B97F4A7C15ULL ^ original.size()};
    const std::size_t span = headerOnly ? std::min<std::size_t>(original.size(), 1100) : original.size();
    for (int i = 0; i < corruptions; ++i) {
        std::string bytes = original;
        const int flips = 1 + static_cast<int>(random.next() % 8);
        for (int f = 0; f < flips; ++f) {
            // Half of the flips hit the first 512 bytes, where the headers and their counts are.
            const std::size_t at = (random.next() % 2 ? random.next() % std::min<std::size_t>(512, span) : random.next() % span);
            bytes[at] = static_cast<char>(random.next());
        }
        attempt(bytes, name + " corruption " + std::to_string(i));
    }
    return outcome;
}

class MeasurementFuzz : public ::testing::Test {
protected:
    void SetUp() override { setVolumeMemoryLimit(256ull << 20); }
    void TearDown() override { setVolumeMemoryLimit(0); }
    test::TempDir dir;
};

void readCloud(const fs::path& f) { importers::readPointCloud(f); }

}  // namespace

TEST_F(MeasurementFuzz, PointCloudReadersSurviveTruncationAndCorruption) {
    for (const char* name : {"bunny.pcd", "simple.las", "bunny.ply"}) {
        const std::string original = test::readFile(test::sharedData(std::string("pointcloud/") + name));
        const Outcome o = fuzz(dir, name, original, readCloud, 40, 150);
        EXPECT_GT(o.refused, 0) << name;
    }
    // The compressed office scan and the large LAS: fewer, they are bigger.
    fuzz(dir, "office1.pcd", test::readFile(test::sharedData("pointcloud/office1.pcd")), readCloud, 12, 40);
    fuzz(dir, "autzen.las", test::readFile(test::sharedData("pointcloud/autzen_trim.las")), readCloud, 8, 30, true);
    fuzz(dir, "points.csv", "x,y,z,intensity\n1,2,3,4\n5,6,7,8\n9,10,11,12\n", readCloud, 20, 200);
    fuzz(dir, "scan.ply",
         "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         "property list uchar int idx\nend_header\n" + std::string(3 * 13 + 8, '\x01'),
         readCloud, 20, 300);
}

TEST_F(MeasurementFuzz, SensorGridReaderSurvivesTruncationAndCorruption) {
    // Both files of the pair, each mutated while the other stays intact, imported all the way.
    const std::string pts = "0 0 0.8 0 0 1\n0.5 0 0.8 0 0 1\n0 0.5 0.8 0 0 1\n0.5 0.5 0.8 0 0 1\n";
    const std::string ill = "#?RADIANCE\nNCOMP=1\nFORMAT=ascii\n\n1\t2\t3\n4\t5\t6\n7\t8\t9\n10\t11\t12\n";
    const auto importGrid = [](const fs::path& f) { importers::importSensorGrid(f, {}); };
    test::writeFile(dir / "room.pts", pts);
    EXPECT_GT(fuzz(dir, "room.ill", ill, importGrid, 20, 150).refused, 0);
    test::writeFile(dir / "grid.ill", ill);
    EXPECT_GT(fuzz(dir, "grid.pts", pts, [&](const fs::path&) { importGrid(dir / "grid.ill"); }, 20, 150).refused, 0);
}

TEST_F(MeasurementFuzz, GeoradarReadersSurviveTruncationAndCorruption) {
    const std::string dzt = test::readFile(test::sharedData("gpr/gssi_single/FILE____032.DZT"));
    fuzz(dir, "line.dzt", dzt, [](const fs::path& f) { importers::readDzt(f); }, 30, 200, true);
    const std::string h5 = test::readFile(test::sharedData("gpr/gprmax_synthetic/cylinder_Bscan_2D.h5"));
    fuzz(dir, "bscan.h5", h5, [](const fs::path& f) { importers::readGprMax(f); }, 30, 60, true);
    const std::string survey = R"({"bauvox_gpr_survey": 1, "velocity": 0.1, "grid": {"along": 0.01},
        "processing": {"migration": true, "envelope": true},
        "lines": [{"file": "line.dzt", "start": [0, 0], "end": [1, 0]}, {"file": "line.dzt", "start": [0, 0.1], "end": [1, 0.1]}]})";
    std::ofstream(dir / "line.dzt", std::ios::binary) << dzt.substr(0, 1024 + 40 * 1024);
    fuzz(dir, "survey.json", survey, [](const fs::path& f) { importers::buildGprVolume(importers::readGprSurvey(f)); }, 20, 150);
}

TEST_F(MeasurementFuzz, ControlPointReadersSurviveTruncationAndCorruption) {
    fuzz(dir, "cp.csv",
         "name,local_x,local_y,local_z,building_x,building_y,building_z\nA,0,0,0,1,1,1\nB,1,0,0,2,1,1\nC,0,1,0,1,2,1\n",
         [](const fs::path& f) { registration::readControlPoints(f); }, 30, 300);
    fuzz(dir, "cp.json",
         R"({"model": "rigid", "control_points": [{"name": "A", "local": [0, 0, 0], "building": [1, 1, 1]},
            {"name": "B", "local": [1, 0, 0], "building": [2, 1, 1]}, {"name": "C", "local": [0, 1, 0], "building": [1, 2, 1]}]})",
         [](const fs::path& f) { registration::readControlPoints(f); }, 30, 300);
}
