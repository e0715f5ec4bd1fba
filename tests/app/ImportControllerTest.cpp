// The viewer's loading and importing without a window: ImportController on a SceneDocument.

#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QStringList>
#include <QTest>

#include <filesystem>

#include "DamagedFiles.hpp"
#include "TestSupport.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/samples/Samples.hpp"
#include "viewer/ImportController.hpp"
#include "viewer/SceneDocument.hpp"

using namespace bauvox;
using namespace bauvox::app;
namespace fs = std::filesystem;

namespace {

/// A document and its controller, with errors collected instead of shown.
struct Loader {
    SceneDocument document;
    ImportController controller{document};
    QStringList errors;

    Loader() {
        controller.setErrorReporter([this](const QString& title, const QString& message) { errors << title + ": " + message; });
    }
    /// Waits until nothing runs and nothing waits to be loaded.
    bool finish() { return QTest::qWaitFor([&] { return !controller.isBusy(); }, 120000); }
};

}  // namespace

TEST(ImportController, OpensASceneAndLoadsItsFilesInTheBackground) {
    test::TempDir dir;
    const fs::path scene = samples::ventilated_room::write(dir.path());
    Loader loader;
    QSignalSpy idle(&loader.controller, &ImportController::idle);
    ASSERT_TRUE(loader.controller.openScene(scene));
    EXPECT_TRUE(loader.controller.isBusy()) << "the files load on a worker";
    ASSERT_TRUE(loader.finish());
    EXPECT_TRUE(loader.errors.isEmpty()) << loader.errors.join("\n").toStdString();
    EXPECT_TRUE(loader.document.missingVolumes().empty());
    ASSERT_TRUE(loader.document.mesh());
    ASSERT_TRUE(loader.document.layerVolume(0));
    EXPECT_EQ(loader.document.layerVolume(0)->dims(), samples::ventilated_room::airVelocity().dims());
    EXPECT_TRUE(QTest::qWaitFor([&] { return idle.count() > 0; }, 5000)) << "idle is signalled";

    // An unreadable scene file changes nothing and says why.
    const fs::path broken = test::writeFile(dir / "broken.json", "{\"camera\": ");
    EXPECT_FALSE(loader.controller.openScene(broken));
    ASSERT_EQ(loader.errors.size(), 1);
    EXPECT_TRUE(loader.errors[0].startsWith("Open scene: " + QString::fromStdString(broken.string()))) << loader.errors[0].toStdString();
    EXPECT_EQ(loader.document.filePath(), fs::absolute(scene).lexically_normal());
}

TEST(ImportController, ImportsARealGeoradarProfileThroughTheMeasurementPath) {
    test::TempDir dir;
    Loader loader;
    QSignalSpy imported(&loader.controller, &ImportController::layerImported);
    ImportRequest request;
    request.kind = ImportRequest::Kind::Measurement;
    request.file = test::sharedData("gpr/gssi_single/FILE____032.DZT");
    request.layerName = "dune/profile";  // '/' cannot be a grid name: stored as '_'
    request.output = dir / "dune.vdb";
    loader.controller.startImport(request);
    ASSERT_TRUE(loader.finish());
    ASSERT_TRUE(loader.errors.isEmpty()) << loader.errors.join("\n").toStdString();
    ASSERT_EQ(imported.count(), 1);
    EXPECT_EQ(imported[0][0].value<std::size_t>(), 0u);
    EXPECT_TRUE(imported[0][1].toString().contains(QStringLiteral("georadar: 1 line(s), velocity 0.1224 m/ns"))) << imported[0][1].toString().toStdString();
    ASSERT_EQ(loader.document.scene().volumes.size(), 1u);
    const VolumeLayer& layer = loader.document.scene().volumes[0];
    EXPECT_EQ(layer.name, "dune/profile");
    EXPECT_EQ(layer.file, dir / "dune.vdb");
    EXPECT_EQ(layer.grid, "dune_profile") << "the layer names the grid as it was written";
    ASSERT_TRUE(fs::exists(dir / "dune.vdb"));
    ASSERT_TRUE(loader.document.layerVolume(0));
    EXPECT_EQ(loader.document.layerVolume(0)->dims()[0], 1040u);
}

