#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/TransferFunction.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "bauvox/core/Error.hpp"

namespace bauvox {

namespace {

constexpr std::array<std::string_view, 4> kPresetNames{"grayscale", "viridis", "cool-warm", "jet"};

std::vector<ColourKnot> presetColours(std::string_view name) {
    if (name == "grayscale") return {{0.0, {0, 0, 0}}, {1.0, {1, 1, 1}}};
    if (name == "viridis") {
        // matplotlib's viridis at ten evenly spaced points (#440154 ... #fde725).
        static const std::array<unsigned, 10> hex{0x440154, 0x482878, 0x3e4989, 0x31688e, 0x26828e,
                                                  0x1f9e89, 0x35b779, 0x6ece58, 0xb5de2b, 0xfde725};
        std::vector<ColourKnot> knots;
        for (std::size_t i = 0; i < hex.size(); ++i) {
            knots.push_back({static_cast<double>(i) / 9.0,
                             {((hex[i] >> 16) & 0xff) / 255.0, ((hex[i] >> 8) & 0xff) / 255.0, (hex[i] & 0xff) / 255.0}});
        }
        return knots;
    }
    if (name == "cool-warm") {
        // Moreland's diverging cool-warm map (blue - light grey - red).
        return {{0.00, {0.230, 0.299, 0.754}},
                {0.25, {0.552, 0.690, 0.996}},
                {0.50, {0.865, 0.865, 0.865}},
                {0.75, {0.958, 0.604, 0.482}},
                {1.00, {0.706, 0.016, 0.150}}};
    }
    if (name == "jet") {
        // MATLAB's jet, the rainbow map of the prototype's figures.
        return {{0.000, {0.0, 0.0, 0.5}}, {0.125, {0.0, 0.0, 1.0}}, {0.375, {0.0, 1.0, 1.0}},
                {0.625, {1.0, 1.0, 0.0}}, {0.875, {1.0, 0.0, 0.0}}, {1.000, {0.5, 0.0, 0.0}}};
    }
    return {};
}

bool inUnit(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }

template <class Knot> void checkPositions(const std::vector<Knot>& knots, const char* channel) {
    if (knots.empty()) throw Error(std::string("transfer function has no ") + channel + " knot");
    for (std::size_t i = 0; i < knots.size(); ++i) {
        if (!inUnit(knots[i].position)) {
            throw Error(std::string(channel) + " knot " + std::to_string(i) + ": position " +
                        std::to_string(knots[i].position) + " is outside [0, 1]");
        }
        if (i > 0 && knots[i].position < knots[i - 1].position) {
            throw Error(std::string(channel) + " knot " + std::to_string(i) +
                        ": positions must not decrease");
        }
    }
}

/// Piecewise-linear interpolation of a knot channel at x; value(k) gives a knot's value.
template <class Knot, class Value, class Get> Value interpolate(const std::vector<Knot>& knots, double x, Get value) {
    if (x <= knots.front().position) return value(knots.front());
    if (x >= knots.back().position) return value(knots.back());
    const auto hi = std::upper_bound(knots.begin(), knots.end(), x,
                                     [](double v, const Knot& k) { return v < k.position; });
    const auto lo = hi - 1;
    const double width = hi->position - lo->position;
    const double f = width > 0.0 ? (x - lo->position) / width : 1.0;
    return value(*lo) + (value(*hi) - value(*lo)) * f;
}

}  // namespace

TransferFunction::TransferFunction(std::vector<ColourKnot> colour, std::vector<OpacityKnot> opacity)
    : colour_(std::move(colour)) {
    checkPositions(colour_, "colour");
    for (std::size_t i = 0; i < colour_.size(); ++i) {
        const auto& c = colour_[i].rgb;
        if (!inUnit(c.r) || !inUnit(c.g) || !inUnit(c.b)) {
            throw Error("colour knot " + std::to_string(i) + ": components must be in [0, 1]");
        }
    }
    setOpacityKnots(std::move(opacity));
}

void TransferFunction::setOpacityKnots(std::vector<OpacityKnot> opacity) {
    checkPositions(opacity, "opacity");
    for (std::size_t i = 0; i < opacity.size(); ++i) {
        if (!inUnit(opacity[i].alpha)) {
            throw Error("opacity knot " + std::to_string(i) + ": opacity must be in [0, 1]");
        }
    }
    opacity_ = std::move(opacity);
}

TransferFunction TransferFunction::preset(std::string_view name) {
    std::vector<ColourKnot> colours = presetColours(name);
    if (colours.empty()) {
        std::string known;
        for (auto n : kPresetNames) known += (known.empty() ? "" : ", ") + std::string(n);
        throw Error("unknown transfer function preset " + quoteForMessage(std::string(name)) + " (known: " + known + ")");
    }
    return TransferFunction(std::move(colours), {{0.0, 0.0}, {1.0, 1.0}});
}

std::span<const std::string_view> TransferFunction::presetNames() noexcept { return kPresetNames; }

std::string TransferFunction::presetName() const {
    for (auto name : kPresetNames) {
        if (presetColours(name) == colour_) return std::string(name);
    }
    return {};
}

glm::dvec4 TransferFunction::evaluate(double x) const noexcept {
    x = std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 0.0;
    const glm::dvec3 rgb = interpolate<ColourKnot, glm::dvec3>(colour_, x, [](const ColourKnot& k) { return k.rgb; });
    const double a = interpolate<OpacityKnot, double>(opacity_, x, [](const OpacityKnot& k) { return k.alpha; });
    return {rgb, a};
}

std::vector<glm::vec4> TransferFunction::sampleTable(std::size_t n) const {
    if (n < 2) n = 2;
    std::vector<glm::vec4> table(n);
    for (std::size_t i = 0; i < n; ++i) {
        table[i] = glm::vec4(evaluate(static_cast<double>(i) / static_cast<double>(n - 1)));
    }
    return table;
}

}  // namespace bauvox
