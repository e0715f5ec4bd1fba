#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bauvox/core/Error.hpp"
#include "bauvox/importers/GprProcessing.hpp"

using namespace bauvox;
using namespace bauvox::importers;

namespace {

/// Ricker wavelet of peak frequency @p f (GHz) centred on @p t0 (ns).
double ricker(double t, double t0, double f) {
    const double a = std::numbers::pi * f * (t - t0);
    return (1.0 - 2.0 * a * a) * std::exp(-a * a);
}

GprProfile blank(std::size_t samples, std::size_t traces, double dt) {
    GprProfile p;
    p.samplesPerTrace = samples;
    p.traceCount = traces;
    p.sampleIntervalNs = dt;
    p.amplitudes.assign(samples * traces, 0.0f);
    return p;
}

/// Sample index of the largest |amplitude| of trace @p t.
std::size_t peakOf(const GprProfile& p, std::size_t t) {
    const auto trace = p.trace(t);
    std::size_t best = 0;
    for (std::size_t s = 0; s < trace.size(); ++s) {
        if (std::abs(trace[s]) > std::abs(trace[best])) best = s;
    }
    return best;
}

/// A point reflector at (x0, depth z0) under a surface scanned at @p spacing: a hyperbola of
/// Ricker wavelets at t = 2 sqrt(z0^2 + (x - x0)^2) / v, plus a direct wave at @p direct.
GprProfile pointReflector(double v, double spacing, double x0, double z0, double direct) {
    GprProfile p = blank(400, 121, 0.02);
    for (std::size_t t = 0; t < p.traceCount; ++t) {
        const double x = static_cast<double>(t) * spacing;
        const double travel = 2.0 * std::hypot(z0, x - x0) / v + direct;
        for (std::size_t s = 0; s < p.samplesPerTrace; ++s) {
            const double time = static_cast<double>(s) * p.sampleIntervalNs;
            p.trace(t)[s] = static_cast<float>(1000.0 * ricker(time, direct, 1.5) + 300.0 * ricker(time, travel, 1.5));
        }
    }
    return p;
}

}  // namespace

TEST(GprProcessing, PicksAndRemovesTimeZeroAtTheDirectWave) {
    GprProfile p = pointReflector(0.1, 0.01, 0.6, 0.1, 1.234);
    EXPECT_NEAR(pickTimeZero(p), 1.234, 0.005);  // within a quarter sample
    shiftTimeZero(p, pickTimeZero(p));
    EXPECT_EQ(peakOf(p, 0), 0u);
    // The reflector's apex now sits at two-way time 2 z0 / v = 2 ns.
    GprProfile q = p;
    removeBackground(q);
    EXPECT_NEAR(static_cast<double>(peakOf(q, 60)) * q.sampleIntervalNs, 2.0, 0.03);
}

TEST(GprProcessing, DewowRemovesOffsetAndDriftButKeepsTheWavelet) {
    GprProfile p = blank(500, 2, 0.02);
    for (std::size_t s = 0; s < 500; ++s) {
        const double t = s * 0.02;
        p.trace(0)[s] = static_cast<float>(500.0 + 40.0 * t + 100.0 * ricker(t, 5.0, 1.5));
        p.trace(1)[s] = static_cast<float>(100.0 * ricker(t, 5.0, 1.5));
    }
    dewow(p, 2.0);
    for (std::size_t s = 100; s < 400; ++s) {  // away from the ends, where the window is cut short
        EXPECT_NEAR(p.trace(0)[s], p.trace(1)[s], 0.5) << s;
    }
    EXPECT_EQ(peakOf(p, 0), 250u);
    EXPECT_THROW(dewow(p, 0.0), Error);
}

TEST(GprProcessing, BackgroundRemovalKillsHorizontalBandsAndKeepsLocalReflectors) {
    GprProfile p = pointReflector(0.1, 0.01, 0.6, 0.1, 1.0);
    removeBackground(p);
    // The direct wave (identical in every trace) is gone...
    double direct = 0.0;
    for (std::size_t t = 0; t < p.traceCount; ++t) direct = std::max(direct, static_cast<double>(std::abs(p.trace(t)[50])));
    EXPECT_LT(direct, 5.0);
    // ...the hyperbola apex is not (it moves from trace to trace, so the mean trace holds little of it).
    EXPECT_GT(std::abs(p.trace(60)[150]), 250.0);
}

