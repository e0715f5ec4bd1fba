#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <hdf5.h>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "TestSupport.hpp"
#include "bauvox/core/Image.hpp"

using namespace bauvox;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

json infoJson(const fs::path& file, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"info", file.string(), "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = test::runBauvox(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "one JSON object on one line";
    return json::parse(r.out);
}

/// What `bauvox info --json` must say about each real volume file (../shared/data/SOURCES.md).
struct Expected {
    const char* file;
    const char* format;
    std::vector<std::uint64_t> dims;  // empty: resampled, checked by range only
    const char* type;
    double min, max, tolerance;
};

const std::vector<Expected> kRealFiles{
    {"volume/headsq/quarter.nhdr", "nrrd", {64, 64, 93}, "int16", 0, 3926, 0},
    {"volume/metaimage/HeadMRVolume.mhd", "metaimage", {48, 62, 42}, "uint8", 0, 255, 0},
    {"volume/vtk/ironProt.vtk", "vtk", {68, 68, 68}, "uint8", 0, 255, 0},
    {"volume/vtk/hydrogen.vti", "vti", {64, 64, 64}, "float32", 0, 1, 0},
    {"volume/hdf5/PMA_1x1x1.h5", "hdf5", {33, 64, 140}, "int16", -1, 3, 0},
    {"cfd/kitchen.vtk", "vtk", {}, "float32", -0.0323, 0.1707, 1e-4},
    {"cfd/office.binary.vtk", "vtk", {}, "float32", -3.87, 0.72, 0.01},
    {"cfd/fluent_room/room.dat.h5", "fluent-cff", {264, 264, 2}, "float32", 283.148, 288.0, 0.001},
};

}  // namespace

TEST(InfoCommand, DescribesEveryRealVolumeFile) {
    for (const Expected& e : kRealFiles) {
        SCOPED_TRACE(e.file);
        const json j = infoJson(test::sharedData(e.file));
        EXPECT_EQ(j["kind"], "volume");
        EXPECT_EQ(j["format"], e.format);
        if (!e.dims.empty()) {
            EXPECT_EQ(j["dims"].get<std::vector<std::uint64_t>>(), e.dims);
        }
        EXPECT_EQ(j["scalar_type"], e.type);
        EXPECT_NEAR(j["range"][0].get<double>(), e.min, e.tolerance);
        EXPECT_NEAR(j["range"][1].get<double>(), e.max, e.tolerance);
        EXPECT_EQ(j["timesteps"], 1);
        EXPECT_EQ(j["spacing"].size(), 3u);
        EXPECT_EQ(j["origin"].size(), 3u);
    }
    const json pma = infoJson(test::sharedData("volume/hdf5/PMA_1x1x1.h5"));
    EXPECT_EQ(pma["dataset"], "/data");
    ASSERT_EQ(pma["datasets"].size(), 1u);
    EXPECT_EQ(pma["datasets"][0]["path"], "/data");
    EXPECT_EQ(pma["datasets"][0]["shape"], json::array({140, 64, 33}));
    EXPECT_EQ(pma["datasets"][0]["type"], "int16");
    EXPECT_EQ(pma["spacing"], json::array({0.001, 0.001, 0.001}));
    const json kitchen = infoJson(test::sharedData("cfd/kitchen.vtk"), {"--array", "velocity"});
    EXPECT_EQ(kitchen["array"], "velocity");
    EXPECT_EQ(kitchen["arrays"].size(), 20u);  // velocity, p1 ... c17 and the four bit masks
    EXPECT_NEAR(kitchen["bounds"][1][0].get<double>(), 7.0, 1e-6);
}

