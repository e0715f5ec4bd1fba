// The main window's file handling: open, save and reload, import through the importer dialog on a
// real file, background work and cancelling it, drag and drop, snapshots, the values under the
// cursor, `bauvox view --screenshot`, and restoring the autosave after a crash.

#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QStandardItemModel>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMimeData>
#include <QUrl>
#include <QLabel>
#include <QLineEdit>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <chrono>
#include <thread>

#include <glm/gtc/matrix_transform.hpp>

#include "DamagedFiles.hpp"
#include "ViewerFixture.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "viewer/BackgroundTask.hpp"
#include "viewer/ImportDialog.hpp"
#include "viewer/SceneRecovery.hpp"
#include "bauvox/importers/FileSurvey.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/importers/VolumeReader.hpp"

using namespace bauvox;
namespace fs = std::filesystem;

class MainWindowTest : public test::ViewerTest {};

TEST_F(MainWindowTest, SaveThenReloadGivesTheSameScene) {
    openSample();
    EXPECT_FALSE(document().isModified());
    // Change a few things the way the panels do, then move the camera.
    document().editLayer(0, "mode", [](VolumeLayer& v) { v.mode = RenderMode::Boundary; });
    document().edit("clip", [](Scene& s) { s.clipping.planes.push_back(ClipPlane{}); });
    view()->viewAlongAxis(2);
    EXPECT_TRUE(document().isModified());
    EXPECT_TRUE(window_->isWindowModified());

    test::TempDir dir;
    const fs::path file = dir / "elsewhere" / "saved.json";
    fs::create_directories(file.parent_path());
    ASSERT_TRUE(window_->saveAs(file)) << errors_.join("\n").toStdString();
    EXPECT_FALSE(document().isModified());
    EXPECT_FALSE(fs::exists(file.string() + ".part")) << "written beside, then renamed";
    const Scene saved = document().scene();
    EXPECT_EQ(readSceneFile(file), saved) << "the file holds exactly the document's scene";
    EXPECT_EQ(window_->recentFiles().value(0), QString::fromStdString(fs::absolute(file).lexically_normal().string()));

    // A second window opening the saved file shows the same scene and the same picture.
    const Image shown = viewImage();
    app::MainWindow other;
    other.setErrorReporter([this](const QString&, const QString& m) { errors_ << m; });
    other.resize(window_->size());
    other.view()->setAxesShown(false);
    other.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&other));
    ASSERT_TRUE(other.openScene(file));
    ASSERT_TRUE(QTest::qWaitFor([&] { return !other.isBusy(); }, 60000));
    EXPECT_EQ(other.document().scene(), saved);
    EXPECT_LT(test::compareImages(test::toImage(other.view()->grabCompleteFrame()), shown).meanAbs, 0.01);
    EXPECT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    other.document().reset(Scene{}, {});
}

TEST_F(MainWindowTest, AnUnreadableSceneIsReportedAndChangesNothing) {
    openSample();
    const Scene before = document().scene();
    test::TempDir dir;
    std::ofstream(dir / "bad.json") << "{\"bauvox_scene\": 1, \"volumes\": [{\"name\": \"x\", \"file\": \"a.vdb\", \"mode\": \"boundry\"}]}";
    EXPECT_FALSE(window_->openScene(dir / "bad.json"));
    ASSERT_EQ(errors_.size(), 1);
    EXPECT_TRUE(errors_[0].contains(QStringLiteral("bad.json"))) << errors_[0].toStdString();
    EXPECT_TRUE(errors_[0].contains(QStringLiteral("volumes[0].mode"))) << errors_[0].toStdString();
    EXPECT_EQ(document().scene(), before);
}

TEST_F(MainWindowTest, AMissingVolumeFileIsReportedAndTheRestIsShown) {
    test::TempDir dir;
    Scene scene = readSceneFile(sampleScene());
    scene.volumes[0].file = dir / "gone.vdb";
    writeSceneFile(scene, dir / "scene.json");
    ASSERT_TRUE(window_->openScene(dir / "scene.json"));
    waitUntilIdle();
    ASSERT_FALSE(errors_.isEmpty());
    EXPECT_TRUE(errors_.join("\n").contains(QStringLiteral("gone.vdb")));
    EXPECT_FALSE(document().volumeError(app::volumeKeyOf(document().scene().volumes[0])).isEmpty());
    EXPECT_TRUE(document().layerVolume(1)) << "the other layer is loaded";
    expectViewMatchesReference();
}

