#include "bauvox/core/RgbaOperator.hpp"

namespace bauvox {

std::optional<RgbaOperator> rgbaOperatorFromName(std::string_view name) noexcept {
    for (const RgbaOperatorTraits& t : kRgbaOperatorTraits) {
        if (t.name == name) return t.op;
    }
    return std::nullopt;
}

}  // namespace bauvox
