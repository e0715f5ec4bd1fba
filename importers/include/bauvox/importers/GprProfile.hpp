#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace bauvox::importers {

/// One georadar profile (a B-scan): traces of equally spaced time samples recorded along a line.
/// Amplitudes are stored trace by trace (sample index fastest), with the instrument's DC offset
/// removed, in the instrument's units.
struct GprProfile {
    std::size_t samplesPerTrace = 0;
    std::size_t traceCount = 0;
    /// Time between samples, ns.
    double sampleIntervalNs = 0.0;
    /// samplesPerTrace * traceCount amplitudes.
    std::vector<float> amplitudes;
    /// Relative permittivity the instrument was set to; NaN when the file does not say.
    double relativePermittivity = std::numeric_limits<double>::quiet_NaN();
    /// Metres between traces from the file (survey wheel or model step); 0 when unknown.
    double traceSpacing = 0.0;
    /// Time of time zero the instrument recorded (DZT "position"), ns; NaN when unknown.
    double recordedTimeZeroNs = std::numeric_limits<double>::quiet_NaN();
    /// Centre frequency of the antenna, MHz; 0 when unknown.
    double antennaFrequencyMHz = 0.0;
    std::string antenna;

    std::span<float> trace(std::size_t t) noexcept {
        assert(t < traceCount);
        return {amplitudes.data() + t * samplesPerTrace, samplesPerTrace};
    }
    std::span<const float> trace(std::size_t t) const noexcept {
        assert(t < traceCount);
        return {amplitudes.data() + t * samplesPerTrace, samplesPerTrace};
    }
    /// Duration of a trace, ns.
    double traceDurationNs() const noexcept { return sampleIntervalNs * static_cast<double>(samplesPerTrace); }
};

/// Speed of light in vacuum, m/ns.
inline constexpr double kSpeedOfLight = 0.299792458;

/// Wave velocity in m/ns of a low-loss medium of relative permittivity @p epsilonR: c / sqrt(epsilonR).
double velocityFromPermittivity(double epsilonR) noexcept;

}  // namespace bauvox::importers
