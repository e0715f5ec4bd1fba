#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace bauvox {

/// One pair of corresponding points: where a marker sits in the instrument's local frame and
/// where the same marker sits in the building model.
struct ControlPoint {
    /// Unique within its set ("A", "corner-NW").
    std::string name;
    /// In the volume's local frame (the instrument's units).
    glm::dvec3 local{0.0};
    /// In building coordinates (metres, Z up).
    glm::dvec3 building{0.0};
    bool operator==(const ControlPoint&) const = default;
};

/// Which transforms a registration may estimate (docs/registration.md).
enum class RegistrationModel : std::uint8_t {
    Rigid,       ///< rotation + translation (6 parameters), >= 3 non-collinear pairs
    Similarity,  ///< rotation + uniform scale + translation (7), >= 3 non-collinear pairs
    Affine,      ///< any affine map (12), >= 4 non-coplanar pairs
};

/// Stable names: "rigid", "similarity", "affine".
std::string_view registrationModelName(RegistrationModel model) noexcept;
/// Inverse of registrationModelName; nullopt for an unknown name.
std::optional<RegistrationModel> registrationModelFromName(std::string_view name) noexcept;
/// Every model, in enum order.
std::span<const RegistrationModel> allRegistrationModels() noexcept;
/// The fewest control points the model can be estimated from: 3, or 4 for affine.
std::size_t minimumControlPoints(RegistrationModel model) noexcept;

/// How a scene layer is placed by control points: the estimated local -> building transform
/// replaces the one stored in the volume file; the layer's manual `transform` applies after it.
struct LayerRegistration {
    RegistrationModel model = RegistrationModel::Similarity;
    std::vector<ControlPoint> points;
    bool operator==(const LayerRegistration&) const = default;
};

}  // namespace bauvox
