#include <cstdio>
#include <filesystem>

#include "Arguments.hpp"
#include "Commands.hpp"
#include "bauvox/samples/Samples.hpp"

namespace bauvox::app {

int runSamples(std::vector<std::string> raw) {
    Arguments args(std::move(raw));
    if (args.flag("help")) {
        std::puts("usage: bauvox samples DIR\n\nWrites the bundled sample scenes (scene.json, model, volumes) into DIR/<name>/:");
        for (const auto& s : samples::availableSamples()) std::printf("  %-18s %s\n", s.name.c_str(), s.description.c_str());
        return 0;
    }
    const auto positional = args.positionals(1, "DIR argument");
    for (const auto& scene : samples::writeSamples(positional[0])) {
        std::printf("%s\n", std::filesystem::absolute(scene).string().c_str());
    }
    return 0;
}

}  // namespace bauvox::app
