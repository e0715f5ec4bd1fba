#include "bauvox/core/Scene.hpp"

namespace bauvox {

bool partMatches(const MeshPart& part, const std::string& pattern) noexcept {
    return pattern == part.id || pattern == part.name || (!part.type.empty() && pattern == part.type);
}

}  // namespace bauvox
