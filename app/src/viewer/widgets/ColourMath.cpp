#include "viewer/widgets/ColourMath.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

namespace bauvox::app {

glm::dvec3 rgbToHsv(const glm::dvec3& rgb) noexcept {
    const double hi = std::max({rgb.r, rgb.g, rgb.b});
    const double lo = std::min({rgb.r, rgb.g, rgb.b});
    const double chroma = hi - lo;
    double hue = 0.0;
    if (chroma > 0.0) {
        if (hi == rgb.r) hue = std::fmod((rgb.g - rgb.b) / chroma + 6.0, 6.0);
        else if (hi == rgb.g) hue = (rgb.b - rgb.r) / chroma + 2.0;
        else hue = (rgb.r - rgb.g) / chroma + 4.0;
        hue /= 6.0;
    }
    return {hue, hi > 0.0 ? chroma / hi : 0.0, hi};
}

glm::dvec3 hsvToRgb(const glm::dvec3& hsv) noexcept {
    const double h = (hsv.x - std::floor(hsv.x)) * 6.0;
    const double s = std::clamp(hsv.y, 0.0, 1.0), v = std::clamp(hsv.z, 0.0, 1.0);
    const double c = v * s;
    const double x = c * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0));
    glm::dvec3 rgb(0.0);
    switch (static_cast<int>(h) % 6) {
        case 0: rgb = {c, x, 0}; break;
        case 1: rgb = {x, c, 0}; break;
        case 2: rgb = {0, c, x}; break;
        case 3: rgb = {0, x, c}; break;
        case 4: rgb = {x, 0, c}; break;
        default: rgb = {c, 0, x}; break;
    }
    const double m = v - c;
    return glm::clamp(rgb + m, 0.0, 1.0);
}

}  // namespace bauvox::app
