#include <gtest/gtest.h>

#include "ImporterTestSupport.hpp"
#include "TestSupport.hpp"
#include "bauvox/importers/VolumeReader.hpp"
#include "bauvox/importers/VolumeWriter.hpp"

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

TEST(VolumeImporter, SignatureWinsOverTheExtension) {
    test::TempDir dir;
    // A NRRD file named .vtk, a legacy VTK file named .raw: read by what they are.
    test::writeFile(dir / "really-nrrd.vtk", "NRRD0004\ntype: uchar\ndimension: 1\nsizes: 3\nencoding: ascii\n\n1 2 3");
    EXPECT_EQ(findVolumeImporter(dir / "really-nrrd.vtk")->format(), "nrrd");
    EXPECT_EQ(readVolume(dir / "really-nrrd.vtk")->values<std::uint8_t>()[2], 3);
    test::writeFile(dir / "vtk.raw", "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 1\nPOINT_DATA 2\nSCALARS s float\n4 5\n");
    EXPECT_EQ(findVolumeImporter(dir / "vtk.raw")->format(), "vtk");
    EXPECT_EQ(readVolume(dir / "vtk.raw")->values<float>()[1], 5.0f);
}

TEST(VolumeImporter, EachFormatIsRecognisedAndUnknownFilesAreNot) {
    const std::vector<std::pair<std::string, std::string>> files{
        {"volume/headsq/quarter.nhdr", "nrrd"}, {"volume/metaimage/HeadMRVolume.mhd", "metaimage"},
        {"volume/vtk/ironProt.vtk", "vtk"},     {"volume/vtk/hydrogen.vti", "vti"},
        {"volume/hdf5/PMA_1x1x1.h5", "hdf5"},   {"cfd/kitchen.vtk", "vtk"},
        {"cfd/office.binary.vtk", "vtk"},       {"cfd/fluent_room/room.dat.h5", "fluent-cff"},
        {"cfd/fluent_room/room.cas.h5", "fluent-cff"}, {"gpr/gprmax_synthetic/cylinder_Bscan_2D.h5", "hdf5"},
    };
    for (const auto& [file, format] : files) {
        const VolumeImporter* importer = findVolumeImporter(test::sharedData(file));
        ASSERT_NE(importer, nullptr) << file;
        EXPECT_EQ(importer->format(), format) << file;
    }
    EXPECT_EQ(findVolumeImporter(test::sharedData("ifc/duplex.ifc")), nullptr);
    test::TempDir dir;
    test::writeFile(dir / "notes.txt", "hello");
    test::expectFileError([&] { readVolume(dir / "notes.txt"); }, dir / "notes.txt", "unsupported volume format \".txt\" (supported: .vdb, .h5");
    test::expectFileError([&] { readVolume(dir / "absent.nrrd"); }, dir / "absent.nrrd", "no such file");
    test::expectFileError([&] { readVolume(dir.path()); }, dir.path(), "is a directory");
}

TEST(VolumeImporter, SelectionsAndTimeStepsThatDoNotApplyAreErrors) {
    const fs::path nrrd = test::sharedData("volume/headsq/quarter.nhdr");
    test::expectFileError([&] { readVolume(nrrd, {.grid = "x", .timeStep = std::nullopt, .progress = {}}); }, nrrd,
                          "holds one volume; there is nothing named \"x\" to choose");
    test::expectFileError([&] { readVolume(nrrd, {.grid = "", .timeStep = 1, .progress = {}}); }, nrrd,
                          "has one time step; step 1 does not exist");
    EXPECT_EQ(readVolume(nrrd, {.grid = "", .timeStep = 0, .progress = {}})->dims()[2], 93u);
}

TEST(VolumeImporter, ProgressReachesTheEndAndCancelStops) {
    const fs::path vti = test::sharedData("volume/vtk/hydrogen.vti");
    double last = -1.0;
    bool monotonic = true;
    readVolume(vti, {.grid = "", .timeStep = std::nullopt, .progress = [&](double f, std::string_view) {
                         monotonic = monotonic && f >= last;
                         last = f;
                         return true;
                     }});
    EXPECT_TRUE(monotonic);
    EXPECT_EQ(last, 1.0);
    for (const char* file : {"volume/headsq/quarter.nhdr", "cfd/kitchen.vtk", "volume/hdf5/PMA_1x1x1.h5"}) {
        SCOPED_TRACE(file);
        EXPECT_THROW(readVolume(test::sharedData(file), {.grid = "", .timeStep = std::nullopt,
                                                         .progress = [](double f, std::string_view) { return f < 0.2; }}),
                     Cancelled);
    }
}

TEST(VolumeImporter, EveryRealFileSurvivesARoundTripThroughBothOutputs) {
    test::TempDir dir;
    for (const char* file : {"volume/headsq/quarter.nhdr", "volume/metaimage/HeadMRVolume.mhd", "volume/vtk/ironProt.vtk",
                             "volume/vtk/hydrogen.vti", "volume/hdf5/PMA_1x1x1.h5", "cfd/kitchen.vtk", "cfd/office.binary.vtk",
                             "cfd/fluent_room/room.dat.h5"}) {
        SCOPED_TRACE(file);
        const auto original = readVolume(test::sharedData(file));
        const Volume* list[] = {original.get()};
        for (const char* ext : {".vdb", ".h5"}) {
            const fs::path out = dir / (original->name() + ext);
            writeVolumes(out, list, file);
            const auto back = readVolume(out);
            EXPECT_EQ(back->dims(), original->dims());
            EXPECT_EQ(back->scalarType(), original->scalarType());
            EXPECT_EQ(back->spacing(), original->spacing());
            EXPECT_EQ(back->origin(), original->origin());
            ASSERT_EQ(back->bytes().size(), original->bytes().size());
            EXPECT_EQ(std::memcmp(back->bytes().data(), original->bytes().data(), original->bytes().size()), 0) << ext;
        }
    }
    const Volume v({1, 1, 1}, ScalarType::UInt8);
    const Volume* list[] = {&v};
    test::expectFileError([&] { writeVolumes(dir / "x.png", list); }, dir / "x.png", "cannot write volumes as \".png\"");
}