TEST(GprProcessing, PowerGainAndAgcFollowTheirFormulas) {
    GprProfile p = blank(100, 1, 0.1);
    for (float& v : p.amplitudes) v = 2.0f;
    applyPowerGain(p, 2.0);
    EXPECT_FLOAT_EQ(p.trace(0)[0], 0.0f);
    EXPECT_FLOAT_EQ(p.trace(0)[50], 2.0f * 0.25f);
    EXPECT_FLOAT_EQ(p.trace(0)[10], 2.0f * 0.01f);

    GprProfile q = blank(200, 1, 0.1);
    for (std::size_t s = 0; s < 200; ++s) q.trace(0)[s] = static_cast<float>((s < 100 ? 10.0 : 0.1) * std::sin(0.7 * s));
    applyAgc(q, 3.0);
    double early = 0, late = 0;
    for (std::size_t s = 20; s < 80; ++s) early = std::max(early, static_cast<double>(std::abs(q.trace(0)[s])));
    for (std::size_t s = 120; s < 180; ++s) late = std::max(late, static_cast<double>(std::abs(q.trace(0)[s])));
    EXPECT_NEAR(early / late, 1.0, 0.1) << "AGC equalises a 100:1 amplitude step";
    EXPECT_NEAR(early, std::sqrt(2.0), 0.3) << "a sine divided by its RMS peaks at sqrt(2)";
}

TEST(GprProcessing, EnvelopeOfAModulatedCarrierIsItsModulation) {
    GprProfile p = blank(512, 1, 0.01);
    for (std::size_t s = 0; s < 512; ++s) {
        const double t = s * 0.01;
        const double modulation = 100.0 * std::exp(-std::pow((t - 2.5) / 0.6, 2.0));
        p.trace(0)[s] = static_cast<float>(modulation * std::cos(2.0 * std::numbers::pi * 8.0 * t));
    }
    envelope(p);
    for (std::size_t s = 100; s < 400; s += 7) {
        const double t = s * 0.01;
        EXPECT_NEAR(p.trace(0)[s], 100.0 * std::exp(-std::pow((t - 2.5) / 0.6, 2.0)), 1.0) << s;
    }
}

TEST(GprProcessing, MigrationCollapsesAHyperbolaToItsApex) {
    const double v = 0.1, spacing = 0.01;
    GprProfile p = pointReflector(v, spacing, 0.6, 0.1, 0.0);
    removeBackground(p);
    // Energy spread over the hyperbola before, focused near the apex after.
    const auto apexShare = [](const GprProfile& q) {
        double near = 0.0, total = 0.0;
        for (std::size_t t = 0; t < q.traceCount; ++t) {
            for (std::size_t s = 0; s < q.samplesPerTrace; ++s) {
                const double e = q.trace(t)[s] * q.trace(t)[s];
                total += e;
                if (std::abs(static_cast<double>(t) - 60.0) <= 3.0) near += e;
            }
        }
        return near / total;
    };
    const double before = apexShare(p);
    migrate(p, v, spacing, 0.3);
    const double after = apexShare(p);
    EXPECT_GT(after, 2.0 * before) << before << " -> " << after;
    std::size_t bestTrace = 0;
    float best = 0.0f;
    for (std::size_t t = 0; t < p.traceCount; ++t) {
        for (float a : p.trace(t)) {
            if (std::abs(a) > best) {
                best = std::abs(a);
                bestTrace = t;
            }
        }
    }
    EXPECT_NEAR(static_cast<double>(bestTrace), 60.0, 1.0);
    EXPECT_NEAR(static_cast<double>(peakOf(p, 60)) * p.sampleIntervalNs, 2.0, 0.05);
    EXPECT_THROW(migrate(p, 0.0, spacing, 0.3), Error);
}

TEST(GprProcessing, ChainAppliesTheStepsInOrder) {
    GprProfile p = pointReflector(0.1, 0.01, 0.6, 0.1, 0.8);
    GprProcessing chain;
    chain.migration = true;
    chain.envelope = true;
    const GprProcessingReport report = processProfile(p, chain, 0.1, 0.01);
    EXPECT_NEAR(report.timeZeroNs, 0.8, 0.01);
    EXPECT_NEAR(report.dewowWindowNs, p.traceDurationNs() / 16.0, 1e-12);
    for (float v : p.amplitudes) EXPECT_GE(v, 0.0f);  // an envelope
    EXPECT_NEAR(static_cast<double>(peakOf(p, 60)) * p.sampleIntervalNs, 2.0, 0.1);

    GprProcessing bad;
    bad.timeZeroNs = 1e6;
    GprProfile q = pointReflector(0.1, 0.01, 0.6, 0.1, 0.8);
    EXPECT_THROW(processProfile(q, bad, 0.1, 0.01), Error);
}
