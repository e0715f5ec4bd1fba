// bauvox: the command-line entry point. Each subcommand lives in its own *Command.cpp.

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

#include "Arguments.hpp"
#include "Commands.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/importers/ReaderProcess.hpp"

#ifndef BAUVOX_VERSION
#define BAUVOX_VERSION "unknown"
#endif

namespace {

constexpr const char* kUsage = R"(bauvox: building models with registered 3D measurement and simulation data

usage: bauvox <command> [options]      (bauvox <command> --help for each)

commands:
  render SCENE.json -o OUT.png [--size WxH] [--reference] [--layer NAME --mode MODE ...]
                       render a scene headless to a PNG (OpenGL through EGL, or the CPU reference)
  animate SCENE.json -o OUT.mp4 | -o OUT_%04d.png [--fps N] [--size WxH] [--frames A:B]
                       render the scene's animation headless to an H.264 MP4 or PNGs; under
                       mpirun the frames are split over the ranks
  bench SCENE.json [--size WxH] [--frames N]
                       benchmark: render N frames orbiting the camera, print one JSON line
  samples DIR          write the bundled sample scenes into DIR
  info FILE [--json]   what a file holds (volume, building model, HDF5 tree)
  import IN -o OUT.vdb convert a volume file (HDF5, VDB, Fluent, NRRD, MetaImage, VTK, raw) or a
                       measurement (point cloud, GPR survey or profile) into a .vdb or .h5 volume
  register [VOLUME] --points CP.csv [--model rigid|similarity|affine] [-o OUT.vdb] [--json]
                       control points -> transform, with residuals; writes the registered volume
  view [SCENE.json] [--screenshot FILE.png] [--size WxH]
                       open the viewer (bauvox with no command does too, when there is a display)

options:
  --help               this text
  --version            the version
)";

}  // namespace

int main(int argc, char** argv) {
    // The reader process (internal, not in the usage): one read under limits, answered on stdout.
    if (argc == 2 && std::string_view(argv[1]) == "__reader") return bauvox::importers::runReaderProcess();
    if (argc == 3 && std::string_view(argv[1]) == "__reader-server") return bauvox::importers::runReaderServer(argv[2]);
    // Every read of a user's file runs in a child: bauvox-reader beside this executable (the
    // readers without Qt and the renderer: a faster start), else this executable itself.
    {
        std::error_code ec;
        const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
        if (!ec) {
            const std::filesystem::path reader = self.parent_path() / "bauvox-reader";
            bauvox::importers::setReaderExecutable(::access(reader.c_str(), X_OK) == 0 ? reader : self);
        }
    }
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() && bauvox::app::displayAvailable()) args.push_back("view");
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
        std::fputs(kUsage, args.empty() ? stderr : stdout);
        return args.empty() ? 2 : 0;
    }
    if (args[0] == "--version") {
        std::printf("bauvox %s\n", BAUVOX_VERSION);
        return 0;
    }
    const std::string command = args[0];
    args.erase(args.begin());
    // The reader's fork server starts now, beside bauvox's own start, for the commands that read
    // files (not for --trusted reads, which start it only when VTK's part needs it).
    if ((command == "info" || command == "import" || command == "render" || command == "view" || command == "register" ||
         command == "bench" || command == "animate") &&
        std::find(args.begin(), args.end(), "--trusted") == args.end()) {
        bauvox::importers::startReaderServer();
    }
    try {
        if (command == "render") return bauvox::app::runRender(std::move(args));
        if (command == "animate") return bauvox::app::runAnimate(std::move(args));
        if (command == "samples") return bauvox::app::runSamples(std::move(args));
        if (command == "bench") return bauvox::app::runBench(std::move(args));
        if (command == "import") return bauvox::app::runImport(std::move(args));
        if (command == "register") return bauvox::app::runRegister(std::move(args));
        if (command == "info") return bauvox::app::runInfo(std::move(args));
        if (command == "view") return bauvox::app::runView(std::move(args));
        std::fprintf(stderr, "bauvox: error: unknown command \"%s\" (see bauvox --help)\n", command.c_str());
        return 2;
    } catch (const bauvox::app::UsageError& e) {
        std::fprintf(stderr, "bauvox: error: %s (see bauvox %s --help)\n", e.what(), command.c_str());
        return 2;
    } catch (const bauvox::Error& e) {
        std::fprintf(stderr, "bauvox: error: %s\n", e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "bauvox: error: out of memory\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bauvox: error: internal error: %s\n", e.what());
        return 3;
    }
}