TEST(ImportController, ImportErrorsAreReportedWithTheFile) {
    test::TempDir dir;
    Loader loader;
    ImportRequest volume;
    volume.kind = ImportRequest::Kind::Volume;
    volume.file = dir / "missing.nrrd";
    volume.layerName = "missing";
    loader.controller.startImport(volume);
    ImportRequest model;
    model.kind = ImportRequest::Kind::BuildingModel;
    model.file = test::writeFile(dir / "empty.obj", "# nothing\n");
    loader.controller.startImport(model);
    ASSERT_TRUE(loader.finish());
    ASSERT_EQ(loader.errors.size(), 2) << loader.errors.join("\n").toStdString();
    loader.errors.sort();
    EXPECT_TRUE(loader.errors[0].startsWith("Import volume: " + QString::fromStdString((dir / "missing.nrrd").string()) + ": no such file"))
        << loader.errors[0].toStdString();
    EXPECT_TRUE(loader.errors[1].startsWith("Load building model: " + QString::fromStdString((dir / "empty.obj").string())))
        << loader.errors[1].toStdString();
    EXPECT_TRUE(loader.document.scene().volumes.empty());
    EXPECT_FALSE(loader.document.scene().model.has_value());
}

TEST(ImportController, AnImportTheReaderProcessRefusesLeavesTheSceneExactlyAsItWas) {
    test::TempDir dir;
    const fs::path scene = samples::ventilated_room::write(dir.path());
    Loader loader;
    ASSERT_TRUE(loader.controller.openScene(scene));
    ASSERT_TRUE(loader.finish());
    ASSERT_TRUE(loader.errors.isEmpty()) << loader.errors.join("\n").toStdString();
    const std::string before = sceneToJson(loader.document.scene(), dir.path());
    const auto volumeBefore = loader.document.layerVolume(0);
    const int undoBefore = loader.document.undoStack()->count();
    const bool modifiedBefore = loader.document.isModified();

    // The two library crashes of docs/fuzzing.md, read as the viewer does: in the reader process.
    const fs::path hdf5 = test::damagedHdf5(dir.path());
    const fs::path vdb = test::damagedVdb(dir.path());
    importers::setReaderExecutable(BAUVOX_BINARY);
    importers::setReaderLimits({.memoryBytes = 256u << 20, .cpuSeconds = 0, .wallSeconds = 0});
    test::withPerturbedHeap();
    for (const fs::path& file : {hdf5, vdb}) {
        ImportRequest request;
        request.kind = ImportRequest::Kind::Volume;
        request.file = file;
        request.layerName = "damaged";
        loader.controller.startImport(request);
        ASSERT_TRUE(loader.finish());
    }
    importers::setReaderExecutable({});
    importers::setReaderLimits({});

    ASSERT_EQ(loader.errors.size(), 2) << loader.errors.join("\n").toStdString();
    EXPECT_TRUE(loader.errors[0].contains(QString::fromStdString(hdf5.string()) +
                                          ": the HDF5 library crashed while reading it (SIGSEGV); the file is probably damaged"))
        << loader.errors[0].toStdString();
    EXPECT_TRUE(loader.errors[1].contains(QString::fromStdString(vdb.string()) + ": cannot read OpenVDB file: out of memory"))
        << loader.errors[1].toStdString();
    EXPECT_EQ(sceneToJson(loader.document.scene(), dir.path()), before);
    EXPECT_EQ(loader.document.layerVolume(0), volumeBefore);
    EXPECT_EQ(loader.document.undoStack()->count(), undoBefore);
    EXPECT_EQ(loader.document.isModified(), modifiedBefore);
}
