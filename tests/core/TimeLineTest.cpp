#include <gtest/gtest.h>

#include "bauvox/core/TimeLine.hpp"

using namespace bauvox;

namespace {

Volume withTimes(std::size_t steps, std::vector<double> times) {
    Volume v({1, 1, 1}, ScalarType::UInt8, steps);
    v.setTimes(std::move(times));
    return v;
}

void expectSample(const TimeSample& s, std::size_t step, std::size_t blendStep, double blend) {
    EXPECT_EQ(s.step, step);
    EXPECT_EQ(s.blendStep, blendStep);
    EXPECT_DOUBLE_EQ(s.blend, blend);
}

}  // namespace

TEST(TimeLine, StepTimesComeFromTheFileElseTheIndex) {
    const Volume timed = withTimes(3, {0.5, 1.0, 4.0});
    EXPECT_EQ(timeUnit(timed), TimeUnit::Seconds);
    EXPECT_EQ(stepTime(timed, 2), 4.0);
    EXPECT_EQ(timeUnitSymbol(timeUnit(timed)), "s");
    const Volume indexed = withTimes(3, {});
    EXPECT_EQ(timeUnit(indexed), TimeUnit::Step);
    EXPECT_EQ(stepTime(indexed, 2), 2.0);
    EXPECT_EQ(timeUnitSymbol(timeUnit(indexed)), "step");
}

TEST(TimeLine, NearestPicksTheCloserStepAndTheEarlierAtATie) {
    const Volume v = withTimes(3, {0.0, 10.0, 30.0});
    expectSample(sampleTime(v, 4.0, TimeInterpolation::Nearest), 0, 0, 0.0);
    expectSample(sampleTime(v, 5.0, TimeInterpolation::Nearest), 0, 0, 0.0);
    expectSample(sampleTime(v, 5.5, TimeInterpolation::Nearest), 1, 1, 0.0);
    expectSample(sampleTime(v, 10.0, TimeInterpolation::Nearest), 1, 1, 0.0);
    expectSample(sampleTime(v, 21.0, TimeInterpolation::Nearest), 2, 2, 0.0);
}

TEST(TimeLine, LinearBlendsTheNeighbouringStepsByWhereTheTimeLies) {
    const Volume v = withTimes(3, {0.0, 10.0, 30.0});
    expectSample(sampleTime(v, 2.5, TimeInterpolation::Linear), 0, 1, 0.25);
    expectSample(sampleTime(v, 10.0, TimeInterpolation::Linear), 1, 1, 0.0);
    expectSample(sampleTime(v, 25.0, TimeInterpolation::Linear), 1, 2, 0.75);
}

TEST(TimeLine, OutsideTheSeriesTheEndStepIsHeld) {
    const Volume v = withTimes(3, {1.0, 2.0, 3.0});
    for (TimeInterpolation i : {TimeInterpolation::Nearest, TimeInterpolation::Linear}) {
        expectSample(sampleTime(v, -100.0, i), 0, 0, 0.0);
        expectSample(sampleTime(v, 3.0, i), 2, 2, 0.0);
        expectSample(sampleTime(v, 1e9, i), 2, 2, 0.0);
    }
    const Volume single = withTimes(1, {});
    expectSample(sampleTime(single, 7.0, TimeInterpolation::Linear), 0, 0, 0.0);
}

TEST(TimeLine, StepsAreTakenInTheOrderOfTheirTimes) {
    // A file may list its steps out of time order: neighbours are neighbours in time.
    const Volume v = withTimes(3, {20.0, 0.0, 10.0});
    expectSample(sampleTime(v, 15.0, TimeInterpolation::Linear), 2, 0, 0.5);
    expectSample(sampleTime(v, 2.0, TimeInterpolation::Linear), 1, 2, 0.2);
    expectSample(sampleTime(v, -1.0, TimeInterpolation::Linear), 1, 1, 0.0);
    expectSample(sampleTime(v, 99.0, TimeInterpolation::Nearest), 0, 0, 0.0);
}

TEST(TimeLine, EarlierSampleStepsBackInTimeOrder) {
    // Steps listed out of time order: times 0, 20, 10, 30 are steps 0, 2, 1, 3 in time.
    Volume v({2, 2, 2}, ScalarType::Float32, 4);
    v.setTimes({0.0, 20.0, 10.0, 30.0});
    auto one = earlierSample(v, TimeSample{1, 1, 0.0}, 1);
    ASSERT_TRUE(one);
    EXPECT_EQ(one->sample.step, 2u);
    EXPECT_EQ(one->sample.blendStep, 2u);
    EXPECT_DOUBLE_EQ(one->timeBack, 10.0);
    auto two = earlierSample(v, TimeSample{3, 3, 0.0}, 2);
    ASSERT_TRUE(two);
    EXPECT_EQ(two->sample.step, 2u);
    EXPECT_DOUBLE_EQ(two->timeBack, 20.0);
    // A blend of 20 s and 30 s at 0.25 steps back to a blend of 10 s and 20 s, 10 s earlier.
    auto blended = earlierSample(v, TimeSample{1, 3, 0.25}, 1);
    ASSERT_TRUE(blended);
    EXPECT_EQ(blended->sample.step, 2u);
    EXPECT_EQ(blended->sample.blendStep, 1u);
    EXPECT_DOUBLE_EQ(blended->sample.blend, 0.25);
    EXPECT_DOUBLE_EQ(blended->timeBack, 10.0);
    EXPECT_FALSE(earlierSample(v, TimeSample{2, 2, 0.0}, 2)) << "step 2 has one step before it";
    EXPECT_FALSE(earlierSample(v, TimeSample{0, 0, 0.0}, 1)) << "the first step has none";
    EXPECT_FALSE(earlierSample(v, TimeSample{1, 1, 0.0}, 0));
    // Without times a step's time is its index.
    Volume indexed({2, 2, 2}, ScalarType::Float32, 3);
    EXPECT_DOUBLE_EQ(earlierSample(indexed, TimeSample{2, 2, 0.0}, 2)->timeBack, 2.0);
}
