#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <optional>

#include "AnimationExport.hpp"
#include "Arguments.hpp"
#include "Commands.hpp"
#include "ProcessGroup.hpp"
#include "ProgressBar.hpp"
#include "SceneOverrides.hpp"
#include "VideoWriter.hpp"
#include "bauvox/core/Animation.hpp"
#include "bauvox/core/Image.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/importers/ReaderProcess.hpp"

namespace bauvox::app {

namespace {

namespace fs = std::filesystem;

constexpr const char* kAnimateHelp = R"(usage: bauvox animate SCENE.json -o OUT.mp4 | -o OUT_%04d.png [--fps N] [--size WxH] [--frames A:B] [--reference]

Renders the scene's animation (its "animation" object, docs/animation.md) headless, frame by
frame, as `bauvox render` renders one picture, and writes an H.264 MP4 or one PNG per frame.

  -o, --output FILE   OUT.mp4: one video (even width and height); OUT_%04d.png: one PNG per frame,
                      %d / %0Nd replaced by the frame number (the animation's, from 0)
  --fps N             frames per second, 1..240 (default: the animation's); with a duration the
                      frame count follows, with "frames" the video gets shorter or longer
  --size WxH          image size (default: the scene's render.size)
  --frames A:B        only frames A to B, both included (A: or :B leave one end open); for PNGs
                      this lets the tasks of a batch job array share one sequence
  --reference         use the CPU reference renderer instead of OpenGL
  --trusted           read the files in this process, not in the limited reader process

Under MPI (`mpirun -n N bauvox animate ...`, when bauvox was built with MPI) the frames are split
over the ranks: rank r renders frames A+r, A+r+N, ...; rank 0 writes the video in frame order, or
each rank writes its own PNGs. The result is the same file(s) byte for byte as one process writes.
)";

/// Frames [first, last] of @p count from "A:B" (A: and :B open at one end).
std::pair<long long, long long> parseFrameRange(const std::string& text, long long count) {
    const std::size_t colon = text.find(':');
    if (colon == std::string::npos) throw UsageError("--frames wants A:B (frames A to B, both included), got " + escapeForMessage(text));
    const auto number = [&](const std::string& part, long long fallback) {
        if (part.empty()) return fallback;
        std::size_t used = 0;
        long long v = -1;
        try {
            v = std::stoll(part, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != part.size() || v < 0) throw UsageError("--frames " + escapeForMessage(text) + ": " + escapeForMessage(part) + " is not a frame number");
        return v;
    };
    const long long first = number(text.substr(0, colon), 0);
    const long long last = number(text.substr(colon + 1), count - 1);
    if (first > last) throw UsageError("--frames " + escapeForMessage(text) + ": the first frame is after the last");
    if (last >= count) {
        throw UsageError("--frames " + escapeForMessage(text) + ": the animation has " + std::to_string(count) + " frames (0.." +
                         std::to_string(count - 1) + ")");
    }
    return {first, last};
}

/// What one process needs to render frames: set up identically on every rank.
struct AnimationJob {
    AnimationOutput output;
    bool reference = false;
    AnimationFrames frames;
    long long first = 0, last = 0;
};

AnimationJob setUp(std::vector<std::string> raw) {
    Arguments args(std::move(raw));
    AnimationJob job;
    const auto output = args.option("output", "o");
    const auto fps = args.option("fps");
    const auto size = args.option("size");
    const auto frames = args.option("frames");
    job.reference = args.flag("reference");
    importers::setTrustedReads(args.flag("trusted"));
    const auto positional = args.positionals(1, "SCENE argument");
    if (!output) throw UsageError("missing -o OUT.mp4 or -o OUT_%04d.png");
    job.output = parseAnimationOutput(*output);
    int fpsValue = 0;
    if (fps) {
        std::size_t used = 0;
        try {
            fpsValue = std::stoi(*fps, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != fps->size() || !schema::kAnimationFps.allows(fpsValue)) {
            throw UsageError("--fps wants a whole number of frames per second in 1..240, got " + escapeForMessage(*fps));
        }
    }
    int width = 0, height = 0;
    if (size) std::tie(width, height) = parseSize(*size);

    const fs::path sceneFile = positional[0];
    Scene description = readSceneFile(sceneFile);
    if (!description.animation) throw FileError(sceneFile, "has no \"animation\" object to render (docs/scene-format.md, \"animation\")");
    Animation animation = *description.animation;
    if (fps) {
        try {
            animation = withFps(animation, fpsValue);
        } catch (const Error& e) {
            throw UsageError(std::string("--fps ") + *fps + ": " + e.what());
        }
    }
    std::tie(job.first, job.last) = frames ? parseFrameRange(*frames, animation.frameCount)
                                           : std::pair<long long, long long>{0, animation.frameCount - 1};
    const int checkWidth = width ? width : description.render.width;
    const int checkHeight = height ? height : description.render.height;
    try {
        checkAnimationSize(job.output, checkWidth, checkHeight);
    } catch (const UsageError& e) {
        throw UsageError(std::string(e.what()) + " (--size)");
    }
    job.frames = prepareAnimation(description, std::move(animation), width, height);
    return job;
}

/// The rank that renders frame @p frame: frames go round the ranks so that rank 0, writing the
/// video in order, always has the next frame coming.
int ownerOf(const AnimationJob& job, long long frame, int ranks) { return static_cast<int>((frame - job.first) % ranks); }

/// Renders this rank's frames and writes them (rank 0 the video, every rank its PNGs).
void renderFrames(const AnimationJob& job, const ProcessGroup& group, ProgressBar& bar) {
    // The video file opens first, so that an unwritable output fails before any frame is rendered.
    const AnimationFrames& frames = job.frames;
    std::optional<VideoWriter> video;
    if (!job.output.png && group.rank() == 0) video.emplace(job.output.file, frames.width, frames.height, frames.animation.fps);
    AnimationFrameRenderer renderer(frames, job.reference);
    const long long total = job.last - job.first + 1;
    const auto progress = bar.callback();
    const auto start = std::chrono::steady_clock::now();
    long long done = 0;
    std::string encoder;
    if (job.output.png) {
        for (long long f = job.first; f <= job.last; ++f) {
            if (ownerOf(job, f, group.size()) != group.rank()) continue;
            const fs::path file = job.output.png->fileFor(f);
            writePng(renderer.render(f), file);
            std::printf("%s\n", fs::absolute(file).string().c_str());
            // This rank's share is about 1 / size of the frames.
            progress(std::min(1.0, static_cast<double>(++done * group.size()) / static_cast<double>(total)), "rendering frames");
        }
    } else if (group.rank() == 0) {
        encoder = video->encoderName();
        for (long long f = job.first; f <= job.last; ++f) {
            const int owner = ownerOf(job, f, group.size());
            video->write(owner == 0 ? renderer.render(f) : group.receive(owner, frames.width, frames.height));
            progress(static_cast<double>(++done) / static_cast<double>(total), "rendering frames");
        }
        video->finish();
        std::printf("%s\n", fs::absolute(job.output.file).string().c_str());
    } else {
        for (long long f = job.first; f <= job.last; ++f) {
            if (ownerOf(job, f, group.size()) == group.rank()) group.send(renderer.render(f), 0);
        }
    }
    bar.finish();
    if (group.rank() == 0) {
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::fprintf(stderr, "bauvox: animated frames %lld..%lld (%lld at %d frames/s, %.3f s of video) at %d x %d with %s%s%s on %d process%s in %.2f s\n",
                     job.first, job.last, total, frames.animation.fps, static_cast<double>(total) / frames.animation.fps, frames.width, frames.height,
                     renderer.description().c_str(), encoder.empty() ? "" : ", encoded with ", encoder.c_str(), group.size(),
                     group.size() == 1 ? "" : "es", seconds);
    }
}

}  // namespace

int runAnimate(std::vector<std::string> raw) {
    if (std::find(raw.begin(), raw.end(), "--help") != raw.end()) {
        std::fputs(kAnimateHelp, stdout);
        std::printf("\nthis bauvox: MPI: %s\n", ProcessGroup::mpiBuiltIn() ? "built in" : "not built in (cmake found no MPI)");
        return 0;
    }
    ProcessGroup group;
    // Every rank sets up alike; if one fails (a bad argument fails them all, a missing file perhaps
    // one), all stop before any frame is rendered, and the failure is told once.
    std::optional<AnimationJob> job;
    std::exception_ptr failure;
    try {
        job = setUp(std::move(raw));
        if (group.rank() == 0) reportResolvedDefaults(job->frames.data);
    } catch (...) {
        failure = std::current_exception();
    }
    const std::vector<bool> ok = group.gather(!failure);
    if (failure) {
        if (group.rank() == 0 || ok[0]) std::rethrow_exception(failure);
        return 1;  // rank 0 failed too and says why
    }
    const auto failed = std::find(ok.begin(), ok.end(), false);
    if (failed != ok.end()) {
        if (group.rank() == 0) std::fprintf(stderr, "bauvox: error: rank %d could not start (its message above)\n", static_cast<int>(failed - ok.begin()));
        return 1;
    }

    ProgressBar bar(stderr, group.rank() == 0 && ProgressBar::interactive(stderr));
    if (group.size() == 1) {
        renderFrames(*job, group, bar);
        return 0;
    }
    try {
        renderFrames(*job, group, bar);
    } catch (const std::exception& e) {
        // The other ranks wait for this one's frames: end them all.
        std::fprintf(stderr, "bauvox: error: rank %d: %s\n", group.rank(), e.what());
        group.abort(1);
    }
    return 0;
}

}  // namespace bauvox::app