TEST_F(MainWindowTest, TheImportDialogLoadsARealIfcModelInTheBackground) {
    openSample();
    const fs::path ifc = test::sharedData("ifc/AC14-FZK-Haus.ifc");
    app::ImportDialog dialog({"air velocity", "temperature"}, {}, window_.get());
    dialog.setFile(ifc);
    const app::ImportRequest request = dialog.request();
    EXPECT_EQ(request.kind, app::ImportRequest::Kind::BuildingModel) << "an .ifc file is a building model";
    window_->startImport(request);
    EXPECT_TRUE(window_->isBusy()) << "the import runs in the background";
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    ASSERT_TRUE(document().scene().model);
    EXPECT_EQ(document().scene().model->file, fs::absolute(ifc).lexically_normal());
    ASSERT_TRUE(document().mesh());
    EXPECT_GT(document().mesh()->parts.size(), 50u);
    EXPECT_FALSE(document().mesh()->storeys().empty()) << "IFC storeys for the Model group";
    // One undo step brings the room back.
    document().undoStack()->undo();
    EXPECT_EQ(document().scene().model->file.filename(), "room.obj");
}

TEST_F(MainWindowTest, TheImportDialogListsTheGridsOfAVolumeAndAddsALayer) {
    openSample();
    const fs::path vdb = sampleFolder() / "room_cfd.vdb";
    app::ImportDialog dialog({"air velocity", "temperature"}, {}, window_.get());
    dialog.setFile(vdb);
    EXPECT_EQ(dialog.kindCombo()->currentIndex(), 0) << "a volume";
    ASSERT_EQ(dialog.gridCombo()->count(), 2);
    dialog.gridCombo()->setCurrentIndex(dialog.gridCombo()->findText(QStringLiteral("temperature")));
    const app::ImportRequest request = dialog.request();
    EXPECT_EQ(request.grid, "temperature");
    EXPECT_EQ(request.layerName, "temperature 2") << "names stay unique";
    window_->startImport(request);
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    ASSERT_EQ(document().scene().volumes.size(), 3u);
    EXPECT_EQ(document().scene().volumes[2].name, "temperature 2");
    ASSERT_TRUE(document().layerVolume(2));
    EXPECT_EQ(document().layerVolume(2)->unit(), document().layerVolume(1)->unit());
    const auto selected = window_->tree()->selectedGroup();
    ASSERT_TRUE(selected);
    EXPECT_EQ(selected->first, app::ParameterGroup::Shader);
    EXPECT_EQ(selected->second, 2u) << "the new layer's panel is shown";
    expectViewMatchesReference();
}

TEST_F(MainWindowTest, TheImportDialogListsTheArraysAndDatasetsOfRealFiles) {
    // A CFD room export (legacy VTK): its point-data arrays; the chosen one becomes the layer.
    const fs::path cfd = test::sharedData("cfd/kitchen.vtk");
    app::ImportDialog dialog({"air velocity", "temperature"}, {}, window_.get());
    dialog.setFile(cfd);
    EXPECT_EQ(dialog.kindCombo()->currentIndex(), 0) << "a volume";
    EXPECT_GE(dialog.gridCombo()->findText(QStringLiteral("velocity")), 0);
    EXPECT_GE(dialog.gridCombo()->findText(QStringLiteral("p1")), 0);
    EXPECT_GT(dialog.gridCombo()->count(), 2);

    // An HDF5 file: its numeric datasets by path, the default first.
    const importers::FileSurvey h5 = importers::surveyFile(test::sharedData("volume/hdf5/PMA_1x1x1.h5"));
    ASSERT_NE(h5.kind, nullptr);
    EXPECT_EQ(h5.kind->id, importers::FileKindId::Volume);
    EXPECT_EQ(h5.selector, "dataset");
    ASSERT_EQ(h5.parts.size(), 1u);
    EXPECT_EQ(h5.parts[0], "/data");
    // A single-volume format has no parts to choose.
    const importers::FileSurvey mha = importers::surveyFile(test::sharedData("volume/metaimage/HeadMRVolume.mhd"));
    EXPECT_TRUE(mha.selector.empty());
    EXPECT_TRUE(mha.parts.empty());
    // A file that only claims a format: the error names the file.
    test::TempDir bad;
    const fs::path fake = bad / "fake.h5";
    std::ofstream(fake) << "not an HDF5 file at all";
    try {
        importers::surveyFile(fake);
        ADD_FAILURE() << "a text file surveyed as HDF5";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(fake.string()), std::string::npos) << e.what();
    }

    openSample();
    dialog.gridCombo()->setCurrentIndex(dialog.gridCombo()->findText(QStringLiteral("velocity")));
    const app::ImportRequest request = dialog.request();
    EXPECT_EQ(request.grid, "velocity");
    window_->startImport(request);
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    ASSERT_EQ(document().scene().volumes.size(), 3u);
    EXPECT_EQ(document().scene().volumes[2].file, cfd);
    EXPECT_EQ(document().scene().volumes[2].grid, "velocity");
    const auto shown = document().layerVolume(2);
    ASSERT_TRUE(shown);
    EXPECT_EQ(shown->dims(), (Dims3{109, 93, 65}));
    EXPECT_GT(shown->valueRange().max, 0.0) << "the speed of the velocity vectors";
    expectViewMatchesReference();
}

