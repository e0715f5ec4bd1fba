// grad and laplacian of derived layers against closed forms: a linear field's gradient magnitude is
// exact everywhere in the box (central differences inside, one-sided at the faces), a quadratic
// field's Laplacian is its constant everywhere, on grids with different voxel sizes per axis and
// rotated, scaled and sheared placements; outside the operand's box both are no data.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include <glm/gtc/matrix_transform.hpp>

#include "bauvox/core/DerivedLayers.hpp"
#include "bauvox/core/Derivatives.hpp"
#include "bauvox/core/Error.hpp"

using namespace bauvox;

namespace {

using Field = std::function<double(const glm::dvec3&)>;

/// A float64 volume of 12 x 9 x 7 samples, voxels 0.1 x 0.25 x 0.05 m, its local axes turned by
/// @p direction and the whole placed by @p localToBuilding; each sample holds @p f at its building position.
std::shared_ptr<Volume> placedField(const Field& f, const glm::dmat3& direction, const glm::dmat4& localToBuilding) {
    auto v = std::make_shared<Volume>(Dims3{12, 9, 7}, ScalarType::Float64);
    v->setSpacing({0.1, 0.25, 0.05});
    v->setOrigin({-0.4, 0.3, 1.0});
    v->setDirection(direction);
    v->setLocalToBuilding(localToBuilding);
    const glm::dmat4 toBuilding = v->indexToBuilding();
    auto values = v->mutableValues<double>();
    for (std::uint64_t z = 0; z < 7; ++z)
        for (std::uint64_t y = 0; y < 9; ++y)
            for (std::uint64_t x = 0; x < 12; ++x) {
                const glm::dvec3 p(toBuilding * glm::dvec4(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z), 1.0));
                values[v->linearIndex(x, y, z)] = f(p);
            }
    return v;
}

/// A scene of file layer "a" (@p volume) and derived layer "d" = @p expression.
SceneData sceneOf(std::shared_ptr<const Volume> volume, const std::string& expression) {
    SceneData data;
    VolumeLayer a;
    a.name = std::string("a");  // (GCC 12 -Wrestrict false positive on a literal)
    a.file = "a.vdb";
    VolumeLayer d;
    d.name = std::string("d");
    d.expression = expression;
    data.scene.volumes = {a, d};
    data.volumes = {std::move(volume), nullptr};
    return data;
}

struct Placement {
    const char* name;
    glm::dmat3 direction;
    glm::dmat4 localToBuilding;
};

std::vector<Placement> placements() {
    const glm::dmat3 turned = glm::dmat3(glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1.0, 2.0, -0.5))));
    glm::dmat4 scaled = glm::scale(glm::rotate(glm::dmat4(1.0), -0.4, glm::dvec3(0, 0, 1)), glm::dvec3(1.7));
    scaled[3] = glm::dvec4(3.0, -2.0, 0.5, 1.0);
    glm::dmat4 sheared(1.0);
    sheared[1][0] = 0.35;  // local y leans along building x: grid axes not perpendicular
    sheared[2][1] = -0.2;
    return {{"axis-aligned", glm::dmat3(1.0), glm::dmat4(1.0)},
            {"rotated grid, scaled and turned placement", turned, scaled},
            {"sheared placement", turned, sheared}};
}

/// Building points at grid index q of @p v.
glm::dvec3 at(const Volume& v, const glm::dvec3& q) { return glm::dvec3(v.indexToBuilding() * glm::dvec4(q, 1.0)); }

}  // namespace

TEST(Derivatives, GradientOfALinearFieldIsExactEverywhereInTheBox) {
    const glm::dvec3 c(1.5, -2.0, 0.75);
    const Field linear = [&](const glm::dvec3& p) { return glm::dot(c, p) + 4.0; };
    for (const Placement& placement : placements()) {
        SCOPED_TRACE(placement.name);
        const auto v = placedField(linear, placement.direction, placement.localToBuilding);
        const DerivedLayerEvaluator evaluator(sceneOf(v, "grad(a)"));
        // Interior, between samples, on a face, in a corner.
        for (const glm::dvec3& q : {glm::dvec3(5.3, 4.1, 3.7), glm::dvec3(1.0, 1.0, 1.0), glm::dvec3(0.0, 4.5, 3.2), glm::dvec3(11.0, 8.0, 6.0),
                                    glm::dvec3(0.4, 7.6, 0.2)}) {
            EXPECT_NEAR(evaluator.valueAt(1, at(*v, q)), glm::length(c), 1e-9) << q.x << ", " << q.y << ", " << q.z;
        }
        EXPECT_TRUE(std::isnan(evaluator.valueAt(1, at(*v, {-0.5, 4.0, 3.0})))) << "no data outside a's box";
        EXPECT_TRUE(std::isnan(evaluator.valueAt(1, at(*v, {5.0, 4.0, 6.2}))));
    }
}

