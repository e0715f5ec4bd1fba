#include <gtest/gtest.h>

#include <set>
#include <string>

#include "bauvox/core/RenderMode.hpp"

using namespace bauvox;

TEST(RenderModeTraits, TableIsInEnumOrderAndNamesRoundTrip) {
    std::set<std::string_view> names, labels;
    for (std::size_t i = 0; i < kRenderModeTraits.size(); ++i) {
        const RenderModeTraits& t = kRenderModeTraits[i];
        EXPECT_EQ(static_cast<std::size_t>(t.mode), i);
        EXPECT_EQ(&traits(t.mode), &t);
        EXPECT_TRUE(names.insert(t.name).second) << "duplicate name " << t.name;
        EXPECT_TRUE(labels.insert(t.label).second) << "duplicate label " << t.label;
        EXPECT_EQ(renderModeFromName(t.name), t.mode);
    }
    EXPECT_EQ(allRenderModes().size(), kRenderModeTraits.size());
    EXPECT_FALSE(renderModeFromName("boundry"));
}

TEST(RenderModeTraits, EveryModeDrawsSomethingAndItsKernelsAgreeWithItsFields) {
    for (const RenderModeTraits& t : kRenderModeTraits) {
        SCOPED_TRACE(std::string(t.name));
        EXPECT_TRUE(t.isBounded() || t.isUnbounded()) << "a mode with no kernel draws nothing";
        // Only the along-ray kernel reduces samples to one value.
        EXPECT_EQ(t.unbounded == UnboundedKernel::AlongRay, t.reduction != AlongRayReduction::None);
        // Lit kernels need the gradient; the others never read it.
        const bool lit = t.bounded == BoundedKernel::SurfaceCrossing || t.bounded == BoundedKernel::OpaqueSurfaceCrossing ||
                         t.unbounded == UnboundedKernel::TransparentSurfaces;
        if (lit) {
            EXPECT_EQ(t.gradient, GradientUse::Always);
        }
        if (t.unbounded == UnboundedKernel::Cloud) {
            EXPECT_EQ(t.gradient, GradientUse::WhenCloudLit);
        }
        if (!lit && t.unbounded != UnboundedKernel::Cloud) {
            EXPECT_EQ(t.gradient, GradientUse::Never);
        }
        // The settings a mode lists are the ones its kernels read.
        EXPECT_EQ(t.uses(kSettingCuts), t.bounded == BoundedKernel::CutPlanes);
        EXPECT_EQ(t.uses(kSettingOpaqueSurface), t.bounded == BoundedKernel::OpaqueSurfaceCrossing);
        EXPECT_EQ(t.uses(kSettingMaxHits), t.unbounded == UnboundedKernel::TransparentSurfaces);
        EXPECT_EQ(t.uses(kSettingSurfaceOpacity), t.unbounded == UnboundedKernel::TransparentSurfaces);
        EXPECT_EQ(t.uses(kSettingAccumulation), t.reduction == AlongRayReduction::Integral);
        EXPECT_EQ(t.uses(kSettingCloud), t.unbounded == UnboundedKernel::Cloud);
        EXPECT_EQ(t.uses(kSettingSurfaceThreshold), lit);
        // Skipping the running extreme only makes sense for the extreme reductions.
        if (t.skipping == EmptySpaceSkipping::RunningExtreme) {
            EXPECT_TRUE(t.reduction == AlongRayReduction::Maximum || t.reduction == AlongRayReduction::Minimum);
        }
        if (t.skipping == EmptySpaceSkipping::TransparentBlocks) {
            EXPECT_EQ(t.unbounded, UnboundedKernel::Cloud);
        }
        // The probe reports a hit value exactly for the modes that end rays.
        const bool atHit = t.probe == ProbeKind::ValueAtHit || t.probe == ProbeKind::ValueAtHitElseCrossings;
        EXPECT_EQ(atHit, t.isBounded());
    }
}

TEST(RenderModeTraits, TheSevenPrototypeModesKeepTheirMeaning) {
    EXPECT_FALSE(isBounded(RenderMode::Maximum));
    EXPECT_TRUE(isBounded(RenderMode::Boundary));
    EXPECT_TRUE(isBounded(RenderMode::CrossSection));
    EXPECT_TRUE(isBounded(RenderMode::TransparentOpaqueBoundary));
    EXPECT_TRUE(traits(RenderMode::TransparentOpaqueBoundary).isUnbounded()) << "its transparent surface";
    EXPECT_FALSE(traits(RenderMode::Boundary).isUnbounded());
    EXPECT_EQ(traits(RenderMode::Average).reduction, AlongRayReduction::Mean);
    EXPECT_EQ(renderModeName(RenderMode::TransparentBoundary), "transparent-boundary");
}