TEST_F(MainWindowTest, TheImportDialogLooksAtAFileThatCrashesLibhdf5InTheReaderProcess) {
    // docs/fuzzing.md's libhdf5 crash, only chosen in the dialog: recognising and listing an HDF5
    // file opens it with the library, so that runs in the reader process too, and the dialog
    // says what happened instead of the viewer going down.
    test::TempDir dir;
    const fs::path damaged = test::damagedHdf5(dir.path());
    importers::setReaderExecutable(BAUVOX_BINARY);
    test::withPerturbedHeap();
    app::ImportDialog dialog({"air velocity"}, dir.path(), window_.get());
    dialog.setFile(damaged);
    importers::setReaderExecutable({});
    const QString info = dialog.infoLabel()->text();
    EXPECT_TRUE(info.contains(QString::fromStdString(damaged.string()) + QStringLiteral(": the HDF5 library crashed while reading it (SIGSEGV)")))
        << info.toStdString();
    EXPECT_EQ(dialog.gridCombo()->count(), 0);
    // The dialog still works: another file is recognised and listed.
    dialog.setFile(test::sharedData("volume/hdf5/PMA_1x1x1.h5"));
    EXPECT_EQ(dialog.gridCombo()->count(), 1);
}

TEST_F(MainWindowTest, TheUserTrustsFilesForTheSessionFromTheFileMenu) {
    // The same damaged file, read in-process once the user says its files are trusted: then the
    // survey is not isolated (the crash would be the viewer's). Checked through the flag it sets,
    // not by crashing the test.
    QAction* trusted = window_->trustedReadsAction();
    ASSERT_NE(trusted, nullptr);
    EXPECT_TRUE(trusted->isCheckable());
    EXPECT_FALSE(trusted->isChecked()) << "untrusted by default";
    importers::setReaderExecutable(BAUVOX_BINARY);
    EXPECT_TRUE(importers::readsInReaderProcess());
    trusted->setChecked(true);
    EXPECT_TRUE(importers::trustedReads());
    EXPECT_FALSE(importers::readsInReaderProcess());
    // A trusted survey of a sound file works in-process as it did in the child.
    app::ImportDialog dialog({"air velocity"}, fs::temp_directory_path(), window_.get());
    dialog.setFile(test::sharedData("volume/hdf5/PMA_1x1x1.h5"));
    EXPECT_EQ(dialog.gridCombo()->count(), 1);
    trusted->setChecked(false);
    EXPECT_FALSE(importers::trustedReads());
    EXPECT_TRUE(importers::readsInReaderProcess());
    importers::setReaderExecutable({});
}

