#pragma once

#include <map>
#include <set>
#include <string>

namespace bauvox::render {

/// Hands out shader sources with `#include "path"` lines expanded (each file once), the
/// renderer's `#define`s inserted after `#version`, and generated code put in place of
/// `#pragma bauvox insert NAME` lines (Inviwo-style insertion points). Sources are the copies embedded at build time;
/// with the developer switch BAUVOX_SHADERS_FROM_DISK they are read from the source tree instead.
class ShaderLibrary {
public:
    /// The source of @p path (relative to shaders/), ready to compile. @throws Error if a file is missing.
    static std::string load(const std::string& path, const std::string& defines,
                            const std::map<std::string, std::string>& insertions = {});

private:
    static std::string raw(const std::string& path);
    static void expand(const std::string& path, std::set<std::string>& seen, std::string& out);
};

}  // namespace bauvox::render