TEST(InfoCommand, DescribesHdf5TreesModelsAndVdbGrids) {
    // An HDF5 file without a dataset that reads as a volume (1-D residual histories): its tree.
    test::TempDir dir;
    {
        const hid_t f = H5Fcreate((dir / "residuals.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        const hsize_t n = 5;
        const hid_t space = H5Screate_simple(1, &n, nullptr);
        const double values[5] = {1, 0.5, 0.25, 0.125, 0.0625};
        const hid_t d = H5Dcreate2(f, "continuity", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
        H5Dclose(d);
        H5Sclose(space);
        H5Fclose(f);
    }
    const json tree = infoJson(dir / "residuals.h5");
    EXPECT_EQ(tree["kind"], "hdf5");
    EXPECT_EQ(tree["format"], "hdf5");
    ASSERT_EQ(tree["datasets"].size(), 1u);
    EXPECT_EQ(tree["datasets"][0]["shape"], json::array({5}));
    EXPECT_FALSE(tree.contains("dims"));
    // Asked for, the 1-D dataset is a 5 x 1 x 1 volume.
    EXPECT_EQ(infoJson(dir / "residuals.h5", {"--dataset", "continuity"})["dims"], json::array({5, 1, 1}));
    // The Fluent case and its data: a 2-D unstructured room, rasterised.
    for (const char* file : {"cfd/fluent_room/room.cas.h5", "cfd/fluent_room/room.dat.h5"}) {
        SCOPED_TRACE(file);
        const json j = infoJson(test::sharedData(file));
        EXPECT_EQ(j["kind"], "volume");
        EXPECT_EQ(j["format"], "fluent-cff");
        EXPECT_EQ(j["array"], "SV_T");
        EXPECT_EQ(j["dims"][2], 2);
        EXPECT_EQ(j["arrays"].size(), 12u);
        EXPECT_NEAR(j["range"][0].get<double>(), 283.15, 0.01);  // K
        EXPECT_NEAR(j["range"][1].get<double>(), 288.0, 0.01);
    }
    // gprMax output is described as georadar; asked for a dataset, as the HDF5 volume it also is.
    const json bscan = infoJson(test::sharedData("gpr/gprmax_synthetic/cylinder_Bscan_2D.h5"), {"--dataset", "/rxs/rx1/Ex"});
    EXPECT_EQ(bscan["kind"], "volume");
    EXPECT_EQ(bscan["dataset"], "/rxs/rx1/Ex");
    EXPECT_EQ(bscan["dims"], json::array({64, 637, 1}));
    const json mesh = infoJson(test::sharedData("ifc/AC14-FZK-Haus.ifc"));
    EXPECT_EQ(mesh["kind"], "mesh");
    EXPECT_EQ(mesh["format"], "ifc");
    EXPECT_GT(mesh["parts"].get<int>(), 50);
    EXPECT_GT(mesh["triangles"].get<int>(), 30000);
    EXPECT_EQ(mesh["storeys"], json::array({"0. Erdgeschoss", "1. Dachgeschoss"}));
    EXPECT_EQ(mesh["bounds"].size(), 2u);

    ASSERT_EQ(test::runBauvox({"samples", dir.path().string()}).exitCode, 0);
    const json vdb = infoJson(dir / "ventilated-room" / "room_cfd.vdb");
    EXPECT_EQ(vdb["kind"], "volume");
    EXPECT_EQ(vdb["grid"], "air_velocity");
    ASSERT_EQ(vdb["grids"].size(), 2u);
    EXPECT_EQ(vdb["grids"][1]["name"], "temperature");
    EXPECT_EQ(vdb["grids"][1]["type"], "float");
    EXPECT_EQ(vdb["grids"][1]["index_bbox"][0].size(), 3u);
    EXPECT_GT(vdb["grids"][1]["active_voxels"].get<std::uint64_t>(), 1000u);
    const auto text = test::runBauvox({"info", (dir / "ventilated-room" / "room_cfd.vdb").string(), "--grid", "temperature"});
    EXPECT_EQ(text.exitCode, 0) << text.err;
    EXPECT_NE(text.out.find("scalar_type: float32"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("name:        temperature"), std::string::npos) << text.out;
}

TEST(InfoCommand, DescribesEveryGeoradarFileImportTakes) {
    // The real GSSI profile: its header and marks.
    const fs::path dzt = test::sharedData("gpr/gssi_single/FILE____032.DZT");
    const json profile = infoJson(dzt);
    EXPECT_EQ(profile["kind"], "gpr-profile");
    EXPECT_EQ(profile["format"], "dzt");
    EXPECT_EQ(profile["samples"], 512);
    EXPECT_EQ(profile["bits"], 16);
    EXPECT_EQ(profile["channels"], 1);
    EXPECT_EQ(profile["traces"], 1040);
    EXPECT_DOUBLE_EQ(profile["time_window_ns"].get<double>(), 48.0);
    EXPECT_DOUBLE_EQ(profile["relative_permittivity"].get<double>(), 6.0);
    EXPECT_NEAR(profile["velocity"].get<double>(), 0.1224, 1e-4);
    EXPECT_DOUBLE_EQ(profile["trace_spacing"].get<double>(), 0.02);
    EXPECT_NEAR(profile["length"].get<double>(), 20.78, 1e-9);
    EXPECT_EQ(profile["antennas"], json::array({"400MHz"}));
    EXPECT_EQ(profile["created"].get<std::string>().substr(0, 10), "2017-03-21");
    EXPECT_EQ(profile["marks"], 11);
    EXPECT_EQ(profile["mark_traces"][1], 100);
    const auto text = test::runBauvox({"info", dzt.string()});
    ASSERT_EQ(text.exitCode, 0) << text.err;
    EXPECT_NE(text.out.find("antennas:    [\"400MHz\"]"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("marks:       11"), std::string::npos) << text.out;

    // gprMax output: its receivers and components.
    const json bscan = infoJson(test::sharedData("gpr/gprmax_synthetic/cylinder_Bscan_2D.h5"));
    EXPECT_EQ(bscan["kind"], "gpr-profile");
    EXPECT_EQ(bscan["format"], "gprmax");
    EXPECT_EQ(bscan["version"], "4.0.0b0");
    EXPECT_EQ(bscan["iterations"], 637);
    EXPECT_NEAR(bscan["time_window_ns"].get<double>(), 3.005, 0.001);
    EXPECT_DOUBLE_EQ(bscan["trace_spacing"].get<double>(), 0.002);
    EXPECT_EQ(bscan["cells"], json::array({120, 105, 1}));
    ASSERT_EQ(bscan["receivers"].size(), 1u);
    EXPECT_EQ(bscan["receivers"][0]["name"], "rx1");
    EXPECT_EQ(bscan["receivers"][0]["components"], json::array({"Ex", "Ey", "Ez", "Hx", "Hy", "Hz"}));
    EXPECT_EQ(bscan["receivers"][0]["samples"], 637);
    EXPECT_EQ(bscan["receivers"][0]["traces"], 64);

    // A survey of two parallel runs of the real profile, 1 m apart: its lines and the grid that
    // `bauvox import` then makes, voxel for voxel the same.
    test::TempDir dir;
    const fs::path survey = test::writeFile(dir / "survey.json", R"({"bauvox_gpr_survey": 1, "name": "dune",
        "grid": {"along": 0.1, "across": 0.25, "depth": 0.05},
        "lines": [{"file": ")" + dzt.string() + R"(", "start": [0, 0], "end": [20.78, 0]},
                  {"file": ")" + dzt.string() + R"(", "start": [20.78, 1], "end": [0, 1]}]})");
    const json planned = infoJson(survey);
    EXPECT_EQ(planned["kind"], "gpr-survey");
    EXPECT_EQ(planned["name"], "dune");
    ASSERT_EQ(planned["lines"].size(), 2u);
    EXPECT_EQ(planned["lines"][1]["traces"], 1040);
    EXPECT_EQ(planned["lines"][1]["start"], json::array({20.78, 1.0, 0.0}));
    EXPECT_DOUBLE_EQ(planned["line_spacing"].get<double>(), 1.0);
    EXPECT_NEAR(planned["velocity"].get<double>(), 0.1224, 1e-4) << "from the files' permittivity";
    EXPECT_EQ(planned["dims"][1], 5) << "1 m across at 0.25 m";
    const auto imported = test::runBauvox({"import", survey.string(), "-o", (dir / "dune.vdb").string()});
    ASSERT_EQ(imported.exitCode, 0) << imported.err;
    const json built = infoJson(dir / "dune.vdb");
    EXPECT_EQ(built["dims"], planned["dims"]);
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(built["spacing"][a].get<double>(), planned["spacing"][a].get<double>(), 1e-12);
        EXPECT_NEAR(built["origin"][a].get<double>(), planned["origin"][a].get<double>(), 1e-9);
    }
}

TEST(InfoCommand, DescribesASurveyInTwoDirectionsWithTracksAndCoverage) {
    // The real profile as two lines along x (the first a recorded track) and two along y: the
    // info names each line's direction and track, and the coverage import reports.
    const std::string dzt = test::sharedData("gpr/gssi_single/FILE____032.DZT").string();
    test::TempDir dir;
    test::writeFile(dir / "track.csv", "distance,x,y\n0,0,0\n20.78,20.78,0\n");
    const fs::path survey = test::writeFile(dir / "survey.json", R"({"bauvox_gpr_survey": 1, "velocity": 0.1, "combine": "along",
        "grid": {"along": 0.1, "across": 0.1, "depth": 0.05},
        "lines": [{"file": ")" + dzt + R"(", "track": "track.csv"},
                  {"file": ")" + dzt + R"(", "start": [20.78, 1], "end": [0, 1]},
                  {"file": ")" + dzt + R"(", "start": [5, 10.78], "end": [5, -10]},
                  {"file": ")" + dzt + R"(", "start": [10, -10], "end": [10, 10.78]}]})");
    const json planned = infoJson(survey);
    EXPECT_EQ(planned["line_sets"], json({{"along", 2}, {"across", 2}}));
    EXPECT_EQ(planned["combine"], "along");
    EXPECT_EQ(planned["lines"][0]["set"], "along");
    EXPECT_EQ(planned["lines"][0]["track"], (dir / "track.csv").string());
    EXPECT_EQ(planned["lines"][0]["track_marks"], 2);
    EXPECT_EQ(planned["lines"][0]["end"], json::array({20.78, 0.0, 0.0}));
    EXPECT_EQ(planned["lines"][1]["track"], nullptr);
    EXPECT_EQ(planned["lines"][2]["set"], "across");
    EXPECT_DOUBLE_EQ(planned["across_line_spacing"].get<double>(), 5.0);
    EXPECT_EQ(planned["dims"][0], 208);
    EXPECT_EQ(planned["dims"][1], 208);
    // The x lines reach y 0..1 (11 rows of 208), the y lines x 5..10 (51 columns of 208).
    const json& coverage = planned["coverage"];
    EXPECT_EQ(coverage["columns"], 208 * 208);
    EXPECT_DOUBLE_EQ(coverage["along"].get<double>(), 11.0 * 208.0 / (208.0 * 208.0));
    EXPECT_DOUBLE_EQ(coverage["across"].get<double>(), 51.0 * 208.0 / (208.0 * 208.0));
    EXPECT_DOUBLE_EQ(coverage["both"].get<double>(), 11.0 * 51.0 / (208.0 * 208.0));
    EXPECT_DOUBLE_EQ(coverage["used"].get<double>(), coverage["along"].get<double>()) << "combine along";
    const auto imported = test::runBauvox({"import", survey.string(), "-o", (dir / "grid.vdb").string()});
    ASSERT_EQ(imported.exitCode, 0) << imported.err;
    EXPECT_NE(imported.err.find("lines: 2 along, 2 across (combine along); columns reached: along 5.3 %, across 24.5 %, both 1.3 % of 43264"),
              std::string::npos)
        << imported.err;
    EXPECT_EQ(infoJson(dir / "grid.vdb")["dims"], planned["dims"]);
}

TEST(ErrorMessages, FileContentIsEscapedOnTheWayToStderr) {
    // A volume whose grid name is then damaged into control bytes and broken UTF-8 of the same
    // length: OpenVDB reads the file, and every message that quotes the name escapes it.
    test::TempDir dir;
    const fs::path good = dir / "damaged.vdb";
    ASSERT_EQ(test::runBauvox({"import", test::sharedData("volume/headsq/quarter.nhdr").string(), "--name", "GRIDNAME", "-o", good.string()})
                  .exitCode,
              0);
    std::string bytes = test::readFile(good);
    const std::string damaged("\x1b[2J\x07\xff\xfe\x01", 8);
    int replaced = 0;
    for (std::size_t at = bytes.find("GRIDNAME"); at != std::string::npos; at = bytes.find("GRIDNAME", at + 8), ++replaced) {
        bytes.replace(at, 8, damaged);
    }
    ASSERT_GT(replaced, 0);
    test::writeFile(good, bytes);
    const std::string shown = R"(\x1B[2J\x07\xFF\xFE\x01)";

    const auto missing = test::runBauvox({"info", good.string(), "--grid", "temperature"});
    EXPECT_EQ(missing.exitCode, 1);
    EXPECT_NE(missing.err.find("no grid named \"temperature\" (grids: " + shown + ")"), std::string::npos) << missing.err;
    EXPECT_EQ(missing.err.find('\x1b'), std::string::npos) << "no terminal escape reaches stderr";
    EXPECT_EQ(missing.err.find('\xff'), std::string::npos) << "stderr stays valid UTF-8";

    // Asked for by its damaged name, the grid is read.
    const auto asked = test::runBauvox({"info", good.string(), "--grid", damaged});
    EXPECT_EQ(asked.exitCode, 0) << asked.err;
    // The description itself: JSON stays valid (bytes that are not UTF-8 replaced), the text
    // form shows the escapes.
    const auto description = test::runBauvox({"info", good.string(), "--json"});
    ASSERT_EQ(description.exitCode, 0) << description.err;
    EXPECT_TRUE(json::accept(description.out)) << description.out;
    const auto text = test::runBauvox({"info", good.string()});
    ASSERT_EQ(text.exitCode, 0) << text.err;
    EXPECT_NE(text.out.find("grid:        " + shown), std::string::npos) << text.out;
    EXPECT_EQ(text.out.find('\x1b'), std::string::npos);

    // A text header key made of control bytes, through a reader's own message.
    const fs::path nrrd = test::writeFile(dir / "bad.nrrd", std::string("NRRD0004\n\x1b]0;owned\x07: 3\n\x1b]0;owned\x07: 3\n\n"));
    const auto header = test::runBauvox({"info", nrrd.string()});
    EXPECT_EQ(header.exitCode, 1);
    EXPECT_NE(header.err.find("field \"\\x1B]0;owned\\x07\" appears twice"), std::string::npos) << header.err;
    EXPECT_EQ(header.err.find('\x1b'), std::string::npos) << header.err;
    EXPECT_EQ(header.err.find('\x07'), std::string::npos) << header.err;
}

TEST(ImportCommand, ConvertsEveryRealFileToVdbAndH5WithTheSameContent) {
    test::TempDir dir;
    for (const Expected& e : kRealFiles) {
        SCOPED_TRACE(e.file);
        const json original = infoJson(test::sharedData(e.file));
        for (const char* ext : {".vdb", ".h5"}) {
            const fs::path out = dir / (fs::path(e.file).stem().string() + ext);
            const auto r = test::runBauvox({"import", test::sharedData(e.file).string(), "-o", out.string()});
            ASSERT_EQ(r.exitCode, 0) << r.err;
            EXPECT_NE(r.out.find(out.string()), std::string::npos) << "prints the output path";
            EXPECT_NE(r.err.find("bauvox: imported"), std::string::npos) << r.err;
            const json back = infoJson(out);
            EXPECT_EQ(back["format"], std::string(ext).substr(1) == "h5" ? "hdf5" : "vdb");
            for (const char* key : {"dims", "spacing", "origin", "scalar_type", "range", "timesteps"}) {
                EXPECT_EQ(back[key], original[key]) << key << " " << ext;
            }
        }
    }
    // A chosen array and a chosen time step; the name is given.
    const fs::path w = dir / "w.vdb";
    const auto r = test::runBauvox({"import", test::sharedData("cfd/kitchen.vtk").string(), "--array", "velocity[2]", "--time", "0",
                                    "--name", "vertical_velocity", "-o", w.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(infoJson(w)["grid"], "vertical_velocity");
}

TEST(ImportCommand, ErrorsSayWhatIsWrong) {
    test::TempDir dir;
    std::ofstream(dir / "random.nrrd") << "\x01\x02 random bytes";
    std::ofstream(dir / "empty.vti");
    const struct {
        std::vector<std::string> args;
        int exitCode;
        std::string message;
    } cases[] = {
        {{"import", (dir / "random.nrrd").string(), "-o", (dir / "x.vdb").string()}, 1,
         "bauvox: error: " + (dir / "random.nrrd").string() + ": not a valid NRRD file"},
        {{"import", (dir / "empty.vti").string(), "-o", (dir / "x.vdb").string()}, 1,
         "bauvox: error: " + (dir / "empty.vti").string() + ": file is empty"},
        {{"import", (dir / "nope.h5").string(), "-o", (dir / "x.vdb").string()}, 1,
         "bauvox: error: " + (dir / "nope.h5").string() + ": no such file"},
        {{"import", test::sharedData("volume/hdf5/PMA_1x1x1.h5").string(), "--dataset", "/missing", "-o", (dir / "x.vdb").string()}, 1,
         "no dataset /missing (datasets: /data)"},
        {{"import", test::sharedData("volume/hdf5/PMA_1x1x1.h5").string(), "--grid", "data", "-o", (dir / "x.vdb").string()}, 2,
         "--grid does not apply to HDF5 files; they take --dataset"},
        {{"import", test::sharedData("volume/headsq/quarter.nhdr").string(), "--array", "a", "-o", (dir / "x.vdb").string()}, 2,
         "NRRD files hold one volume; --array does not apply"},
        {{"import", test::sharedData("volume/headsq/quarter.nhdr").string(), "-o", (dir / "x.png").string()}, 2,
         "the output must end in .vdb or .h5"},
        {{"import", test::sharedData("volume/headsq/quarter.nhdr").string(), "--time", "-1", "-o", (dir / "x.vdb").string()}, 2,
         "--time wants a time step number"},
        {{"import", test::sharedData("volume/headsq/quarter.nhdr").string()}, 2, "missing -o"},
        {{"info", (dir / "notes.txt").string()}, 1, "no such file"},
        {{"info", test::sharedData("volume/vtk/ironProt.vtk").string(), "--grid", "g", "--array", "a"}, 2,
         "give only one of --dataset, --grid and --array"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.args[1]);
        const auto r = test::runBauvox(c.args);
        EXPECT_EQ(r.exitCode, c.exitCode) << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
        EXPECT_EQ(r.err.find("HDF5-DIAG"), std::string::npos) << "HDF5's own error printing is silenced";
    }
    EXPECT_FALSE(fs::exists(dir / "x.vdb"));
}

TEST(ImportCommand, AnImportedCfdVolumeRendersInsideAScene) {
    test::TempDir dir;
    const auto r = test::runBauvox({"import", test::sharedData("cfd/office.binary.vtk").string(), "-o", (dir / "office.vdb").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // A floor slab under the 4.5 x 4.5 x 2.5 m office, and the pressure field's maximum along each ray.
    std::ofstream(dir / "floor.obj") << "v 0 0 0\nv 4.5 0 0\nv 4.5 4.5 0\nv 0 4.5 0\nf 1 2 3\nf 1 3 4\n";
    const auto scene = [&](bool withVolume) {
        json s = {{"bauvox_scene", 1},
                  {"model", {{"file", "floor.obj"}}},
                  {"camera", {{"position", {-3.0, -4.0, 5.0}}, {"target", {2.25, 2.25, 1.0}}}},
                  {"render", {{"size", {96, 72}}, {"background", {1, 1, 1}}}}};
        s["volumes"] = json::array();
        if (withVolume) {
            s["volumes"].push_back({{"name", "pressure"}, {"file", "office.vdb"}, {"mode", "maximum"},
                                    {"transfer_function", {{"preset", "cool-warm"}, {"opacity", {{0.0, 0.8}, {1.0, 0.8}}}}}});
        }
        return s.dump();
    };
    std::ofstream(dir / "with.json") << scene(true);
    std::ofstream(dir / "without.json") << scene(false);
    for (const char* name : {"with", "without"}) {
        const auto render = test::runBauvox({"render", (dir / (std::string(name) + ".json")).string(), "-o",
                                             (dir / (std::string(name) + ".png")).string(), "--reference"});
        ASSERT_EQ(render.exitCode, 0) << render.err;
    }
    const Image with = readPng(dir / "with.png"), without = readPng(dir / "without.png");
    EXPECT_GT(test::distinctColours(with), 200u);
    // The volume covers the middle of the picture: there it is coloured (cool-warm), while the
    // picture without it shows the grey floor or the white background.
    const test::ImageDifference d = test::compareImages(with, without);
    EXPECT_GT(d.meanAbs, 10.0);
    const auto saturation = [](const Image& image, int x, int y) {
        const std::uint8_t* p = image.pixel(x, y);
        return std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
    };
    EXPECT_GT(saturation(with, 48, 36), 60);
    EXPECT_LT(saturation(without, 48, 36), 5);
}

TEST(InfoCommand, DescribesIfcModelsWithSchemaUnitsClassesAndRooms) {
    const json house = infoJson(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc"));
    EXPECT_EQ(house["kind"], "mesh");
    EXPECT_EQ(house["format"], "ifc");
    EXPECT_EQ(house["schema"], "IFC4");
    EXPECT_EQ(house["length_unit"], "MILLIMETRE");
    EXPECT_DOUBLE_EQ(house["metres_per_unit"].get<double>(), 0.001);
    EXPECT_EQ(house["classes"]["IfcWallStandardCase"], 4);
    int sum = 0;
    for (const auto& [type, n] : house["classes"].items()) sum += n.get<int>();
    EXPECT_EQ(sum, house["parts"].get<int>());
    EXPECT_EQ(house["failed_products"], 0);
    EXPECT_EQ(house["georeference"]["true_north_deg"], 0.0);
    EXPECT_TRUE(house["georeference"]["latitude"].is_null());
    EXPECT_TRUE(house["georeference"]["map_conversion"].is_null());

    const json office = infoJson(test::sharedData("ifc/Office_A_20110811.ifc"));
    EXPECT_EQ(office["schema"], "IFC2X3");
    EXPECT_NEAR(office["georeference"]["latitude"].get<double>(), 42.358429, 1e-6);
    EXPECT_NEAR(office["georeference"]["longitude"].get<double>(), -71.059776, 1e-6);
    EXPECT_EQ(office["storeys"], json::array({"Level 1", "Level 2", "Roof"}));
    ASSERT_EQ(office["spaces"].size(), 99u);
    EXPECT_EQ(office["classes"]["IfcSpace"], 99);
    bool openOffice = false;
    for (const json& s : office["spaces"]) {
        EXPECT_FALSE(s["storey"].get<std::string>().empty());
        ASSERT_EQ(s["bounds"].size(), 2u);
        openOffice = openOffice || (s["name"] == "203" && s["long_name"] == "OPEN OFFICE" && s["storey"] == "Level 2");
    }
    EXPECT_TRUE(openOffice);
}

TEST(InfoCommand, BrokenIfcFilesFailWithTheFileAndTheReason) {
    test::TempDir dir;
    const std::string house = test::readFile(test::sharedData("ifc/IfcOpenHouse_IFC4.ifc"));
    const fs::path half = test::writeFile(dir / "half.ifc", house.substr(0, house.size() / 2));
    const auto r = test::runBauvox({"info", half.string(), "--json"});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("bauvox: error: " + half.string() + ": truncated"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
}

TEST(InfoImportCommand, APointCloudIsResampledOverARoomOfARealIfcModel) {
    // buildingSMART's office (Revit, IFC2x3, 99 rooms): a scan in building coordinates filling
    // one room's box and more; --room grids exactly that room's box.
    const fs::path model = test::sharedData("ifc/Office_A_20110811.ifc");
    const json info = infoJson(model);
    ASSERT_GT(info["spaces"].size(), 10u);
    json room;
    for (const json& s : info["spaces"]) {
        const auto same = std::count_if(info["spaces"].begin(), info["spaces"].end(), [&](const json& t) { return t["name"] == s["name"]; });
        if (same == 1 && !s["bounds"].is_null()) {
            room = s;
            break;
        }
    }
    ASSERT_FALSE(room.is_null()) << "a room with a unique number";
    const auto corner = [&](int c) {
        return glm::dvec3(room["bounds"][c][0].get<double>(), room["bounds"][c][1].get<double>(), room["bounds"][c][2].get<double>());
    };
    const glm::dvec3 lo = corner(0), hi = corner(1);
    test::TempDir dir;
    {
        std::ofstream xyz(dir / "scan.xyz");
        xyz.precision(10);
        // Points 0.2 m apart over the room's box grown by a metre, valued by their height.
        for (double z = lo.z - 1.0; z <= hi.z + 1.0; z += 0.2)
            for (double y = lo.y - 1.0; y <= hi.y + 1.0; y += 0.2)
                for (double x = lo.x - 1.0; x <= hi.x + 1.0; x += 0.2) xyz << x << ' ' << y << ' ' << z << ' ' << z << '\n';
    }
    const auto r = test::runBauvox({"import", (dir / "scan.xyz").string(), "--columns", "x,y,z,height", "--voxel-size", "0.25",
                                    "--room", room["name"].get<std::string>(), "--model", model.string(), "-o", (dir / "room.vdb").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("grid box: room \"" + room["name"].get<std::string>() + "\""), std::string::npos) << r.err;
    const json volume = infoJson(dir / "room.vdb");
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(volume["origin"][k].get<double>(), lo[k], 1e-6) << "the grid starts at the room's corner";
        const double last = volume["origin"][k].get<double>() + 0.25 * (volume["dims"][k].get<double>() - 1.0);
        EXPECT_GE(last, hi[k] - 1e-6);
        EXPECT_LT(last, hi[k] + 0.25) << "and ends at its far corner";
    }

    // Mistakes: a room that is not there (the message lists rooms), --room without a model, a
    // box on a regular volume, two boxes.
    const auto missing = test::runBauvox({"import", (dir / "scan.xyz").string(), "--columns", "x,y,z,height", "--room", "no such room",
                                          "--model", model.string(), "-o", (dir / "x.vdb").string()});
    EXPECT_EQ(missing.exitCode, 1);
    EXPECT_NE(missing.err.find("has no room \"no such room\"; its rooms: "), std::string::npos) << missing.err;
    EXPECT_NE(missing.err.find("Office_A_20110811.ifc"), std::string::npos) << missing.err;
    const auto noModel = test::runBauvox({"import", (dir / "scan.xyz").string(), "--room", "1", "-o", (dir / "x.vdb").string()});
    EXPECT_NE(noModel.exitCode, 0);
    EXPECT_NE(noModel.err.find("--model"), std::string::npos) << noModel.err;
    const auto regular = test::runBauvox({"import", (dir / "room.vdb").string(), "--box", "0,0,0,1,1,1", "-o", (dir / "x.vdb").string()});
    EXPECT_NE(regular.exitCode, 0);
    EXPECT_NE(regular.err.find("already a regular grid"), std::string::npos) << regular.err;
    const auto inverted = test::runBauvox({"import", (dir / "scan.xyz").string(), "--box", "0,0,0,1,-1,1", "-o", (dir / "x.vdb").string()});
    EXPECT_NE(inverted.exitCode, 0);
    EXPECT_NE(inverted.err.find("below its X1,Y1,Z1"), std::string::npos) << inverted.err;
    EXPECT_FALSE(fs::exists(dir / "x.vdb"));
}