TEST_F(MainWindowTest, APointCloudIsResampledWrittenAndShown) {
    openSample();
    test::TempDir dir;
    const fs::path cloud = test::sharedData("pointcloud/bunny.pcd");
    EXPECT_EQ(app::guessImportKind(cloud), app::ImportRequest::Kind::Measurement);
    EXPECT_EQ(app::guessImportKind(test::sharedData("pointcloud/bunny.ply")), app::ImportRequest::Kind::BuildingModel)
        << "this PLY has faces";
    app::ImportDialog dialog({"air velocity", "temperature"}, dir.path(), window_.get());
    dialog.setFile(cloud);
    EXPECT_EQ(dialog.kindCombo()->currentIndex(), 1) << "a point cloud";
    EXPECT_EQ(dialog.outputEdit()->text().toStdString(), (dir / "bunny.vdb").string()) << "written beside the scene";
    const app::ImportRequest request = dialog.request();
    EXPECT_EQ(request.layerName, "bunny");
    window_->startImport(request);
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    ASSERT_EQ(document().scene().volumes.size(), 3u);
    const VolumeLayer& layer = document().scene().volumes[2];
    EXPECT_EQ(layer.file, dir / "bunny.vdb");
    ASSERT_TRUE(fs::exists(dir / "bunny.vdb"));
    const auto shown = document().layerVolume(2);
    ASSERT_TRUE(shown);
    // The written file holds the volume the layer shows.
    const auto reread = importers::readVolume(layer.file, {.grid = layer.grid, .timeStep = std::nullopt, .progress = {}});
    EXPECT_EQ(reread->dims(), shown->dims());
    EXPECT_GT(shown->voxelCount(), 1000u);
    expectViewMatchesReference();
}

TEST_F(MainWindowTest, TheImportDialogOffersTheModelsRoomsAsTheGridBoxOfAResampledImport) {
    ASSERT_TRUE(window_->openScene(samples_->path() / "daylit-house" / "scene.json")) << errors_.join("\n").toStdString();
    waitUntilIdle();
    const auto mesh = document().mesh();
    ASSERT_TRUE(mesh);
    std::vector<std::size_t> rooms;
    for (std::size_t i = 0; i < mesh->parts.size(); ++i) {
        if (mesh->parts[i].isRoom() && !mesh->partBounds(i).empty()) rooms.push_back(i);
    }
    ASSERT_GE(rooms.size(), 2u) << "the daylit house's IFC model has rooms";
    const std::size_t volumesBefore = document().scene().volumes.size();
    test::TempDir dir;
    app::ImportDialog dialog({}, dir.path(), window_.get());
    dialog.setModelRooms(mesh.get());
    const fs::path cloud = test::sharedData("pointcloud/bunny.pcd");
    dialog.setFile(cloud);
    ASSERT_TRUE(dialog.offersGridBox()) << "a point cloud is resampled onto a box";
    QComboBox* boxes = dialog.gridBoxCombo();
    ASSERT_EQ(boxes->count(), static_cast<int>(1 + rooms.size()));
    EXPECT_EQ(boxes->itemText(0), QStringLiteral("the data's bounds"));
    EXPECT_FALSE(dialog.request().gridBox) << "by default the cloud's own bounds";
    const MeshPart& room = mesh->parts[rooms[1]];
    EXPECT_TRUE(boxes->itemText(2).startsWith(QStringLiteral("room: ") + QString::fromStdString(room.name)))
        << boxes->itemText(2).toStdString();
    boxes->setCurrentIndex(2);
    dialog.voxelSizeBox()->setValue(0.25);
    app::ImportRequest request = dialog.request();
    ASSERT_TRUE(request.gridBox);
    const Box3 roomBox = mesh->partBounds(rooms[1]);
    EXPECT_EQ(request.gridBox->min, roomBox.min);
    EXPECT_EQ(request.gridBox->max, roomBox.max);
    // The resampler gets the room's box: the bunny (in its own small frame) is nowhere near it.
    window_->startImport(request);
    waitUntilIdle();
    ASSERT_EQ(errors_.size(), 1);
    EXPECT_TRUE(errors_[0].contains(QStringLiteral("does not overlap the points"))) << errors_[0].toStdString();
    errors_.clear();
    EXPECT_EQ(document().scene().volumes.size(), volumesBefore);
    // A scan in building coordinates, spread over the room and beyond it: the new layer's grid
    // starts at the room's corner and covers the room, not the points' bounds.
    const fs::path scan = dir / "scan.csv";
    {
        std::ofstream out(scan);
        out << "x,y,z,temperature\n";
        const glm::dvec3 lo = roomBox.min - 0.5, size = roomBox.size() + 1.0;
        for (int i = 0; i <= 10; ++i)
            for (int j = 0; j <= 10; ++j)
                for (int k = 0; k <= 10; ++k) {
                    const glm::dvec3 p = lo + size * glm::dvec3(i, j, k) / 10.0;
                    out << p.x << ',' << p.y << ',' << p.z << ',' << 20.0 + p.z << '\n';
                }
    }
    dialog.setFile(scan);
    ASSERT_TRUE(dialog.offersGridBox());
    boxes->setCurrentIndex(2);
    dialog.voxelSizeBox()->setValue(0.25);
    request = dialog.request();
    ASSERT_TRUE(request.gridBox);
    window_->startImport(request);
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    ASSERT_EQ(document().scene().volumes.size(), volumesBefore + 1);
    const auto volume = document().layerVolume(volumesBefore);
    ASSERT_TRUE(volume);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(volume->origin()[k], roomBox.min[k], 1e-9) << "axis " << k;
        const double end = volume->origin()[k] + static_cast<double>(volume->dims()[k] - 1) * volume->spacing()[k];
        EXPECT_GE(end, roomBox.max[k] - volume->spacing()[k] - 1e-9) << "axis " << k;
        EXPECT_LE(end, roomBox.max[k] + volume->spacing()[k] + 1e-9) << "axis " << k;
    }

    // Files that are no resampled data take no box: a regular grid, and any file without a model.
    dialog.setFile(test::sharedData("volume/metaimage/HeadMRVolume.mhd"));
    EXPECT_FALSE(dialog.offersGridBox());
    EXPECT_FALSE(dialog.request().gridBox);
    dialog.setFile(test::sharedData("cfd/kitchen.vtk"));
    EXPECT_TRUE(dialog.offersGridBox()) << "a curvilinear grid is resampled onto a box";
    app::ImportDialog noModel({}, dir.path(), window_.get());
    noModel.setModelRooms(nullptr);
    noModel.setFile(cloud);
    EXPECT_FALSE(noModel.offersGridBox());
}

