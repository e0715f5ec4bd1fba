#pragma once

// The GL test fixture: one headless context and renderer per suite; tests skip only when no
// OpenGL 4.5 context can be made at all, and say why.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "RenderTestScenes.hpp"
#include "TestSupport.hpp"
#include "bauvox/render/EglContext.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/GlRenderer.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"

namespace bauvox::test {

/// Writes @p image as NAME.png into $BAUVOX_TEST_IMAGES when it is set: the tests' pictures, to
/// look at (a comparison can pass on a black image).
inline void keepImage(const Image& image, const std::string& name) {
    if (const char* dir = std::getenv("BAUVOX_TEST_IMAGES")) writePng(image, std::filesystem::path(dir) / (name + ".png"));
}

class GlRendererTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        try {
            context_ = std::make_unique<render::EglContext>();
            renderer_ = std::make_unique<render::GlRenderer>();
            std::printf("[ GL       ] %s (EGL %s)\n", context_->description().c_str(), context_->platform().c_str());
        } catch (const render::GlUnavailable& e) {
            unavailable_ = e.what();
        }
    }
    static void TearDownTestSuite() {
        renderer_.reset();
        context_.reset();
    }
    void SetUp() override {
        if (!unavailable_.empty()) GTEST_SKIP() << "no OpenGL 4.5 context: " << unavailable_;
    }

    static Image renderGl(const render::FrameSetup& f) {
        renderer_->render(f);
        return renderer_->readImage();
    }

    /// The frame drawn with empty-space skipping off (then on again), to show skipping changes nothing.
    static Image renderGlWithoutSkipping(const render::FrameSetup& f) {
        renderer_->setEmptySpaceSkipping(false);
        Image image = renderGl(f);
        renderer_->setEmptySpaceSkipping(true);
        return image;
    }

    static inline std::unique_ptr<render::EglContext> context_;
    static inline std::unique_ptr<render::GlRenderer> renderer_;
    static inline std::string unavailable_;
};

/// Renders @p f with the CPU reference and checks the GL image against it.
inline ImageDifference expectMatchesReference(const Image& gl, const render::FrameSetup& f, double meanTolerance,
                                              int maxTolerance, double fractionOver8 = 0.0) {
    const Image cpu = render::ReferenceRenderer().render(f);
    const ImageDifference d = compareImages(gl, cpu);
    EXPECT_LE(d.meanAbs, meanTolerance) << "mean abs difference GL vs CPU (0..255)";
    if (fractionOver8 > 0.0) {
        EXPECT_LE(d.fractionOver8, fractionOver8) << "share of pixels off by more than 8/255";
    } else {
        EXPECT_LE(d.maxAbs, maxTolerance) << "largest channel difference GL vs CPU";
    }
    return d;
}

/// Checks @p gl against the CPU reference with GlModesTest's tolerance for @p mode (its file header:
/// along-ray modes and cross-sections mean <= 0.5, max <= 3; surfaces and clouds mean <= 1.0, at
/// most 2% of pixels off by more than 8), prints the measured difference under @p what and returns it.
inline ImageDifference expectModeMatchesReference(const Image& gl, const render::FrameSetup& f, RenderMode mode, const std::string& what) {
    const ImageDifference d = comparedTightly(mode) ? expectMatchesReference(gl, f, 0.5, 3) : expectMatchesReference(gl, f, 1.0, 0, 0.02);
    std::printf("[ measured ] %s, %s: GL vs CPU mean %.3f/255, max %d/255, %.2f%% over 8/255\n", what.c_str(),
                std::string(renderModeName(mode)).c_str(), d.meanAbs, d.maxAbs, 100.0 * d.fractionOver8);
    return d;
}

}  // namespace bauvox::test
