#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/PointCloud.hpp"

#include <cmath>

#include "bauvox/core/Error.hpp"

namespace bauvox {

PointCloud::PointCloud(std::vector<glm::dvec3> positions) : positions_(std::move(positions)) {
    for (std::size_t i = 0; i < positions_.size(); ++i) {
        const glm::dvec3& p = positions_[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            throw Error("point " + std::to_string(i) + " has a coordinate that is not a finite number");
        }
    }
}

void PointCloud::addField(std::string name, std::vector<double> values) {
    if (name.empty()) throw Error("a point field needs a name");
    if (name == "x" || name == "y" || name == "z") throw Error(quoteForMessage(name) + " is a coordinate, not a field");
    if (field(name) != nullptr) throw Error("point field " + quoteForMessage(name) + " given twice");
    if (values.size() != positions_.size()) {
        throw Error("point field " + quoteForMessage(name) + " has " + std::to_string(values.size()) + " values for " +
                    std::to_string(positions_.size()) + " points");
    }
    fields_.push_back({std::move(name), std::move(values)});
}

const PointField* PointCloud::field(std::string_view name) const noexcept {
    for (const PointField& f : fields_) {
        if (f.name == name) return &f;
    }
    return nullptr;
}

std::vector<std::string> PointCloud::columnNames() const {
    std::vector<std::string> names{"x", "y", "z"};
    for (const PointField& f : fields_) names.push_back(f.name);
    return names;
}

Box3 PointCloud::bounds() const noexcept {
    Box3 box;
    for (const glm::dvec3& p : positions_) box.extend(p);
    return box;
}

}  // namespace bauvox
