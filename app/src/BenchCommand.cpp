// `bauvox bench`: a benchmark, not a test. Renders N frames of a scene with the camera orbiting
// slowly about its target and prints one JSON line with the timings.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "Arguments.hpp"
#include "Commands.hpp"
#include "SceneOverrides.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/core/TimeLine.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/render/EglContext.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/GlRenderer.hpp"
#include "bauvox/render/RayStatistics.hpp"

namespace bauvox::app {

namespace {

constexpr const char* kBenchHelp = R"(usage: bauvox bench SCENE.json [--size WxH] [--frames N] [--warmup K] [--azimuth DEG] [overrides]

Renders N frames headless with the camera orbiting about its up axis through its target by DEG degrees per frame
(default 1) after K untimed warm-up frames (default 2; the first uploads the volumes), and prints
one JSON line:
  {"size":[w,h],"frames":n,"ms_median":..,"ms_min":..,"fps":..,"msamples_per_s":..,
   "passes":{"mesh":ms,"volume":ms},"first_ms":..,"renderer":"..."}
ms_* are wall-clock times per frame including glFinish; passes are GPU timer medians; fps is
1000 / ms_median; msamples_per_s counts the volume samples along the rays (up to the mesh or the
nearest bounded hit) per second at the median frame time.

  --size WxH      image size (default: the scene's render.size)
  --frames N      timed frames (default 16)
  --warmup K      untimed frames first (default 2)
  --azimuth DEG   orbit per frame, degrees (default 1)
  --no-skipping   turn empty-space skipping off (the picture is the same; for comparisons)
  --coarse-skipping
                  skip empty space by the coarse level of 4^3 blocks too, not only by 8^3 blocks
                  (dense layers; the picture is the same; off by default: on llvmpipe it cost more
                  than it saved, see docs/performance.md)
  --bricked       draw every layer from bricks (a brick pool through a page table), not only those
                  longer than the GPU's 3D texture size (the picture is the same; for comparisons)
  --interactive F the viewer's interactive frames F (2, 4 or 8) times coarser along the rays: the
                  step F times as long through mip level log2(F) of dense layers (their levels made
                  at upload, in first_ms); give the reduced --size the viewer would draw
  --no-lod        with --interactive: the longer step only, at level 0 (for comparisons)

"empty_space_skipping" lists, per layer, whether its rays skipped empty blocks in the last frame;
"bricked", whether it was drawn from bricks; "gpu_volume_bytes" the volume textures held on the GPU.

  --gpu-memory MB the GPU memory budget of brick pools (default: render.gpu_memory_mb, else half what
                  the driver reports, else none). With layers streamed under it, the first view is
                  drawn again until exact (counted in the warm-up) and the line has
                  {"streaming":{"budget_bytes":..,"slots":..,"bricks":..,"frames_until_exact":..,
                   "uploads_per_frame_median":..,"uploads_per_frame_max":..,"uploads":..,"evictions":..,
                   "inexact_frames":..}}: the timed frames are drawn once each, as the viewer shows
                  them while bricks stream (a frame's time includes its uploads); frames_until_exact
                  is null, with "shortfall" saying why, when the first view needs more bricks at
                  once than the budget holds

  --time-series   play the scene's time line instead of orbiting: frame k shows the k-th scene time
                  at which a visible layer reaches one of its steps (in a loop), with the next
                  step prefetched while the frame is shown (the viewer's playback); prints
                  {"time_series":{"steps":n,"steps_per_s":..,"ms_median":..,"ms_max":..,
                   "render_ms_median":..,"playback_vs_render":..,"prefetched":k,"uploaded_in_frame":m},...}
                  where render_ms_median is the same frame with the time held (no step change) and
                  playback_vs_render = render_ms_median / ms_median (1: playback at the render rate)
  --no-prefetch   with --time-series: upload each step when its frame needs it (for comparisons)
)";

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int parseCount(const std::optional<std::string>& text, int fallback, const char* option, int lo) {
    if (!text) return fallback;
    try {
        std::size_t used = 0;
        const int v = std::stoi(*text, &used);
        if (used != text->size() || v < lo || v > 100000) throw std::invalid_argument("range");
        return v;
    } catch (const std::exception&) {
        throw UsageError(std::string(option) + " wants a whole number >= " + std::to_string(lo) + ", got \"" + *text + "\"");
    }
}

/// The camera turned by @p degrees about its up vector through its target (VTK's Azimuth).
Camera orbited(const Camera& base, double degrees) {
    Camera c = base;
    const glm::dmat4 turn = glm::rotate(glm::dmat4(1.0), glm::radians(degrees), glm::normalize(base.up));
    c.position = base.target + glm::dvec3(turn * glm::dvec4(base.position - base.target, 0.0));
    return c;
}

/// `--time-series`: plays the scene's step times (in a loop) at a fixed camera, one frame per step,
/// prefetching the next step while each frame is shown, and compares with the same frame redrawn
/// at a held time.
int benchTimeSeries(SceneData& scene, const render::FrameSetup& base, render::GlRenderer& renderer,
                    const render::EglContext& context, int frames, bool prefetch) {
    using Clock = std::chrono::steady_clock;
    const std::vector<double> times = sceneStepTimes(scene);
    if (times.size() < 2) throw UsageError("--time-series needs a visible layer with several time steps that is not frozen");
    const auto frameAt = [&](double t) {
        scene.scene.time.current = t;
        return render::prepareFrame(scene, base.width, base.height);
    };
    // The render rate: the first step's frame, drawn again and again (its textures stay resident).
    std::vector<double> held;
    const render::FrameSetup first = frameAt(times[0]);
    renderer.render(first);
    for (int k = 0; k < frames; ++k) {
        const auto t = Clock::now();
        renderer.render(first);
        renderer.readImage();
        held.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
    }
    // Playback: a frame per step. Each frame's time counts its render and the prefetch of the next
    // step that follows it (what the viewer does between two frames).
    const std::size_t hitsBefore = renderer.prefetchHits(), missesBefore = renderer.textureMisses();
    std::vector<double> wall;
    const auto start = Clock::now();
    for (int k = 0; k < frames; ++k) {
        const auto t = Clock::now();
        renderer.render(frameAt(times[static_cast<std::size_t>(k) % times.size()]));
        renderer.readImage();
        if (prefetch) renderer.prefetch(frameAt(times[static_cast<std::size_t>(k + 1) % times.size()]));
        wall.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
    }
    const double total = std::chrono::duration<double>(Clock::now() - start).count();
    const double msMedian = median(wall);
    nlohmann::ordered_json out;
    out["size"] = {base.width, base.height};
    out["frames"] = frames;
    out["time_series"] = {{"steps", times.size()},
                          {"steps_per_s", frames / total},
                          {"ms_median", msMedian},
                          {"ms_max", *std::max_element(wall.begin(), wall.end())},
                          {"render_ms_median", median(held)},
                          {"playback_vs_render", median(held) / msMedian},
                          {"prefetch", prefetch},
                          {"prefetched", renderer.prefetchHits() - hitsBefore},
                          {"uploaded_in_frame", renderer.textureMisses() - missesBefore}};
    out["layers"] = base.layers.size();
    out["renderer"] = context.description();
    std::printf("%s\n", out.dump().c_str());
    return 0;
}

}  // namespace

int runBench(std::vector<std::string> raw) {
    Arguments args(std::move(raw));
    if (args.flag("help")) {
        std::fputs(kBenchHelp, stdout);
        std::fputs(SceneOverrides::help(), stdout);
        return 0;
    }
    const auto size = args.option("size");
    const int frames = parseCount(args.option("frames"), 16, "--frames", 1);
    const int warmup = parseCount(args.option("warmup"), 2, "--warmup", 1);
    const auto azimuthText = args.option("azimuth");
    const bool noSkipping = args.flag("no-skipping");
    const bool coarseSkipping = args.flag("coarse-skipping");
    const bool bricked = args.flag("bricked");
    const bool timeSeries = args.flag("time-series");
    const bool noPrefetch = args.flag("no-prefetch");
    const int interactive = parseCount(args.option("interactive"), 1, "--interactive", 1);
    const bool noLevelOfDetail = args.flag("no-lod");
    if (interactive != 1 && interactive != 2 && interactive != 4 && interactive != 8) throw UsageError("--interactive wants 2, 4 or 8");
    if (noLevelOfDetail && interactive == 1) throw UsageError("--no-lod goes with --interactive");
    if (timeSeries && interactive > 1) throw UsageError("--interactive orbits: it does not go with --time-series");
    const auto gpuMemory = args.option("gpu-memory");
    const SceneOverrides overrides = SceneOverrides::parse(args);
    const auto positional = args.positionals(1, "SCENE argument");
    double azimuth = 1.0;
    if (azimuthText) {
        try {
            azimuth = std::stod(*azimuthText);
        } catch (const std::exception&) {
            throw UsageError("--azimuth wants a number of degrees");
        }
    }
    int width = 0, height = 0;
    if (size) std::tie(width, height) = parseSize(*size);

    Scene description = readSceneFile(positional[0]);
    overrides.apply(description);
    const std::optional<std::uint64_t> budget = gpuMemoryBudget(gpuMemory, description);
    SceneData scene = importers::loadSceneData(description);
    render::FrameSetup base = render::prepareFrame(scene, width, height);
    scene.scene.camera = base.camera;  // a framed camera stays fixed while orbiting
    render::coarsenForInteraction(base, interactive);

    render::EglContext context;
    render::GlRenderer renderer;
    renderer.setTimingEnabled(true);
    renderer.setEmptySpaceSkipping(!noSkipping);
    renderer.setCoarseSkipping(coarseSkipping);
    if (bricked) renderer.setBricking(render::Bricking::Always);
    renderer.setLevelOfDetail(interactive > 1 && !noLevelOfDetail);
    if (budget) renderer.setGpuMemoryBudget(*budget);
    using Clock = std::chrono::steady_clock;
    double firstMs = 0.0;
    for (int k = 0; k < warmup; ++k) {
        const auto t = Clock::now();
        renderer.render(base);
        renderer.readImage();  // waits for the GPU
        if (k == 0) firstMs = std::chrono::duration<double, std::milli>(Clock::now() - t).count();
    }
    // Streamed: the first view drawn until exact, from the draws the warm-up made (at least one).
    int framesUntilExact = 0;
    std::string shortfall;  // why the first view has no exact frame under the budget
    if (renderer.lastStreaming().layers > 0 && renderer.lastStreaming().exact) {
        framesUntilExact = warmup;
    } else if (renderer.lastStreaming().layers > 0) {
        try {
            framesUntilExact = warmup + renderer.renderExact(base);
        } catch (const Error& e) {
            framesUntilExact = -1;
            shortfall = e.what();
        }
    }
    if (timeSeries) return benchTimeSeries(scene, base, renderer, context, frames, !noPrefetch);
    std::vector<double> wall, mesh, volume, uploads;
    std::uint64_t samples = 0;
    std::size_t evictions = 0, inexact = 0;
    render::BrickStreaming streaming;
    for (int k = 0; k < frames; ++k) {
        scene.scene.camera = orbited(base.camera, azimuth * (k + 1));
        render::FrameSetup frame = render::prepareFrame(scene, base.width, base.height);
        render::coarsenForInteraction(frame, interactive);
        const auto t = Clock::now();
        renderer.render(frame);  // with timing on, this waits for the GPU's queries (a finish)
        wall.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
        mesh.push_back(renderer.lastTimings().meshMs);
        volume.push_back(renderer.lastTimings().volumeMs);
        streaming = renderer.lastStreaming();
        uploads.push_back(static_cast<double>(streaming.uploaded));
        evictions += streaming.evicted;
        if (!streaming.exact) ++inexact;
        samples += render::countRaySamples(frame, renderer.readDistances());
    }
    const double msMedian = median(wall);
    nlohmann::ordered_json out;
    out["size"] = {base.width, base.height};
    out["frames"] = frames;
    out["ms_median"] = msMedian;
    out["ms_min"] = *std::min_element(wall.begin(), wall.end());
    out["fps"] = 1000.0 / msMedian;
    out["msamples_per_s"] = static_cast<double>(samples) / frames / (msMedian * 1e-3) / 1e6;
    out["passes"] = {{"mesh", median(mesh)}, {"volume", median(volume)}};
    out["first_ms"] = firstMs;
    out["layers"] = base.layers.size();
    out["empty_space_skipping"] = renderer.lastEmptySpaceSkipping();
    out["bricked"] = renderer.lastBricked();
    out["gpu_volume_bytes"] = renderer.residentVolumeBytes();
    if (interactive > 1) out["interactive"] = {{"factor", interactive}, {"detail_level", base.detailLevel}, {"mip_levels", !noLevelOfDetail}};
    if (streaming.layers > 0) {
        out["streaming"] = {{"budget_bytes", renderer.gpuMemoryBudget()},
                            {"slots", streaming.slotCount},
                            {"bricks", streaming.bricks},
                            {"frames_until_exact", framesUntilExact >= 0 ? nlohmann::ordered_json(framesUntilExact) : nlohmann::ordered_json()},
                            {"uploads_per_frame_median", median(uploads)},
                            {"uploads_per_frame_max", *std::max_element(uploads.begin(), uploads.end())},
                            {"uploads", std::accumulate(uploads.begin(), uploads.end(), 0.0)},
                            {"evictions", evictions},
                            {"inexact_frames", inexact}};
        if (!shortfall.empty()) out["streaming"]["shortfall"] = shortfall;
    }
    out["renderer"] = context.description();
    std::printf("%s\n", out.dump().c_str());
    return 0;
}

}  // namespace bauvox::app
