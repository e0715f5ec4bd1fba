#include <gtest/gtest.h>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/TransferFunction.hpp"

using namespace bauvox;

TEST(TransferFunction, InterpolatesColourAndOpacityLinearly) {
    TransferFunction tf({{0.0, {0, 0, 0}}, {0.5, {1, 0.5, 0}}, {1.0, {1, 1, 1}}}, {{0.2, 0.0}, {0.6, 0.8}});
    EXPECT_NEAR(tf.evaluate(0.25).r, 0.5, 1e-12);
    EXPECT_NEAR(tf.evaluate(0.25).g, 0.25, 1e-12);
    EXPECT_NEAR(tf.evaluate(0.75).g, 0.75, 1e-12);
    EXPECT_NEAR(tf.evaluate(0.4).a, 0.4, 1e-12);
    // Outside the knots the end values hold.
    EXPECT_EQ(tf.evaluate(0.1).a, 0.0);
    EXPECT_NEAR(tf.evaluate(0.9).a, 0.8, 1e-12);
    EXPECT_EQ(tf.evaluate(-3.0), tf.evaluate(0.0));
    EXPECT_EQ(tf.evaluate(7.0), tf.evaluate(1.0));
}

TEST(TransferFunction, TableSamplesEvenlyIncludingBothEnds) {
    const TransferFunction tf = TransferFunction::preset("grayscale");
    const auto table = tf.sampleTable(256);
    ASSERT_EQ(table.size(), 256u);
    EXPECT_FLOAT_EQ(table.front().r, 0.0f);
    EXPECT_FLOAT_EQ(table.back().r, 1.0f);
    EXPECT_FLOAT_EQ(table.back().a, 1.0f);
    EXPECT_NEAR(table[51].g, 0.2f, 1e-6f);
    EXPECT_NEAR(table[51].a, 0.2f, 1e-6f);
}

TEST(TransferFunction, EveryPresetLoadsAndKnowsItsName) {
    for (auto name : TransferFunction::presetNames()) {
        const TransferFunction tf = TransferFunction::preset(name);
        EXPECT_EQ(tf.presetName(), name);
        EXPECT_GE(tf.colourKnots().size(), 2u);
        EXPECT_EQ(tf.colourKnots().front().position, 0.0);
        EXPECT_EQ(tf.colourKnots().back().position, 1.0);
    }
    EXPECT_NEAR(TransferFunction::preset("jet").evaluate(0.5).g, 1.0, 1e-12);  // jet is green-yellow in the middle
    const auto viridisStart = TransferFunction::preset("viridis").evaluate(0.0);
    EXPECT_NEAR(viridisStart.r, 0x44 / 255.0, 1e-12);
}

TEST(TransferFunction, EditingColoursForgetsThePreset) {
    TransferFunction tf = TransferFunction::preset("viridis");
    auto knots = tf.colourKnots();
    knots[0].rgb = {1, 0, 0};
    const TransferFunction edited(knots, tf.opacityKnots());
    EXPECT_EQ(edited.presetName(), "");
}

TEST(TransferFunction, UnknownPresetListsTheKnownOnes) {
    try {
        TransferFunction::preset("rainbow");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("viridis"), std::string::npos) << e.what();
    }
}

TEST(TransferFunction, RejectsInvalidKnots) {
    EXPECT_THROW(TransferFunction({}, {{0.0, 1.0}}), Error);
    EXPECT_THROW(TransferFunction({{0.0, {0, 0, 0}}}, {}), Error);
    EXPECT_THROW(TransferFunction({{1.5, {0, 0, 0}}}, {{0.0, 1.0}}), Error);
    EXPECT_THROW(TransferFunction({{0.5, {0, 0, 0}}, {0.2, {0, 0, 0}}}, {{0.0, 1.0}}), Error);
    EXPECT_THROW(TransferFunction({{0.0, {0, 2, 0}}}, {{0.0, 1.0}}), Error);
    EXPECT_THROW(TransferFunction({{0.0, {0, 0, 0}}}, {{0.0, -0.1}}), Error);
}
