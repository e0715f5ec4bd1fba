#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace bauvox {

/// A colour knot: at normalised value @p position (0..1) the colour is @p rgb (each 0..1).
struct ColourKnot {
    double position;
    glm::dvec3 rgb;
    bool operator==(const ColourKnot&) const = default;
};

/// An opacity knot: at normalised value @p position (0..1) the opacity is @p alpha (0..1).
struct OpacityKnot {
    double position;
    double alpha;
    bool operator==(const OpacityKnot&) const = default;
};

/// Maps a normalised value in [0, 1] to colour and opacity: piecewise-linear colour knots and,
/// separately, opacity knots (VoluViz's colour and alpha channels). Outside the first/last knot
/// the end values hold. The renderers never evaluate it per sample; they use sampleTable().
class TransferFunction {
public:
    /// @throws Error if a channel has no knot, a position is outside [0, 1] or decreases, or a
    ///         colour/opacity is outside [0, 1] or not finite.
    TransferFunction(std::vector<ColourKnot> colour, std::vector<OpacityKnot> opacity);

    /// A named preset ("grayscale", "viridis", "cool-warm", "jet") with a linear opacity ramp 0 -> 1.
    /// @throws Error for an unknown name; the message lists the known ones.
    static TransferFunction preset(std::string_view name);
    /// The preset names, in a stable order.
    static std::span<const std::string_view> presetNames() noexcept;

    /// Colour and opacity at normalised value @p x (clamped to [0, 1]).
    glm::dvec4 evaluate(double x) const noexcept;
    /// @p n entries (>= 2); entry i is evaluate(i / (n - 1)). Both renderers read this table with
    /// linear interpolation between entries.
    std::vector<glm::vec4> sampleTable(std::size_t n = 256) const;

    const std::vector<ColourKnot>& colourKnots() const noexcept { return colour_; }
    const std::vector<OpacityKnot>& opacityKnots() const noexcept { return opacity_; }
    /// Replaces the opacity channel (validated as in the constructor).
    void setOpacityKnots(std::vector<OpacityKnot> opacity);
    /// The preset whose colour knots these are, or empty if the colours were edited.
    std::string presetName() const;

    bool operator==(const TransferFunction&) const = default;

private:
    std::vector<ColourKnot> colour_;
    std::vector<OpacityKnot> opacity_;
};

}  // namespace bauvox
