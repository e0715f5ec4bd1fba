#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "bauvox/importers/GprProfile.hpp"

namespace bauvox::importers {

/// The gain applied along each trace to make up for spreading and attenuation.
enum class GprGain {
    None,
    /// a(t) * (t / T)^exponent, t from time zero, T the trace duration.
    Power,
    /// Automatic gain control: a(t) / RMS of the trace over a window centred on t.
    Agc,
};

/// The standard minimal processing chain of a GPR profile, each step optional. Applied in this
/// order by processProfile (docs/georadar.md): time-zero correction, dewow, background removal,
/// gain, migration, envelope.
struct GprProcessing {
    /// Shift every trace so that time zero (the direct wave, the surface) is its first sample.
    bool timeZero = true;
    /// The time of time zero, ns; nullopt: picked (pickTimeZero).
    std::optional<double> timeZeroNs;
    /// Subtract the running mean over a window from every trace (removes the low-frequency "wow"
    /// of inductive coupling and the DC offset).
    bool dewow = true;
    /// Dewow window, ns; 0: 1.5 periods of the antenna frequency, or 1/16 of the trace without one.
    double dewowWindowNs = 0.0;
    /// Subtract the mean trace of the profile from every trace (removes horizontal bands: the
    /// direct wave, antenna ringing), keeping local reflectors.
    bool backgroundRemoval = true;
    GprGain gain = GprGain::Power;
    double gainExponent = 1.0;
    /// AGC window, ns; 0: 1/8 of the trace.
    double agcWindowNs = 0.0;
    /// Kirchhoff (diffraction-stack) migration at the survey velocity: collapses the hyperbola of
    /// a point reflector to its apex.
    bool migration = false;
    /// Half-width of the migration aperture, metres; 0: the profile's depth range.
    double migrationApertureM = 0.0;
    /// Replace each trace by its amplitude envelope |analytic signal| (Hilbert transform).
    bool envelope = false;
};

/// What processProfile did.
struct GprProcessingReport {
    /// The time-zero correction applied, ns (0 when the step is off).
    double timeZeroNs = 0.0;
    double dewowWindowNs = 0.0;
};

/// GprGain names "none", "power", "agc".
std::string_view gprGainName(GprGain gain) noexcept;
std::optional<GprGain> gprGainFromName(std::string_view name) noexcept;

/// The time of the direct wave: on the mean absolute trace (after removing each trace's mean),
/// the first local maximum that reaches half of the global maximum, refined by a parabola
/// through it and its neighbours. ns from the first sample.
double pickTimeZero(const GprProfile& profile);
/// Moves time @p timeZeroNs to the first sample (linear interpolation); the samples shifted in at
/// the end are 0. A negative time shifts the other way.
void shiftTimeZero(GprProfile& profile, double timeZeroNs);
/// Subtracts the running mean over @p windowNs (at least 3 samples) from every trace.
void dewow(GprProfile& profile, double windowNs);
/// Subtracts the mean trace.
void removeBackground(GprProfile& profile);
/// Multiplies sample t by (t / T)^exponent.
void applyPowerGain(GprProfile& profile, double exponent);
/// Divides each sample by the RMS over a centred window of @p windowNs.
void applyAgc(GprProfile& profile, double windowNs);
/// Kirchhoff migration with wave velocity @p velocity (m/ns) and trace spacing @p traceSpacing
/// (m), summing over traces within @p apertureM of the output trace with the obliquity weight.
/// @throws Error unless velocity, spacing and aperture are positive.
void migrate(GprProfile& profile, double velocity, double traceSpacing, double apertureM);
/// Replaces each trace by its amplitude envelope (FFT-based Hilbert transform).
void envelope(GprProfile& profile);

/// Runs the chain of @p processing on @p profile; @p velocity (m/ns) and @p traceSpacing (m) are
/// needed only for migration. @throws Error for invalid parameters.
GprProcessingReport processProfile(GprProfile& profile, const GprProcessing& processing, double velocity,
                                   double traceSpacing);

}  // namespace bauvox::importers