TEST_F(MainWindowTest, ARealGeoradarProfileBecomesALayer) {
    openSample();
    test::TempDir dir;
    app::ImportRequest request;
    request.kind = app::ImportRequest::Kind::Measurement;
    request.file = test::sharedData("gpr/gssi_single/FILE____032.DZT");
    request.layerName = "dune profile";
    request.output = dir / "dune.vdb";
    window_->startImport(request);
    waitUntilIdle();
    ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    ASSERT_EQ(document().scene().volumes.size(), 3u);
    const auto volume = document().layerVolume(2);
    ASSERT_TRUE(volume);
    EXPECT_EQ(volume->dims()[0] * volume->dims()[1] * volume->dims()[2], volume->voxelCount());
    EXPECT_GE(std::max({volume->dims()[0], volume->dims()[1], volume->dims()[2]}), 512u) << "a trace's 512 samples or the 1040 traces";
}

TEST_F(MainWindowTest, TheImportDialogOffersTheUsesTheImportersAllow) {
    app::ImportDialog dialog({}, {}, window_.get());
    const auto* kinds = qobject_cast<QStandardItemModel*>(dialog.kindCombo()->model());
    ASSERT_NE(kinds, nullptr);
    const auto offered = [&] {
        std::string out;
        for (int i = 0; i < kinds->rowCount(); ++i) out += kinds->item(i)->isEnabled() ? '1' : '0';
        return out;  // volume, measurement, building model
    };
    const struct {
        const char* file;
        int chosen;
        const char* offered;
    } cases[] = {
        {"gpr/gssi_single/FILE____032.DZT", 1, "010"},
        {"gpr/gprmax_synthetic/cylinder_Bscan_2D.h5", 1, "110"},  // also an HDF5 volume
        {"pointcloud/bunny.ply", 2, "011"},                        // a mesh whose vertices are points
        {"pointcloud/bunny.pcd", 1, "010"},
        {"ifc/AC14-FZK-Haus.ifc", 2, "001"},
        {"volume/headsq/quarter.nhdr", 0, "100"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.file);
        dialog.setFile(test::sharedData(c.file));
        EXPECT_EQ(dialog.kindCombo()->currentIndex(), c.chosen);
        EXPECT_EQ(offered(), c.offered);
    }
}

TEST_F(MainWindowTest, ImportErrorsNameTheFile) {
    openSample();
    test::TempDir dir;
    std::ofstream(dir / "noise.vdb") << "this is not an OpenVDB file";
    app::ImportRequest request;
    request.file = dir / "noise.vdb";
    request.layerName = "noise";
    window_->startImport(request);
    waitUntilIdle();
    ASSERT_EQ(errors_.size(), 1);
    EXPECT_TRUE(errors_[0].contains(QStringLiteral("noise.vdb"))) << errors_[0].toStdString();
    EXPECT_EQ(document().scene().volumes.size(), 2u) << "nothing was added";
}

