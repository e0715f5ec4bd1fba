#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bauvox/core/Animation.hpp"
#include "bauvox/core/Camera.hpp"
#include "bauvox/core/Image.hpp"
#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Scene.hpp"
#include "bauvox/render/EglContext.hpp"
#include "bauvox/render/GlRenderer.hpp"

namespace bauvox::app {

/// `OUT_%04d.png`: the text around one %d (optionally zero-padded to a width).
struct PngPattern {
    std::string prefix, suffix;
    int width = 0;

    /// The file of frame @p frame.
    std::string fileFor(long long frame) const;
};

/// Where an animation goes: one MP4 (png unset) or a PNG sequence.
struct AnimationOutput {
    std::filesystem::path file;
    std::optional<PngPattern> png;
};

/// Parses `OUT.mp4` or `OUT_%04d.png` (the %d never handed to printf: the name is the user's text).
/// @throws UsageError naming what is wrong.
AnimationOutput parseAnimationOutput(const std::string& text);

/// Checks, before any file is read, that @p output can take frames of @p width x @p height: an MP4
/// (H.264, 4:2:0) needs both even. @throws UsageError saying so.
void checkAnimationSize(const AnimationOutput& output, int width, int height);

/// What rendering an animation's frames needs, the same for `bauvox animate` and the viewer's export.
struct AnimationFrames {
    SceneData data;
    Animation animation;
    /// The scene's camera, or the framed one of the first frame (an orbit turns about a fixed target).
    Camera baseCamera;
    double baseTime = 0.0;
    int width = 0, height = 0;
};

/// Loads the files of @p scene and fixes the base camera and time for @p animation (which may differ
/// from the scene's, e.g. another fps). @p width / @p height 0: the scene's render.size.
/// @throws FileError, SceneError from loading; Cancelled when @p progress says so.
AnimationFrames prepareAnimation(const Scene& scene, Animation animation, int width, int height,
                                 const ProgressCallback& progress = {});

/// Renders frames of one AnimationFrames, keeping the GL context (EGL, headless, current on the
/// constructing thread) and the renderer between frames. Use it on one thread only.
class AnimationFrameRenderer {
public:
    /// @p reference: the CPU reference renderer, else OpenGL. @throws GlUnavailable.
    AnimationFrameRenderer(const AnimationFrames& frames, bool reference);

    /// Frame @p frame (0-based) as `bauvox animate` renders it. @throws Error when the animated
    /// camera degenerates (reaches its target, looks along its up) or the renderer fails.
    Image render(long long frame);
    /// The renderer in use, for reports.
    std::string description() const;

private:
    const AnimationFrames& frames_;
    std::optional<render::EglContext> context_;
    std::optional<render::GlRenderer> gl_;
};

/// Renders frames @p first..@p last of @p frames in this process and writes them to @p output (an
/// MP4 is written beside and renamed when complete, so a cancelled or failed export leaves none).
/// @returns the files written. @throws FileError, Error; Cancelled when @p progress says so.
std::vector<std::filesystem::path> writeAnimation(const AnimationFrames& frames, const AnimationOutput& output, long long first,
                                                  long long last, bool reference, const ProgressCallback& progress = {});

}  // namespace bauvox::app
