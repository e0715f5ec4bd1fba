#include "bauvox/importers/GprProcessing.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include <unsupported/Eigen/FFT>

#include "bauvox/core/Error.hpp"

namespace bauvox::importers {

namespace {

std::size_t windowSamples(const GprProfile& p, double windowNs) {
    const double n = std::round(windowNs / p.sampleIntervalNs);
    const std::size_t w = n < 3.0 ? 3 : static_cast<std::size_t>(std::min(n, static_cast<double>(p.samplesPerTrace)));
    return w | 1u;  // odd, so the window is centred
}

/// Running mean (or RMS when @p squares) of @p trace over a centred window of @p w samples,
/// shortened at the ends.
std::vector<double> runningMean(std::span<const float> trace, std::size_t w, bool squares) {
    std::vector<double> prefix(trace.size() + 1, 0.0);
    for (std::size_t i = 0; i < trace.size(); ++i) {
        const double v = trace[i];
        prefix[i + 1] = prefix[i] + (squares ? v * v : v);
    }
    std::vector<double> out(trace.size());
    const std::size_t half = w / 2;
    for (std::size_t i = 0; i < trace.size(); ++i) {
        const std::size_t lo = i >= half ? i - half : 0, hi = std::min(trace.size(), i + half + 1);
        const double mean = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
        out[i] = squares ? std::sqrt(std::max(mean, 0.0)) : mean;
    }
    return out;
}

void requirePositive(double v, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v)) throw Error(std::string(what) + " must be a positive number");
}

}  // namespace

std::string_view gprGainName(GprGain gain) noexcept {
    switch (gain) {
        case GprGain::None: return "none";
        case GprGain::Power: return "power";
        case GprGain::Agc: return "agc";
    }
    return "none";
}

std::optional<GprGain> gprGainFromName(std::string_view name) noexcept {
    for (GprGain g : {GprGain::None, GprGain::Power, GprGain::Agc}) {
        if (gprGainName(g) == name) return g;
    }
    return std::nullopt;
}

double pickTimeZero(const GprProfile& p) {
    const std::size_t n = p.samplesPerTrace;
    std::vector<double> mean(n, 0.0);
    for (std::size_t t = 0; t < p.traceCount; ++t) {
        const auto trace = p.trace(t);
        double dc = 0.0;
        for (float v : trace) dc += v;
        dc /= static_cast<double>(n);
        for (std::size_t s = 0; s < n; ++s) mean[s] += std::abs(trace[s] - dc);
    }
    const double peak = *std::max_element(mean.begin(), mean.end());
    if (!(peak > 0.0)) return 0.0;
    for (std::size_t s = 0; s < n; ++s) {
        const bool risingInto = s == 0 || mean[s] >= mean[s - 1];
        const bool fallingAfter = s + 1 == n || mean[s] >= mean[s + 1];
        if (mean[s] >= 0.5 * peak && risingInto && fallingAfter) {
            double offset = 0.0;
            if (s > 0 && s + 1 < n) {
                const double a = mean[s - 1], b = mean[s], c = mean[s + 1];
                const double curvature = a - 2.0 * b + c;
                if (curvature < 0.0) offset = std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
            }
            return (static_cast<double>(s) + offset) * p.sampleIntervalNs;
        }
    }
    return 0.0;
}

void shiftTimeZero(GprProfile& p, double timeZeroNs) {
    const double shift = timeZeroNs / p.sampleIntervalNs;
    if (shift == 0.0 || !std::isfinite(shift)) return;
    std::vector<float> copy(p.samplesPerTrace);
    const auto n = static_cast<double>(p.samplesPerTrace);
    for (std::size_t t = 0; t < p.traceCount; ++t) {
        const auto trace = p.trace(t);
        std::copy(trace.begin(), trace.end(), copy.begin());
        for (std::size_t s = 0; s < p.samplesPerTrace; ++s) {
            const double x = static_cast<double>(s) + shift;
            if (x < 0.0 || x > n - 1.0) {
                trace[s] = 0.0f;
                continue;
            }
            const auto i = static_cast<std::size_t>(x);
            const double f = x - static_cast<double>(i);
            const double next = i + 1 < p.samplesPerTrace ? copy[i + 1] : copy[i];
            trace[s] = static_cast<float>((1.0 - f) * copy[i] + f * next);
        }
    }
}

void dewow(GprProfile& p, double windowNs) {
    requirePositive(windowNs, "the dewow window");
    const std::size_t w = windowSamples(p, windowNs);
    for (std::size_t t = 0; t < p.traceCount; ++t) {
        const auto trace = p.trace(t);
        const auto mean = runningMean(trace, w, false);
        for (std::size_t s = 0; s < trace.size(); ++s) trace[s] = static_cast<float>(trace[s] - mean[s]);
    }
}

void removeBackground(GprProfile& p) {
    std::vector<double> mean(p.samplesPerTrace, 0.0);
    for (std::size_t t = 0; t < p.traceCount; ++t) {
        const auto trace = p.trace(t);
        for (std::size_t s = 0; s < trace.size(); ++s) mean[s] += trace[s];
    }
    for (double& m : mean) m /= static_cast<double>(p.traceCount);
    for (std::size_t t = 0; t < p.traceCount; ++t) {
        const auto trace = p.trace(t);
        for (std::size_t s = 0; s < trace.size(); ++s) trace[s] = static_cast<float>(trace[s] - mean[s]);
    }
}