TEST(BackgroundTask, CancellingStopsTheWorkAndSaysSo) {
    std::atomic<int> reports{0};
    bool cancelled = false, succeeded = false, finished = false;
    auto* task = new app::BackgroundTask(QStringLiteral("counting"), [&](const ProgressCallback& progress) {
        for (int i = 0; i < 100000; ++i) {
            reportProgress(progress, i / 100000.0, "counting");
            ++reports;
            std::this_thread::sleep_for(std::chrono::microseconds(50));
        }
    }, nullptr);
    QObject::connect(task, &app::BackgroundTask::cancelled, [&] { cancelled = true; });
    QObject::connect(task, &app::BackgroundTask::succeeded, [&] { succeeded = true; });
    QObject::connect(task, &app::BackgroundTask::finished, [&] { finished = true; });
    ASSERT_TRUE(QTest::qWaitFor([&] { return reports > 10; }, 10000));
    task->cancel();
    ASSERT_TRUE(QTest::qWaitFor([&] { return finished; }, 10000));
    EXPECT_TRUE(cancelled);
    EXPECT_FALSE(succeeded);
    EXPECT_LT(reports.load(), 100000);
}

TEST(BackgroundTask, ErrorsArriveOnTheGuiThread) {
    QString message;
    bool finished = false;
    auto* task = new app::BackgroundTask(QStringLiteral("failing"), [](const ProgressCallback&) {
        throw FileError("some/file.vdb", "truncated");
    }, nullptr);
    QObject::connect(task, &app::BackgroundTask::failed, [&](const QString& m) { message = m; });
    QObject::connect(task, &app::BackgroundTask::finished, [&] { finished = true; });
    ASSERT_TRUE(QTest::qWaitFor([&] { return finished; }, 10000));
    EXPECT_EQ(message, QStringLiteral("some/file.vdb: truncated"));
}