TEST(Derivatives, LaplacianOfAQuadraticFieldIsItsConstant) {
    // f = p^T A p + b.p: Laplacian 2 tr(A) = 2 (1.0 + 3.0 - 0.5) = 7.
    const glm::dmat3 quadratic(1.0, 0.4, -0.3, 0.4, 3.0, 0.8, -0.3, 0.8, -0.5);
    const Field f = [&](const glm::dvec3& p) { return glm::dot(p, quadratic * p) + glm::dot(glm::dvec3(0.5, -1.0, 2.0), p) - 1.0; };
    for (const Placement& placement : placements()) {
        SCOPED_TRACE(placement.name);
        const auto v = placedField(f, placement.direction, placement.localToBuilding);
        const DerivedLayerEvaluator evaluator(sceneOf(v, "laplacian(a)"));
        for (const glm::dvec3& q : {glm::dvec3(5.3, 4.1, 3.7), glm::dvec3(2.0, 2.0, 2.0), glm::dvec3(0.0, 4.5, 3.2), glm::dvec3(11.0, 8.0, 6.0)}) {
            EXPECT_NEAR(evaluator.valueAt(1, at(*v, q)), 7.0, 1e-7) << q.x << ", " << q.y << ", " << q.z;
        }
        EXPECT_TRUE(std::isnan(evaluator.valueAt(1, at(*v, {12.5, 4.0, 3.0}))));
    }
}

TEST(Derivatives, UnitsArePerMetreOfTheBuilding) {
    // The same samples read as a grid with twice the voxel size: half the gradient, a quarter of the Laplacian.
    const Field f = [](const glm::dvec3& p) { return 3.0 * p.x + p.y * p.y; };
    glm::dmat4 doubled = glm::scale(glm::dmat4(1.0), glm::dvec3(2.0));
    const auto v = placedField(f, glm::dmat3(1.0), glm::dmat4(1.0));
    auto stretched = std::make_shared<Volume>(*v);
    stretched->setLocalToBuilding(doubled);
    const glm::dvec3 q(5.0, 4.0, 3.0);
    const double y = at(*v, q).y;
    EXPECT_NEAR(DerivedLayerEvaluator(sceneOf(v, "grad(a)")).valueAt(1, at(*v, q)), std::hypot(3.0, 2.0 * y), 1e-9);
    EXPECT_NEAR(DerivedLayerEvaluator(sceneOf(stretched, "grad(a)")).valueAt(1, at(*stretched, q)), 0.5 * std::hypot(3.0, 2.0 * y), 1e-9);
    EXPECT_NEAR(DerivedLayerEvaluator(sceneOf(v, "laplacian(a)")).valueAt(1, at(*v, q)), 2.0, 1e-9);
    EXPECT_NEAR(DerivedLayerEvaluator(sceneOf(stretched, "laplacian(a)")).valueAt(1, at(*stretched, q)), 0.5, 1e-9);
}

