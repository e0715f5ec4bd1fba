// The viewer's document: undo steps, merging of drags, the camera outside the undo history, the
// modified flag, and the render data handed to the renderers.

#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QTest>

#include <thread>

#include "TestSupport.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "viewer/SceneDocument.hpp"

using namespace bauvox;
using app::SceneDocument;

namespace {

Scene twoLayers() {
    Scene s;
    for (const char* name : {"a", "b"}) {
        VolumeLayer l;
        l.name = name;
        l.file = std::string("/data/") + name + ".vdb";
        s.volumes.push_back(l);
    }
    return s;
}

}  // namespace

TEST(SceneDocument, EveryEditIsOneUndoStepAndEqualEditsAreNone) {
    SceneDocument doc;
    doc.reset(twoLayers(), "/data/scene.json");
    EXPECT_FALSE(doc.isModified());
    EXPECT_TRUE(doc.editLayer(0, "mode", [](VolumeLayer& v) { v.mode = RenderMode::Cloud; }));
    EXPECT_FALSE(doc.editLayer(0, "same mode", [](VolumeLayer& v) { v.mode = RenderMode::Cloud; })) << "no change, no step";
    EXPECT_TRUE(doc.edit("light", [](Scene& s) { s.light.ambient = 0.9; }));
    EXPECT_EQ(doc.undoStack()->count(), 2);
    EXPECT_TRUE(doc.isModified());
    doc.undoStack()->undo();
    doc.undoStack()->undo();
    EXPECT_EQ(doc.scene(), twoLayers());
    EXPECT_FALSE(doc.isModified()) << "back at the saved state";
}

TEST(SceneDocument, ADragIsOneUndoStepButSeparateDragsAreNot) {
    SceneDocument doc;
    doc.reset(twoLayers(), {});
    for (int i = 1; i <= 20; ++i) {
        doc.editLayer(1, "range", [&](VolumeLayer& v) { v.valueRange = std::array<double, 2>{0.0, i * 0.1}; }, "range", true);
    }
    EXPECT_EQ(doc.undoStack()->count(), 1);
    doc.sealMerging();  // the slider was let go
    doc.editLayer(1, "range", [](VolumeLayer& v) { v.valueRange = std::array<double, 2>{0.0, 5.0}; }, "range");
    EXPECT_EQ(doc.undoStack()->count(), 2);
    // The same control on another layer is another step.
    doc.editLayer(0, "range", [](VolumeLayer& v) { v.valueRange = std::array<double, 2>{0.0, 5.0}; }, "range");
    EXPECT_EQ(doc.undoStack()->count(), 3);
    doc.undoStack()->undo();
    doc.undoStack()->undo();
    EXPECT_EQ((*doc.scene().volumes[1].valueRange)[1], 2.0) << "the end of the first drag";
    doc.undoStack()->undo();
    EXPECT_FALSE(doc.scene().volumes[1].valueRange);
}

TEST(SceneDocument, TheCameraIsSavedButNotUndone) {
    test::TempDir dir;
    SceneDocument doc;
    doc.reset(twoLayers(), {});
    doc.edit("light", [](Scene& s) { s.light.diffuse = 0.2; });
    Camera moved;
    moved.position = {9, 9, 9};
    QSignalSpy cameraSpy(&doc, &SceneDocument::cameraChanged);
    doc.setCamera(moved);
    EXPECT_EQ(cameraSpy.count(), 1);
    EXPECT_EQ(doc.undoStack()->count(), 1) << "no undo step for the view";
    doc.undoStack()->undo();
    EXPECT_EQ(doc.scene().light.diffuse, Light{}.diffuse);
    ASSERT_TRUE(doc.scene().camera);
    EXPECT_EQ(*doc.scene().camera, moved) << "undo keeps the view the user has";
    EXPECT_TRUE(doc.isModified()) << "a moved view is worth saving";
    doc.save(dir / "scene.json");
    EXPECT_FALSE(doc.isModified());
    EXPECT_EQ(readSceneFile(dir / "scene.json").camera, moved);
    EXPECT_EQ(doc.filePath(), dir / "scene.json");
}

TEST(SceneDocument, RenderDataHoldsOnlyLoadedLayersWithResolvedRanges) {
    SceneDocument doc;
    Scene s = twoLayers();
    s.volumes[0].conditions.push_back({"b", 0.0, 1.0, false});
    doc.reset(s, {});
    EXPECT_EQ(doc.missingVolumes().size(), 2u);
    auto volume = test::constantVolume({4, 4, 4}, 3.0f);
    volume->mutableValues<float>()[0] = 1.0f;
    doc.addVolume(app::volumeKeyOf(s.volumes[0]), volume);
    EXPECT_EQ(doc.missingVolumes().size(), 1u);
    std::vector<std::size_t> indices;
    const SceneData data = doc.renderData(&indices);
    ASSERT_EQ(data.scene.volumes.size(), 1u);
    EXPECT_EQ(indices, std::vector<std::size_t>{0});
    EXPECT_FALSE(data.scene.volumes[0].valueRange) << "the layer goes to the renderer as the scene has it";
    EXPECT_EQ(resolveLayer(data, 0).valueRange, (std::array<double, 2>{1.0, 3.0})) << "the data's range";
    EXPECT_EQ(doc.layerValueRange(0), (std::array<double, 2>{1.0, 3.0})) << "the panels see the same";
    EXPECT_TRUE(data.scene.volumes[0].conditions.empty()) << "b is not loaded yet: its condition waits";
    EXPECT_EQ(doc.scene().volumes[0].conditions.size(), 1u) << "the document keeps it";
    doc.setVolumeError(app::volumeKeyOf(s.volumes[1]), "b.vdb: truncated");
    EXPECT_TRUE(doc.missingVolumes().empty()) << "failed files are reported, not retried";
    EXPECT_EQ(doc.volumeError(app::volumeKeyOf(s.volumes[1])), QStringLiteral("b.vdb: truncated"));
}