TEST_F(MainWindowTest, DroppingASceneFileOpensIt) {
    EXPECT_TRUE(window_->acceptDrops());
    // The events a file manager's drag and drop delivers: enter (accepted for files), then drop.
    QMimeData mime;
    mime.setUrls({QUrl::fromLocalFile(QString::fromStdString(sampleScene().string()))});
    const QPoint at(window_->width() / 3, window_->height() / 2);
    QDragEnterEvent enter(at, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(window_.get(), &enter);
    EXPECT_TRUE(enter.isAccepted()) << "a dragged file is welcome";
    QDropEvent drop(QPointF(at), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(window_.get(), &drop);
    EXPECT_TRUE(drop.isAccepted());
    waitUntilIdle();
    EXPECT_EQ(document().filePath(), fs::absolute(sampleScene()).lexically_normal());
    EXPECT_EQ(document().scene().volumes.size(), 2u);
}

TEST_F(MainWindowTest, SnapshotsAreWrittenAtTheChosenSize) {
    openSample();
    test::TempDir dir;
    ASSERT_TRUE(window_->saveSnapshot(dir / "shot.png", 320, 200)) << errors_.join("\n").toStdString();
    const Image shot = readPng(dir / "shot.png");
    EXPECT_EQ(shot.width, 320);
    EXPECT_EQ(shot.height, 200);
    // The snapshot is the full-quality render of the view's camera at that size.
    SceneData data = document().renderData();
    data.scene.camera = view()->currentCamera();
    const Image reference = render::ReferenceRenderer().render(render::prepareFrame(data, 320, 200));
    const auto d = test::compareImages(shot, reference);
    EXPECT_LE(d.meanAbs, 1.0);
    EXPECT_LE(d.fractionOver8, 0.02);
    // The view is still fine afterwards (the renderer's targets went back to its size).
    expectViewMatchesReference();
}

TEST_F(MainWindowTest, TheStatusBarReadsEveryLayerUnderTheCursor) {
    openSample();
    viewImage();
    // The middle of the view looks at the plume above the person, through the temperature cut.
    const auto probe = view()->probeAt(view()->rect().center());
    ASSERT_TRUE(probe);
    ASSERT_TRUE(probe->surfacePoint) << "the ray ends on the cut plane or a wall";
    ASSERT_EQ(probe->layers.size(), 2u);
    for (const auto& v : probe->layers) {
        SCOPED_TRACE(v.name);
        const auto volume = document().layerVolume(v.sceneIndex);
        ASSERT_TRUE(volume);
        EXPECT_EQ(v.unit, volume->unit());
        if (v.hit) {
            const ValueRange r = volume->valueRange(0);
            EXPECT_GE(v.value, r.min - 1e-6);
            EXPECT_LE(v.value, r.max + 1e-6);
        }
    }
    const auto& temperature = probe->layers[1];
    EXPECT_EQ(temperature.kind, app::ValueProbe::Kind::AtHit);
    EXPECT_TRUE(temperature.hit) << "the y cut crosses the middle of the view";
    const std::string line = app::ValueProbe::describe(temperature);
    EXPECT_EQ(line.rfind("temperature ", 0), 0u) << line;
    EXPECT_NE(line.find(document().layerVolume(1)->unit()), std::string::npos) << line;
    EXPECT_NE(line.find("on the cut"), std::string::npos) << line;
}

TEST_F(MainWindowTest, ViewCommandWritesAScreenshotOfTheWindow) {
    test::TempDir dir;
    const fs::path png = dir / "window.png";
    const auto result = test::runBauvox({"view", sampleScene().string(), "--screenshot", png.string(), "--size", "720x450"});
    ASSERT_EQ(result.exitCode, 0) << result.err;
    EXPECT_NE(result.out.find(png.string()), std::string::npos) << result.out;
    const Image shot = readPng(png);
    EXPECT_EQ(shot.width, 720);
    EXPECT_EQ(shot.height, 450);
    EXPECT_GT(test::distinctColours(shot), 500u) << "the window with the rendered room";

    const auto bad = test::runBauvox({"view", (dir / "nope.json").string(), "--screenshot", (dir / "x.png").string()});
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.err.find("nope.json"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir / "x.png"));
    const auto wrongType = test::runBauvox({"view", "--screenshot", (dir / "x.jpg").string()});
    EXPECT_EQ(wrongType.exitCode, 2);
}

TEST_F(MainWindowTest, FrameThisLayerBringsAFarLayerIntoViewAndViewAllSkipsHiddenOnes) {
    openSample();
    // A second copy of the velocity layer moved 200 m away, as an import far from the model lands.
    document().edit("far layer", [](Scene& s) {
        VolumeLayer far = s.volumes[0];
        far.name = "far away";
        far.transform = glm::translate(glm::dmat4(1.0), glm::dvec3(200.0, 0.0, 0.0));
        s.volumes.push_back(far);
    });
    const std::size_t far = document().scene().volumes.size() - 1;
    const auto box = document().layerBounds(far);
    ASSERT_TRUE(box);
    EXPECT_GT(box->min.x, 199.0);

    ASSERT_TRUE(view()->frameLayer(far));
    const Camera framed = view()->currentCamera();
    EXPECT_NEAR(glm::distance(framed.target, box->center()), 0.0, 1e-6) << "the camera looks at the layer";
    // Every corner of its box is in view.
    const double aspect = static_cast<double>(view()->width()) / view()->height();
    const glm::dmat4 clip = framed.projectionMatrix(aspect) * framed.viewMatrix();
    for (int c = 0; c < 8; ++c) {
        const glm::dvec4 corner((c & 1) ? box->max.x : box->min.x, (c & 2) ? box->max.y : box->min.y, (c & 4) ? box->max.z : box->min.z, 1.0);
        const glm::dvec4 p = clip * corner;
        EXPECT_GT(p.w, 0.0);
        EXPECT_LE(std::abs(p.x / p.w), 1.0 + 1e-9) << c;
        EXPECT_LE(std::abs(p.y / p.w), 1.0 + 1e-9) << c;
    }

    // View all frames the model and the visible layers: hidden, the far layer does not pull the view away.
    document().editLayer(far, "hide", [](VolumeLayer& v) { v.visible = false; });
    view()->viewAll();
    const Box3 model = document().mesh()->bounds();
    EXPECT_TRUE(model.contains(view()->currentCamera().target)) << "framing the room again";
    document().editLayer(far, "show", [](VolumeLayer& v) { v.visible = true; });
    view()->viewAll();
    EXPECT_GT(view()->currentCamera().target.x, model.max.x) << "shown, it is part of everything";
    EXPECT_FALSE(view()->frameLayer(far + 1)) << "no such layer";

    const QString message = app::whereaboutsMessage(QStringLiteral("far away"), *box, model, QString());
    EXPECT_TRUE(message.contains(QStringLiteral("away from the model"))) << message.toStdString();
    EXPECT_TRUE(message.contains(QStringLiteral("F (View"))) << message.toStdString();
    EXPECT_FALSE(app::whereaboutsMessage(QStringLiteral("room"), model, model, QString()).contains(QStringLiteral("away")));
}

namespace {

/// A viewer that crashed after autosaving @p scene (read from @p sceneFile) into @p folder: a
/// forked child that saves and then ends without any clean-up.
void crashedViewerLeaves(const fs::path& folder, const Scene& scene, const fs::path& sceneFile) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        auto* recovery = new app::SceneRecovery(folder);  // never deleted
        recovery->save(scene, sceneFile);
        ::_exit(0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
}

}  // namespace

TEST_F(MainWindowTest, AfterACrashTheNextStartRestoresTheUnsavedChanges) {
    test::TempDir dir;
    const fs::path folder = dir / "recovery";
    window_->setRecoveryFolder(folder);
    openSample();
    document().editLayer(0, "mode", [](VolumeLayer& v) { v.mode = RenderMode::Boundary; });
    const Scene edited = document().scene();
    // What the minute timer does: the document's scene, as it is, in this window's session.
    window_->autosave();
    ASSERT_TRUE(window_->recovery());
    EXPECT_EQ(readSceneFile(window_->recovery()->file()), edited);

    crashedViewerLeaves(folder, edited, sampleScene());
    app::MainWindow next;
    next.setErrorReporter([this](const QString&, const QString& m) { errors_ << m; });
    next.setRecoveryFolder(folder);
    QString asked;
    next.setRecoveryPrompt([&](const QString& question) {
        asked = question;
        return true;
    });
    ASSERT_TRUE(next.offerRecovery()) << "the running window's own autosave is not offered, the crashed one's is";
    EXPECT_TRUE(asked.contains(QString::fromStdString(sampleScene().string()))) << asked.toStdString();
    EXPECT_EQ(next.document().scene(), edited);
    EXPECT_EQ(next.document().filePath(), sampleScene()) << "Save goes back to the scene it came from";
    EXPECT_TRUE(next.document().isModified()) << "restored changes are still unsaved";
    ASSERT_TRUE(QTest::qWaitFor([&] { return !next.isBusy(); }, 60000));
    EXPECT_TRUE(next.document().layerVolume(0)) << "its files were loaded";
    EXPECT_EQ(readSceneFile(next.recovery()->file()), edited) << "held by the new session at once";
    EXPECT_FALSE(next.offerRecovery()) << "offered once";
    EXPECT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    next.document().reset(Scene{}, {});
}

TEST_F(MainWindowTest, ADeclinedRecoveryIsDeletedAndTheSceneStaysEmpty) {
    test::TempDir dir;
    const fs::path folder = dir / "recovery";
    window_->setRecoveryFolder(folder);
    Scene lost;
    lost.name = "lost";
    crashedViewerLeaves(folder, lost, {});
    int asked = 0;
    window_->setRecoveryPrompt([&](const QString& question) {
        ++asked;
        EXPECT_TRUE(question.contains(QStringLiteral("never saved"))) << question.toStdString();
        return false;
    });
    EXPECT_FALSE(window_->offerRecovery());
    EXPECT_EQ(asked, 1);
    EXPECT_EQ(document().scene(), Scene{});
    EXPECT_FALSE(window_->offerRecovery());
    EXPECT_EQ(asked, 1) << "deleted: not offered again";
}

TEST_F(MainWindowTest, AnImportIsPrecededByAnAutosaveAndAFailedOneChangesNothing) {
    test::TempDir dir;
    window_->setRecoveryFolder(dir / "recovery");
    openSample();
    EXPECT_FALSE(fs::exists(window_->recovery()->file())) << "nothing unsaved, nothing written";
    document().editLayer(0, "mode", [](VolumeLayer& v) { v.mode = RenderMode::Boundary; });
    const Scene before = document().scene();
    std::ofstream(dir / "noise.vdb") << "this is not an OpenVDB file";
    app::ImportRequest request;
    request.file = dir / "noise.vdb";
    request.layerName = "noise";
    window_->startImport(request);
    EXPECT_EQ(readSceneFile(window_->recovery()->file()), before) << "written before the import started";
    waitUntilIdle();
    ASSERT_EQ(errors_.size(), 1);
    EXPECT_EQ(document().scene(), before);
    // Undone to the loaded state: nothing to recover any more.
    document().undoStack()->undo();
    EXPECT_FALSE(document().isModified());
    EXPECT_FALSE(fs::exists(window_->recovery()->file()));
}
