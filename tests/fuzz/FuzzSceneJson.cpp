// libFuzzer harness: the scene JSON parser (docs/scene-format.md) and its writer. Besides the
// sanitizers, it checks a property: a scene that parses writes out as JSON that parses back to a
// scene writing the same text (writing is a fixed point), so nothing read is lost or changed.
#include <cstdlib>
#include <cstdio>
#include <string_view>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneJson.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const std::filesystem::path base = "/fuzz/scenes";
    bauvox::Scene scene;
    try {
        scene = bauvox::parseScene(text, base);
    } catch (const bauvox::Error&) {
        return 0;  // expected: bad input gives a typed error with the JSON path
    }
    const std::string written = bauvox::sceneToJson(scene, base);
    std::string rewritten;
    try {
        rewritten = bauvox::sceneToJson(bauvox::parseScene(written, base), base);
    } catch (const bauvox::Error& e) {
        std::fprintf(stderr, "a written scene does not parse back: %s\n%s\n", e.what(), written.c_str());
        std::abort();
    }
    if (rewritten != written) {
        std::fprintf(stderr, "writing a scene is not a fixed point:\n%s\n---\n%s\n", written.c_str(), rewritten.c_str());
        std::abort();
    }
    return 0;
}
