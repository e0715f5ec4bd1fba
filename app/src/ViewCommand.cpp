#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <QApplication>
#include <QElapsedTimer>
#include <QPixmap>
#include <QSaveFile>
#include <QSurfaceFormat>
#include <QTimer>

#include "Arguments.hpp"
#include "Commands.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "viewer/MainWindow.hpp"
#include "viewer/RenderView.hpp"

namespace bauvox::app {

namespace {

constexpr const char* kViewHelp = R"(usage: bauvox view [SCENE.json] [--screenshot FILE.png] [--size WxH] [--gpu-memory MB]

Opens the viewer (needs a display; `bauvox render` makes images without one).

  --screenshot FILE   open the window, load the scene, render it once at full quality, save a
                      picture of the whole window as FILE (PNG) and exit
  --size WxH          the window's size (default 1280x800)
  --gpu-memory MB     the GPU memory budget of brick pools (default: the scene's render.gpu_memory_mb,
                      else half what the driver reports, else none); bricks beyond it stream
  --trusted           read the files in this process, not in the limited reader process
                      (for files you trust; docs/design.md, "The reader process")
)";

/// Longest a screenshot may wait for the scene's files and the first full-quality frame.
constexpr int kScreenshotTimeoutMs = 10 * 60 * 1000;

bool envSet(const char* name) {
    const char* v = std::getenv(name);
    return v && *v;
}

}  // namespace

bool displayAvailable() { return envSet("DISPLAY") || envSet("WAYLAND_DISPLAY") || envSet("QT_QPA_PLATFORM"); }

int runView(std::vector<std::string> raw) {
    Arguments args(std::move(raw));
    if (args.flag("help")) {
        std::fputs(kViewHelp, stdout);
        return 0;
    }
    const auto screenshot = args.option("screenshot");
    const auto size = args.option("size");
    const std::optional<std::uint64_t> gpuMemory = gpuMemoryBudget(args.option("gpu-memory"), Scene{});
    importers::setTrustedReads(args.flag("trusted"));
    const auto positional = args.positionals(0, 1, "SCENE argument");
    int width = 0, height = 0;
    if (size) std::tie(width, height) = parseSize(*size);
    if (screenshot && std::filesystem::path(*screenshot).extension() != ".png") {
        throw UsageError("--screenshot wants a .png file, got \"" + *screenshot + "\"");
    }
    if (!displayAvailable()) {
        throw Error("the viewer needs a display (neither DISPLAY nor WAYLAND_DISPLAY is set); "
                    "`bauvox render` renders without one");
    }

    // The renderer needs OpenGL 4.5 core; every context Qt makes (the view's included) gets it.
    QSurfaceFormat format;
    format.setVersion(4, 5);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    QSurfaceFormat::setDefaultFormat(format);
    QCoreApplication::setOrganizationName(QStringLiteral("bauvox"));
    QCoreApplication::setApplicationName(QStringLiteral("bauvox"));
    static int argc = 1;
    static char name[] = "bauvox";
    static char* argv[] = {name, nullptr};
    QApplication application(argc, argv);

    MainWindow window;
    if (gpuMemory) window.view()->setGpuMemoryOverride(gpuMemory);
    bool failed = false;
    if (screenshot) {
        window.setErrorReporter([&](const QString& title, const QString& message) {
            std::fprintf(stderr, "bauvox: error: %s: %s\n", title.toLocal8Bit().constData(), message.toLocal8Bit().constData());
            failed = true;
        });
    }
    window.resize(width > 0 ? width : 1280, height > 0 ? height : 800);
    window.show();
    // A viewer that ended without closing left unsaved changes behind: offer them first.
    const bool restored = !screenshot && window.offerRecovery();
    if (!restored && !positional.empty() && !window.openScene(positional[0])) {
        if (screenshot) return 1;
    }
    if (!screenshot) return application.exec();

    // Wait until every file is loaded, then for a full-quality frame drawn after that.
    int framesWhenIdle = -1;
    QElapsedTimer clock;
    clock.start();
    QTimer poll;
    int exitCode = 0;
    QObject::connect(&poll, &QTimer::timeout, [&] {
        if (clock.elapsed() > kScreenshotTimeoutMs) {
            std::fprintf(stderr, "bauvox: error: the scene did not finish loading and rendering in time\n");
            exitCode = 1;
            application.quit();
            return;
        }
        RenderView* view = window.view();
        if (window.isBusy()) return;
        if (framesWhenIdle < 0) {
            framesWhenIdle = view->frameCount();
            view->update();
            return;
        }
        if (view->frameCount() <= framesWhenIdle || !view->lastFrameFullQuality()) {
            view->update();
            return;
        }
        poll.stop();
        const QImage image = window.grabWindow();
        QSaveFile file(QString::fromStdString(*screenshot));
        if (!file.open(QIODevice::WriteOnly) || !image.save(&file, "PNG") || !file.commit()) {
            std::fprintf(stderr, "bauvox: error: %s: cannot write the screenshot\n", screenshot->c_str());
            exitCode = 1;
        } else {
            std::printf("%s\n", std::filesystem::absolute(*screenshot).string().c_str());
            if (!view->renderError().isEmpty()) {
                std::fprintf(stderr, "bauvox: error: the view could not render: %s\n", view->renderError().toLocal8Bit().constData());
                exitCode = 1;
            }
            if (failed) exitCode = 1;
        }
        application.quit();
    });
    poll.start(50);
    application.exec();
    return exitCode;
}

}  // namespace bauvox::app
