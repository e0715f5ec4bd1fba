#include "ShaderLibrary.hpp"

#include <fstream>
#include <sstream>

#include "EmbeddedShaders.hpp"
#include "bauvox/core/Error.hpp"

namespace bauvox::render {

std::string ShaderLibrary::raw(const std::string& path) {
#ifdef BAUVOX_SHADER_SOURCE_DIR
    std::ifstream in(std::string(BAUVOX_SHADER_SOURCE_DIR) + "/" + path);
    if (!in) throw Error("shader " + path + " not found in " BAUVOX_SHADER_SOURCE_DIR);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
#else
    const auto& sources = embeddedShaderSources();
    const auto it = sources.find(path);
    if (it == sources.end()) throw Error("shader " + path + " is not embedded in this build");
    return std::string(it->second);
#endif
}

void ShaderLibrary::expand(const std::string& path, std::set<std::string>& seen, std::string& out) {
    if (!seen.insert(path).second) return;
    std::istringstream lines(raw(path));
    std::string line;
    while (std::getline(lines, line)) {
        const auto first = line.find_first_not_of(" \t");
        if (first != std::string::npos && line.compare(first, 8, "#include") == 0) {
            const auto open = line.find('"', first);
            const auto close = open == std::string::npos ? open : line.find('"', open + 1);
            if (close == std::string::npos) throw Error("shader " + path + ": malformed #include: " + line);
            expand(line.substr(open + 1, close - open - 1), seen, out);
            continue;
        }
        out += line;
        out += '\n';
    }
}

std::string ShaderLibrary::load(const std::string& path, const std::string& defines,
                                const std::map<std::string, std::string>& insertions) {
    std::set<std::string> seen;
    std::string expanded;
    expand(path, seen, expanded);
    std::string body;
    std::istringstream lines(expanded);
    std::string line;
    const std::string marker = "#pragma bauvox insert ";
    std::size_t used = 0;
    while (std::getline(lines, line)) {
        if (line.rfind(marker, 0) == 0) {
            const auto it = insertions.find(line.substr(marker.size()));
            if (it == insertions.end()) throw Error("shader " + path + ": nothing to insert for \"" + line + "\"");
            body += it->second;
            ++used;
        } else {
            body += line;
        }
        body += '\n';
    }
    if (used != insertions.size()) throw Error("shader " + path + " lacks an insertion point the renderer fills");
    // #version must stay the first line; the defines follow it.
    const auto versionEnd = body.find('\n');
    if (body.rfind("#version", 0) != 0 || versionEnd == std::string::npos) {
        throw Error("shader " + path + " must start with #version");
    }
    return body.substr(0, versionEnd + 1) + defines + body.substr(versionEnd + 1);
}

}  // namespace bauvox::render
