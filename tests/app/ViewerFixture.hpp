#pragma once

// The viewer's widget tests: a main window on the bundled ventilated-room sample, driven the way a
// user drives it (tree selection, panel widgets, mouse and keys), with helpers that wait for the
// background work and compare what the view shows with the CPU reference renderer.

#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QImage>
#include <QStringList>
#include <QTest>

#include <cstring>
#include <filesystem>
#include <memory>

#include "TestSupport.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"
#include "bauvox/samples/Samples.hpp"
#include "viewer/MainWindow.hpp"
#include "viewer/PanelArea.hpp"
#include "viewer/RenderView.hpp"
#include "viewer/SceneDocument.hpp"
#include "viewer/SceneTree.hpp"
#include "viewer/panels/ScenePanel.hpp"

namespace bauvox::test {

/// Converts a grabbed frame to an Image (RGBA, top row first).
inline Image toImage(const QImage& grabbed) {
    const QImage rgba = grabbed.convertToFormat(QImage::Format_RGBA8888);
    Image out(rgba.width(), rgba.height());
    for (int y = 0; y < rgba.height(); ++y) std::memcpy(out.pixel(0, y), rgba.constScanLine(y), static_cast<std::size_t>(rgba.width()) * 4);
    return out;
}

class ViewerTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        samples_ = std::make_unique<TempDir>();
        samples::writeSamples(samples_->path());
    }
    static void TearDownTestSuite() { samples_.reset(); }

    static std::filesystem::path sampleScene() { return samples_->path() / "ventilated-room" / "scene.json"; }
    static std::filesystem::path sampleFolder() { return samples_->path() / "ventilated-room"; }

    void SetUp() override {
        window_ = std::make_unique<app::MainWindow>();
        window_->setErrorReporter([this](const QString& title, const QString& message) { errors_ << title + ": " + message; });
        // Small: llvmpipe renders the view and the reference in software.
        window_->resize(660, 420);
        window_->view()->setAxesShown(false);
        window_->show();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get()));
    }

    void TearDown() override {
        // Nothing may ask "save changes?" in a test.
        window_->document().reset(Scene{}, {});
        window_.reset();
    }

    app::SceneDocument& document() { return window_->document(); }
    app::RenderView* view() { return window_->view(); }

    /// Opens the sample scene and waits for its files.
    void openSample() {
        ASSERT_TRUE(window_->openScene(sampleScene())) << errors_.join("\n").toStdString();
        waitUntilIdle();
        ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
        ASSERT_TRUE(document().mesh());
        ASSERT_TRUE(document().layerVolume(0));
    }

    /// Waits until no background work runs and every file is loaded.
    void waitUntilIdle(int timeoutMs = 120000) {
        ASSERT_TRUE(QTest::qWaitFor([&] { return !window_->isBusy(); }, timeoutMs)) << "background work did not finish";
    }

    /// The view's frame at full quality, as the widget's framebuffer holds it.
    Image viewImage() {
        // grabFramebuffer() renders if anything changed; the still timer must have expired so the
        // frame is drawn at full quality.
        EXPECT_TRUE(QTest::qWaitFor([&] { return !interacting(); }, 5000));
        QCoreApplication::processEvents();
        const QImage grabbed = view()->grabCompleteFrame();
        EXPECT_TRUE(view()->lastFrameFullQuality()) << view()->renderError().toStdString();
        EXPECT_TRUE(view()->renderError().isEmpty()) << view()->renderError().toStdString();
        return toImage(grabbed);
    }

    /// The CPU reference image of what the view shows now, at the view's size.
    Image referenceImage() {
        SceneData data = document().renderData();
        data.scene.camera = view()->currentCamera();
        const render::FrameSetup frame = render::prepareFrame(data, view()->width(), view()->height());
        return render::ReferenceRenderer().render(frame);
    }

    /// Checks the view against the reference with the GL mode tests' tolerance; returns the image.
    Image expectViewMatchesReference() {
        const Image shown = viewImage();
        const Image reference = referenceImage();
        EXPECT_EQ(shown.width, reference.width);
        EXPECT_EQ(shown.height, reference.height);
        if (shown.width == reference.width && shown.height == reference.height) {
            const ImageDifference d = compareImages(shown, reference);
            EXPECT_LE(d.meanAbs, 1.0) << "mean abs difference view vs CPU reference (0..255)";
            EXPECT_LE(d.fractionOver8, 0.02) << "share of pixels off by more than 8/255";
        }
        return shown;
    }

    /// How different two frames are (mean absolute channel difference, 0..255).
    static double changeBetween(const Image& a, const Image& b) { return compareImages(a, b).meanAbs; }

    /// Selects a group in the tree, as a click on it does, and returns its panel.
    app::ScenePanel* select(app::ParameterGroup group, std::size_t layer = 0) {
        EXPECT_TRUE(window_->tree()->selectGroup(group, layer));
        QCoreApplication::processEvents();
        app::ScenePanel* panel = window_->panels()->currentPanel();
        EXPECT_EQ(panel->group(), group);
        return panel;
    }

    /// The index of the layer named @p name.
    std::size_t layerIndex(const std::string& name) {
        const auto& layers = document().scene().volumes;
        for (std::size_t i = 0; i < layers.size(); ++i) {
            if (layers[i].name == name) return i;
        }
        ADD_FAILURE() << "no layer " << name;
        return 0;
    }

    /// Writes @p volume to @p file as OpenVDB (its grid named as the volume) and imports it, as the
    /// import dialog does, as a layer of the same name in @p mode; no error may be reported.
    void importVolumeAsLayer(const Volume& volume, const std::filesystem::path& file, RenderMode mode) {
        const Volume* volumes[] = {&volume};
        importers::writeVdb(file, volumes, "test");
        app::ImportRequest request;
        request.file = file;
        request.grid = volume.name();
        request.layerName = volume.name();
        request.mode = mode;
        window_->startImport(request);
        waitUntilIdle();
        ASSERT_TRUE(errors_.isEmpty()) << errors_.join("\n").toStdString();
    }

    bool interacting() const { return window_->view()->isInteracting(); }

    static inline std::unique_ptr<TempDir> samples_;
    std::unique_ptr<app::MainWindow> window_;
    QStringList errors_;
};

}  // namespace bauvox::test
