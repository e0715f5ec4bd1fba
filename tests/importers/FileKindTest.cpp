#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "TestSupport.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/FileKind.hpp"

using namespace bauvox;
using namespace bauvox::importers;
namespace fs = std::filesystem;

namespace {

std::string errorOf(const fs::path& file) {
    try {
        fileKindOf(file);
    } catch (const FileError& e) {
        return e.what();
    }
    return "no error";
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
    return std::find(list.begin(), list.end(), item) != list.end();
}

}  // namespace

TEST(FileKind, EveryRealFileIsClassifiedOnce) {
    const struct {
        const char* file;
        FileKindId kind;
        FileUse use;
    } cases[] = {
        {"gpr/gssi_single/FILE____032.DZT", FileKindId::Dzt, FileUse::Measurement},
        {"gpr/gprmax_synthetic/cylinder_Bscan_2D.h5", FileKindId::GprMax, FileUse::Measurement},
        {"volume/hdf5/PMA_1x1x1.h5", FileKindId::Volume, FileUse::Volume},
        {"volume/headsq/quarter.nhdr", FileKindId::Volume, FileUse::Volume},
        {"volume/vtk/hydrogen.vti", FileKindId::Volume, FileUse::Volume},
        {"cfd/fluent_room/room.cas.h5", FileKindId::Volume, FileUse::Volume},
        {"cfd/openfoam_hotroom", FileKindId::Volume, FileUse::Volume},  // a case folder, claimed by the OpenFOAM importer
        {"cfd/office.binary.vtk", FileKindId::Volume, FileUse::Volume},
        {"pointcloud/bunny.pcd", FileKindId::PointCloud, FileUse::Measurement},
        {"pointcloud/simple.las", FileKindId::PointCloud, FileUse::Measurement},
        {"pointcloud/bunny.ply", FileKindId::PlyMesh, FileUse::BuildingModel},
        {"ifc/AC14-FZK-Haus.ifc", FileKindId::BuildingModel, FileUse::BuildingModel},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.file);
        const FileKind& kind = fileKindOf(test::sharedData(c.file));
        EXPECT_EQ(kind.id, c.kind);
        EXPECT_EQ(kind.primaryUse, c.use);
        EXPECT_TRUE(kind.allows(c.use));
    }
    // Files with two uses: gprMax output is also an HDF5 volume, a PLY mesh's vertices are points.
    EXPECT_TRUE(fileKindOf(test::sharedData("gpr/gprmax_synthetic/cylinder_Bscan_2D.h5")).allows(FileUse::Volume));
    EXPECT_TRUE(fileKindOf(test::sharedData("pointcloud/bunny.ply")).allows(FileUse::Measurement));
    EXPECT_FALSE(fileKindOf(test::sharedData("ifc/AC14-FZK-Haus.ifc")).allows(FileUse::Volume));
    EXPECT_FALSE(fileKindOf(test::sharedData("gpr/gssi_single/FILE____032.DZT")).allows(FileUse::Volume));
}

TEST(FileKind, ContentDecidesWhereExtensionsAreShared) {
    test::TempDir dir;
    // PLY: faces make a model, none (or zero faces) a point cloud.
    const std::string vertices = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
    test::writeFile(dir / "points.ply", vertices + "end_header\n0 0 0\n1 0 0\n0 1 0\n");
    test::writeFile(dir / "nofaces.ply", vertices + "element face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
    test::writeFile(dir / "triangle.ply", vertices + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    EXPECT_EQ(fileKindOf(dir / "points.ply").id, FileKindId::PointCloud);
    EXPECT_EQ(fileKindOf(dir / "nofaces.ply").id, FileKindId::PointCloud);
    EXPECT_EQ(fileKindOf(dir / "triangle.ply").id, FileKindId::PlyMesh);
    // JSON: a survey by its key; a raw sidecar by its own; anything else is nothing bauvox reads.
    test::writeFile(dir / "survey.json", R"({"bauvox_gpr_survey": 1, "lines": []})");
    test::writeFile(dir / "notes.json", R"({"author": "me"})");
    EXPECT_EQ(fileKindOf(dir / "survey.json").id, FileKindId::GprSurvey);
    EXPECT_EQ(classifyFile(dir / "notes.json"), nullptr);
    // A DZT is told by its extension, in any case.
    test::writeFile(dir / "LINE.dzt", std::string(2048, '\0'));
    EXPECT_EQ(fileKindOf(dir / "LINE.dzt").id, FileKindId::Dzt);
}

TEST(FileKind, UnreadableFilesAreErrorsNamingTheFile) {
    test::TempDir dir;
    EXPECT_EQ(errorOf(dir / "missing.vdb"), (dir / "missing.vdb").string() + ": no such file");
    test::writeFile(dir / "empty.pcd", "");
    EXPECT_EQ(errorOf(dir / "empty.pcd"), (dir / "empty.pcd").string() + ": file is empty");
    EXPECT_EQ(errorOf(dir.path()), dir.path().string() + ": is a folder, not a file bauvox reads");
    test::writeFile(dir / "random.nrrd", "\x01\x02 random bytes");
    EXPECT_NE(errorOf(dir / "random.nrrd").find("not a valid NRRD file"), std::string::npos) << "the extension's claim is checked";
    test::writeFile(dir / "letter.docx", "PK\x03\x04");
    const std::string unknown = errorOf(dir / "letter.docx");
    EXPECT_EQ(unknown.rfind((dir / "letter.docx").string() + ": not a file bauvox reads (volumes: .vdb", 0), 0u) << unknown;
    EXPECT_NE(unknown.find(".dzt"), std::string::npos) << unknown;
}

TEST(FileKind, TheRegistryListsEveryKindWithItsExtensions) {
    for (const FileKind& kind : fileKinds()) {
        SCOPED_TRACE(std::string(kind.name));
        EXPECT_EQ(fileKind(kind.id).name, kind.name);
        EXPECT_TRUE(kind.allows(kind.primaryUse));
        const auto extensions = kind.extensions();
        EXPECT_FALSE(extensions.empty());
        for (const std::string& ext : extensions) EXPECT_TRUE(ext.size() > 1 && ext[0] == '.') << ext;
    }
    const auto measurements = extensionsFor(FileUse::Measurement);
    for (const char* ext : {".dzt", ".json", ".out", ".pcd", ".ply", ".las", ".xyz"}) EXPECT_TRUE(contains(measurements, ext)) << ext;
    EXPECT_FALSE(contains(measurements, ".vdb"));
    const auto volumes = extensionsFor(FileUse::Volume);
    for (const char* ext : {".vdb", ".h5", ".nrrd", ".mhd", ".vtk", ".vti", ".raw"}) EXPECT_TRUE(contains(volumes, ext)) << ext;
    EXPECT_FALSE(contains(volumes, ".dzt"));
    const auto models = extensionsFor(FileUse::BuildingModel);
    for (const char* ext : {".ifc", ".obj", ".gltf", ".glb", ".stl", ".ply"}) EXPECT_TRUE(contains(models, ext)) << ext;
    EXPECT_EQ(std::count(models.begin(), models.end(), ".ply"), 1) << "each extension once";
}