TEST(Derivatives, FlatAxesContributeNothingAndNanStaysNan) {
    // One sample along z, two along y: the x derivative alone remains.
    const auto sample = [](const glm::dvec3& q) { return 2.0 * q.x + 5.0 * q.y; };
    const glm::dvec3 dims(6.0, 2.0, 1.0);
    EXPECT_DOUBLE_EQ(gradientMagnitudeAt<double>(sample, glm::dvec3(2.5, 0.5, 0.0), dims, glm::dmat3(1.0)), std::hypot(2.0, 5.0));
    EXPECT_DOUBLE_EQ(laplacianAt<double>(sample, glm::dvec3(2.5, 0.5, 0.0), dims, glm::dmat3(1.0)), 0.0);
    const auto hole = [](const glm::dvec3& q) { return q.x > 3.2 ? std::nan("") : q.x; };
    EXPECT_TRUE(std::isnan(gradientMagnitudeAt<double>(hole, glm::dvec3(2.5, 0.5, 0.0), dims, glm::dmat3(1.0))));
    EXPECT_DOUBLE_EQ(gradientMagnitudeAt<double>(hole, glm::dvec3(1.5, 0.5, 0.0), dims, glm::dmat3(1.0)), 1.0);
    EXPECT_TRUE(std::isnan(laplacianAt<double>(hole, glm::dvec3(2.5, 0.5, 0.0), dims, glm::dmat3(1.0))));
}

TEST(Derivatives, ADerivativeOfADerivedLayerIsRefused) {
    SceneData data = sceneOf(placedField([](const glm::dvec3& p) { return p.x; }, glm::dmat3(1.0), glm::dmat4(1.0)), "a * 2");
    VolumeLayer g;
    g.name = std::string("g");
    g.expression = std::string("grad(d)");
    data.scene.volumes.push_back(g);
    data.volumes.push_back(nullptr);
    EXPECT_THROW(DerivedLayerEvaluator{data}, Error);
}

TEST(TimeOperators, PrevAndRateAreTheClosedFormsOfTheSteps) {
    // Three constant steps 1, 4, 10 at 0 s, 2 s and 5 s.
    auto v = std::make_shared<Volume>(Dims3{4, 4, 4}, ScalarType::Float32, 3);
    v->setTimes({0.0, 2.0, 5.0});
    const float values[] = {1.0f, 4.0f, 10.0f};
    for (std::size_t s = 0; s < 3; ++s)
        for (float& x : v->mutableValues<float>(s)) x = values[s];
    const glm::dvec3 inside(1.5, 1.5, 1.5);
    const auto valueAt = [&](const std::string& expression, double time, TimeInterpolation interpolation) {
        SceneData data = sceneOf(v, expression);
        data.scene.time = SceneTime{time, interpolation};
        return DerivedLayerEvaluator(data).valueAt(1, inside);
    };
    EXPECT_DOUBLE_EQ(valueAt("prev(a)", 5.0, TimeInterpolation::Nearest), 4.0);
    EXPECT_DOUBLE_EQ(valueAt("prev(a, 2)", 5.0, TimeInterpolation::Nearest), 1.0);
    EXPECT_DOUBLE_EQ(valueAt("a - prev(a)", 5.0, TimeInterpolation::Nearest), 6.0);
    EXPECT_DOUBLE_EQ(valueAt("rate(a)", 5.0, TimeInterpolation::Nearest), 2.0) << "(10 - 4) / 3 s";
    EXPECT_DOUBLE_EQ(valueAt("rate(a)", 2.0, TimeInterpolation::Nearest), 1.5) << "(4 - 1) / 2 s";
    EXPECT_TRUE(std::isnan(valueAt("prev(a)", 0.0, TimeInterpolation::Nearest))) << "no step before the first";
    EXPECT_TRUE(std::isnan(valueAt("rate(a)", 0.0, TimeInterpolation::Nearest)));
    EXPECT_TRUE(std::isnan(valueAt("prev(a, 3)", 5.0, TimeInterpolation::Nearest)));
    // Halfway between 2 s and 5 s, blended: a = 7, prev(a) = 2.5 (halfway between 1 and 4), 2.5 s earlier.
    EXPECT_DOUBLE_EQ(valueAt("a", 3.5, TimeInterpolation::Linear), 7.0);
    EXPECT_DOUBLE_EQ(valueAt("prev(a)", 3.5, TimeInterpolation::Linear), 2.5);
    EXPECT_DOUBLE_EQ(valueAt("rate(a)", 3.5, TimeInterpolation::Linear), 4.5 / 2.5);
    // A frozen layer steps back from its frozen step.
    SceneData frozen = sceneOf(v, "prev(a)");
    frozen.scene.volumes[0].time.frozenStep = 1;
    EXPECT_DOUBLE_EQ(DerivedLayerEvaluator(frozen).valueAt(1, inside), 1.0);
}
