#include "bauvox/core/Scene.hpp"

namespace bauvox {

bool partMatches(const MeshPart& part, const std::string& pattern) noexcept {
    return pattern == part.id || pattern == part.name || (!part.type.empty() && pattern == part.type) ||
           (!part.storey.empty() && pattern == part.storey);
}

bool partMatchesAny(const MeshPart& part, const std::vector<std::string>& patterns) noexcept {
    for (const std::string& pattern : patterns) {
        if (partMatches(part, pattern)) return true;
    }
    return false;
}

bool clipAppliesToLayer(const std::vector<std::string>& layers, const std::string& layerName) noexcept {
    for (const std::string& l : layers) {
        if (l == "*" || l == layerName) return true;
    }
    return false;
}

}  // namespace bauvox
