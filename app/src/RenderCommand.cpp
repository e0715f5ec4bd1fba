#include <chrono>
#include <cstdio>
#include <filesystem>

#include "Arguments.hpp"
#include "Commands.hpp"
#include "SceneOverrides.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/core/Image.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/render/EglContext.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "bauvox/render/GlRenderer.hpp"
#include "bauvox/render/ReferenceRenderer.hpp"

namespace bauvox::app {

namespace {
constexpr const char* kRenderHelp = R"(usage: bauvox render SCENE.json -o OUT.png [--size WxH] [--reference] [--gpu-memory MB] [overrides]

Renders a scene headless (OpenGL 4.5 through EGL, no display needed) and writes a PNG.

  -o, --output FILE   the PNG to write
  --size WxH          image size (default: the scene's render.size)
  --reference         use the CPU reference renderer instead of OpenGL
  --gpu-memory MB     the GPU memory budget of brick pools (default: render.gpu_memory_mb, else half
                      what the driver reports, else none); layers kept as bricks beyond it stream,
                      and the image is drawn again until no brick stands in
  --trusted           read the files in this process, not in the limited reader process
                      (for files you trust; docs/design.md, "The reader process")

overrides, for quick looks (the scene file is not changed):
)";
}  // namespace

int runRender(std::vector<std::string> raw) {
    Arguments args(std::move(raw));
    if (args.flag("help")) {
        std::fputs(kRenderHelp, stdout);
        std::fputs(SceneOverrides::help(), stdout);
        return 0;
    }
    const auto output = args.option("output", "o");
    const auto size = args.option("size");
    const bool reference = args.flag("reference");
    const auto gpuMemory = args.option("gpu-memory");
    importers::setTrustedReads(args.flag("trusted"));
    const SceneOverrides overrides = SceneOverrides::parse(args);
    const auto positional = args.positionals(1, "SCENE argument");
    if (!output) throw UsageError("missing -o OUT.png");
    int width = 0, height = 0;
    if (size) std::tie(width, height) = parseSize(*size);

    const auto start = std::chrono::steady_clock::now();
    Scene description = readSceneFile(positional[0]);
    overrides.apply(description);
    const std::optional<std::uint64_t> budget = gpuMemoryBudget(gpuMemory, description);
    const SceneData scene = importers::loadSceneData(description);
    reportResolvedDefaults(scene);
    const render::FrameSetup frame = render::prepareFrame(scene, width, height);
    Image image;
    std::string renderer;
    if (reference) {
        image = render::ReferenceRenderer().render(frame);
        renderer = "CPU reference renderer";
    } else {
        render::EglContext context;
        renderer = context.description();
        render::GlRenderer gl;
        gl.setPartIdsEnabled(false);  // nothing picks in a rendered image
        if (budget) gl.setGpuMemoryBudget(*budget);
        const int draws = gl.renderExact(frame);
        if (draws > 1) {
            std::fprintf(stderr, "bauvox: streamed bricks under the GPU memory budget of %.0f MiB: exact after %d draws\n",
                         static_cast<double>(gl.gpuMemoryBudget()) / (1024.0 * 1024.0), draws);
        }
        image = gl.readImage();
    }
    writePng(image, *output);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "bauvox: rendered %d x %d with %s in %.2f s\n", frame.width, frame.height, renderer.c_str(), seconds);
    std::printf("%s\n", std::filesystem::absolute(*output).string().c_str());
    return 0;
}

}  // namespace bauvox::app
