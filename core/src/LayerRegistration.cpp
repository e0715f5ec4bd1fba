#include "bauvox/core/LayerRegistration.hpp"

#include <array>
#include <utility>

namespace bauvox {

namespace {
constexpr std::array<RegistrationModel, 3> kAll{RegistrationModel::Rigid, RegistrationModel::Similarity,
                                                RegistrationModel::Affine};
}  // namespace

std::string_view registrationModelName(RegistrationModel model) noexcept {
    switch (model) {
        case RegistrationModel::Rigid: return "rigid";
        case RegistrationModel::Similarity: return "similarity";
        case RegistrationModel::Affine: return "affine";
    }
    return "unknown";
}

std::optional<RegistrationModel> registrationModelFromName(std::string_view name) noexcept {
    for (RegistrationModel m : kAll) {
        if (registrationModelName(m) == name) return m;
    }
    return std::nullopt;
}

std::span<const RegistrationModel> allRegistrationModels() noexcept { return kAll; }

std::size_t minimumControlPoints(RegistrationModel model) noexcept {
    return model == RegistrationModel::Affine ? 4 : 3;
}

}  // namespace bauvox
