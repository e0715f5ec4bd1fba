#pragma once

#include <glm/vec3.hpp>

namespace bauvox::app {

/// RGB (each 0..1) to HSV (each 0..1; hue 0 for greys), in double precision so editing a knot in
/// HSV and back does not drift.
glm::dvec3 rgbToHsv(const glm::dvec3& rgb) noexcept;
/// HSV (each 0..1, hue wrapping) to RGB (each 0..1).
glm::dvec3 hsvToRgb(const glm::dvec3& hsv) noexcept;

}  // namespace bauvox::app
