#include "bauvox/core/RgbaOperator.hpp"

namespace bauvox {

std::optional<RgbaOperator> rgbaOperatorFromName(std::string_view name) noexcept {
    for (const RgbaOperatorTraits& t : kRgbaOperatorTraits) {
        if (t.name == name) return t.op;
    }
    return std::nullopt;
}

std::vector<std::size_t> compositionOrder(const std::vector<RgbaOperator>& ops) {
    std::vector<std::size_t> order;
    order.reserve(ops.size());
    for (std::size_t end = ops.size(); end > 0;) {
        std::size_t begin = end - 1;
        if (ops[begin] == RgbaOperator::Merge) {
            while (begin > 0 && ops[begin - 1] == RgbaOperator::Merge) --begin;
        }
        for (std::size_t k = begin; k < end; ++k) order.push_back(k);
        end = begin;
    }
    return order;
}

}  // namespace bauvox