void applyPowerGain(GprProfile& p, double exponent) {
    if (!std::isfinite(exponent) || exponent < 0.0 || exponent > 10.0) throw Error("the gain exponent must be in 0..10");
    std::vector<float> gain(p.samplesPerTrace);
    for (std::size_t s = 0; s < gain.size(); ++s) {
        gain[s] = static_cast<float>(std::pow(static_cast<double>(s) / static_cast<double>(p.samplesPerTrace), exponent));
    }
    for (std::size_t t = 0; t < p.traceCount; ++t) {
        const auto trace = p.trace(t);
        for (std::size_t s = 0; s < trace.size(); ++s) trace[s] *= gain[s];
    }
}

void applyAgc(GprProfile& p, double windowNs) {
    requirePositive(windowNs, "the AGC window");
    const std::size_t w = windowSamples(p, windowNs);
    double total = 0.0;
    for (float v : p.amplitudes) total += static_cast<double>(v) * v;
    const double floor = 1e-6 * std::sqrt(total / static_cast<double>(std::max<std::size_t>(1, p.amplitudes.size()))) + 1e-30;
    for (std::size_t t = 0; t < p.traceCount; ++t) {
        const auto trace = p.trace(t);
        const auto rms = runningMean(trace, w, true);
        for (std::size_t s = 0; s < trace.size(); ++s) trace[s] = static_cast<float>(trace[s] / (rms[s] + floor));
    }
}

void migrate(GprProfile& p, double velocity, double traceSpacing, double apertureM) {
    requirePositive(velocity, "the migration velocity");
    requirePositive(traceSpacing, "the trace spacing");
    requirePositive(apertureM, "the migration aperture");
    const double dt = p.sampleIntervalNs;
    const auto half = static_cast<std::ptrdiff_t>(std::min(std::ceil(apertureM / traceSpacing), static_cast<double>(p.traceCount)));
    const GprProfile input = p;
    const auto traces = static_cast<std::ptrdiff_t>(p.traceCount);
    const double lastSample = static_cast<double>(p.samplesPerTrace) - 1.0;
    for (std::ptrdiff_t x0 = 0; x0 < traces; ++x0) {
        const auto out = p.trace(static_cast<std::size_t>(x0));
        for (std::size_t s0 = 0; s0 < p.samplesPerTrace; ++s0) {
            const double t0 = static_cast<double>(s0) * dt;
            double sum = 0.0, weights = 0.0;
            for (std::ptrdiff_t x = std::max<std::ptrdiff_t>(0, x0 - half); x <= std::min(traces - 1, x0 + half); ++x) {
                const double offset = static_cast<double>(x - x0) * traceSpacing;
                const double lateral = 2.0 * offset / velocity;  // two-way time across the offset
                const double t = std::sqrt(t0 * t0 + lateral * lateral);
                const double sample = t / dt;
                if (sample > lastSample) continue;
                const double w = t > 0.0 ? t0 / t : 1.0;  // obliquity
                const auto i = static_cast<std::size_t>(sample);
                const double f = sample - static_cast<double>(i);
                const auto in = input.trace(static_cast<std::size_t>(x));
                const double a = i + 1 < in.size() ? (1.0 - f) * in[i] + f * in[i + 1] : in[i];
                sum += w * a;
                weights += w;
            }
            out[s0] = weights > 0.0 ? static_cast<float>(sum / weights) : 0.0f;
        }
    }
}

void envelope(GprProfile& p) {
    std::size_t n = 1;
    while (n < 2 * p.samplesPerTrace) n <<= 1;  // padded so the transform does not wrap around
    Eigen::FFT<double> fft;
    std::vector<double> signal(n);
    std::vector<std::complex<double>> spectrum, analytic;
    for (std::size_t t = 0; t < p.traceCount; ++t) {
        const auto trace = p.trace(t);
        std::fill(signal.begin(), signal.end(), 0.0);
        std::copy(trace.begin(), trace.end(), signal.begin());
        fft.fwd(spectrum, signal);
        for (std::size_t k = 1; k < n / 2; ++k) spectrum[k] *= 2.0;
        for (std::size_t k = n / 2 + 1; k < n; ++k) spectrum[k] = 0.0;
        fft.inv(analytic, spectrum);
        for (std::size_t s = 0; s < trace.size(); ++s) trace[s] = static_cast<float>(std::abs(analytic[s]));
    }
}

GprProcessingReport processProfile(GprProfile& p, const GprProcessing& processing, double velocity, double traceSpacing) {
    GprProcessingReport report;
    if (processing.timeZero) {
        report.timeZeroNs = processing.timeZeroNs ? *processing.timeZeroNs : pickTimeZero(p);
        if (!std::isfinite(report.timeZeroNs) || std::abs(report.timeZeroNs) >= p.traceDurationNs()) {
            throw Error("time zero " + std::to_string(report.timeZeroNs) + " ns lies outside the trace");
        }
        shiftTimeZero(p, report.timeZeroNs);
    }
    if (processing.dewow) {
        double window = processing.dewowWindowNs;
        if (window == 0.0) {
            window = p.antennaFrequencyMHz > 0.0 ? 1.5 * 1000.0 / p.antennaFrequencyMHz : p.traceDurationNs() / 16.0;
        }
        report.dewowWindowNs = window;
        dewow(p, window);
    }
    if (processing.backgroundRemoval) removeBackground(p);
    if (processing.gain == GprGain::Power) applyPowerGain(p, processing.gainExponent);
    if (processing.gain == GprGain::Agc) {
        applyAgc(p, processing.agcWindowNs > 0.0 ? processing.agcWindowNs : p.traceDurationNs() / 8.0);
    }
    if (processing.migration) {
        const double aperture = processing.migrationApertureM > 0.0 ? processing.migrationApertureM
                                                                     : velocity * p.traceDurationNs() / 2.0;
        migrate(p, velocity, traceSpacing, aperture);
    }
    if (processing.envelope) envelope(p);
    return report;
}

}  // namespace bauvox::importers
