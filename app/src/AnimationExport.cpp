#include "AnimationExport.hpp"

#include <algorithm>
#include <cctype>

#include <glm/geometric.hpp>

#include "Arguments.hpp"
#include "VideoWriter.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"

namespace bauvox::app {

namespace fs = std::filesystem;

namespace {

bool endsWith(const std::string& text, std::string_view end) {
    if (text.size() < end.size()) return false;
    return std::equal(end.begin(), end.end(), text.end() - static_cast<std::ptrdiff_t>(end.size()),
                      [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b)); });
}

PngPattern parsePngPattern(const std::string& text) {
    const std::size_t percent = text.find('%');
    const auto bad = [&](const std::string& why) {
        return UsageError("-o " + escapeForMessage(text) + ": " + why + " (write OUT_%04d.png: %d or %0Nd, N up to 9, once)");
    };
    if (percent == std::string::npos) throw bad("a PNG sequence needs the frame number in the name");
    std::size_t i = percent + 1;
    int width = 0;
    if (i < text.size() && text[i] == '0') {
        ++i;
        if (i >= text.size() || text[i] < '1' || text[i] > '9') throw bad("%0 wants a width digit");
        width = text[i] - '0';
        ++i;
    }
    if (i >= text.size() || text[i] != 'd') throw bad("only %d or %0Nd may follow %");
    PngPattern pattern{text.substr(0, percent), text.substr(i + 1), width};
    if (pattern.suffix.find('%') != std::string::npos) throw bad("more than one %");
    return pattern;
}

}  // namespace

std::string PngPattern::fileFor(long long frame) const {
    std::string digits = std::to_string(frame);
    if (digits.size() < static_cast<std::size_t>(width)) digits.insert(0, static_cast<std::size_t>(width) - digits.size(), '0');
    return prefix + digits + suffix;
}

AnimationOutput parseAnimationOutput(const std::string& text) {
    AnimationOutput output{text, std::nullopt};
    if (endsWith(text, ".png")) {
        output.png = parsePngPattern(text);
    } else if (!endsWith(text, ".mp4")) {
        throw UsageError("-o " + escapeForMessage(text) + ": write OUT.mp4 (a video) or OUT_%04d.png (one PNG per frame)");
    }
    return output;
}

void checkAnimationSize(const AnimationOutput& output, int width, int height) {
    if (!output.png && (width % 2 || height % 2)) {
        throw UsageError("an MP4 (H.264, 4:2:0) needs an even width and height, got " + std::to_string(width) + " x " + std::to_string(height));
    }
}

AnimationFrames prepareAnimation(const Scene& scene, Animation animation, int width, int height, const ProgressCallback& progress) {
    AnimationFrames frames;
    frames.animation = std::move(animation);
    frames.data = importers::loadSceneData(scene, progress);
    // The framed camera of the first frame stays the base: an orbit turns about a fixed target.
    const render::FrameSetup base = render::prepareFrame(frames.data, width, height);
    frames.baseCamera = base.camera;
    frames.baseTime = scene.time.current;
    frames.width = base.width;
    frames.height = base.height;
    return frames;
}

AnimationFrameRenderer::AnimationFrameRenderer(const AnimationFrames& frames, bool reference) : frames_(frames) {
    if (!reference) {
        context_.emplace();
        gl_.emplace();
        gl_->setPartIdsEnabled(false);  // video frames are never picked
    }
}

Image AnimationFrameRenderer::render(long long frame) {
    SceneData data = frames_.data;
    const FrameState state = frameState(frames_.animation, frames_.baseCamera, frames_.baseTime, frame);
    // Keys and actions are checked one by one when read; the curve between them can still bring
    // the camera onto its target or its up onto the view direction.
    const glm::dvec3 forward = state.camera.target - state.camera.position;
    if (glm::length(forward) < 1e-9 || glm::length(glm::cross(forward, state.camera.up)) < 1e-9 * glm::length(forward)) {
        throw Error("frame " + std::to_string(frame) + ": the animated camera reaches its target or looks along its up vector; move a keyframe");
    }
    applyFrameState(state, data.scene);
    const render::FrameSetup setup = render::prepareFrame(data, frames_.width, frames_.height);
    if (!gl_) return render::ReferenceRenderer().render(setup);
    gl_->render(setup);
    return gl_->readImage();
}

std::string AnimationFrameRenderer::description() const { return context_ ? context_->description() : "CPU reference renderer"; }

std::vector<fs::path> writeAnimation(const AnimationFrames& frames, const AnimationOutput& output, long long first, long long last,
                                     bool reference, const ProgressCallback& progress) {
    // The video file opens first, so that an unwritable output fails before any frame is rendered.
    std::optional<VideoWriter> video;
    if (!output.png) video.emplace(output.file, frames.width, frames.height, frames.animation.fps);
    AnimationFrameRenderer renderer(frames, reference);
    const double total = static_cast<double>(last - first + 1);
    std::vector<fs::path> written;
    for (long long f = first; f <= last; ++f) {
        reportProgress(progress, static_cast<double>(f - first) / total, "rendering frames");
        const Image image = renderer.render(f);
        if (video) {
            video->write(image);
        } else {
            written.emplace_back(output.png->fileFor(f));
            writePng(image, written.back());
        }
    }
    if (video) {
        reportProgress(progress, 1.0, "finishing the video");
        video->finish();
        written.push_back(output.file);
    }
    reportProgress(progress, 1.0, "done");
    return written;
}

}  // namespace bauvox::app
