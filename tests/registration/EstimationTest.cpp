#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <random>

#include <Eigen/Geometry>

#include "bauvox/registration/ControlPointRegistration.hpp"
#include "bauvox/registration/Estimation.hpp"
#include "bauvox/registration/GlmConversion.hpp"
#include "bauvox/registration/Location.hpp"
#include "bauvox/registration/RegistrationError.hpp"

using namespace bauvox;
using namespace bauvox::registration;

namespace {

/// Eight corners of a 1.2 x 0.8 x 0.3 box plus two interior points: a well-spread set.
Eigen::Matrix3Xd specimenPoints() {
    Eigen::Matrix3Xd p(3, 10);
    int c = 0;
    for (double z : {0.0, 0.3}) {
        for (double y : {0.0, 0.8}) {
            for (double x : {0.0, 1.2}) p.col(c++) << x, y, z;
        }
    }
    p.col(c++) << 0.4, 0.3, 0.1;
    p.col(c++) << 0.9, 0.5, 0.25;
    return p;
}

Eigen::Matrix4d knownSimilarity(double scale) {
    Eigen::Affine3d t = Eigen::Translation3d(412.5, -87.25, 3.5) *
                        Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, -0.3, 1.0).normalized()) * Eigen::Scaling(scale);
    return t.matrix();
}

Eigen::Matrix3Xd apply(const Eigen::Matrix4d& m, const Eigen::Matrix3Xd& p) {
    return (m.topLeftCorner<3, 3>() * p).colwise() + m.topRightCorner<3, 1>();
}

std::vector<ControlPoint> pairs(const Eigen::Matrix3Xd& local, const Eigen::Matrix3Xd& building) {
    std::vector<ControlPoint> out;
    for (Eigen::Index i = 0; i < local.cols(); ++i) {
        out.push_back({std::string("P").append(std::to_string(i)), {local(0, i), local(1, i), local(2, i)}, {building(0, i), building(1, i), building(2, i)}});
    }
    return out;
}

/// Gaussian noise with a fixed seed (Box-Muller on mt19937, the same on every platform).
Eigen::Matrix3Xd noise(Eigen::Index n, double sigma, unsigned seed) {
    std::mt19937 rng(seed);
    const auto uniform = [&] { return (static_cast<double>(rng()) + 0.5) / 4294967296.0; };
    Eigen::Matrix3Xd out(3, n);
    for (Eigen::Index i = 0; i < out.size(); ++i) {
        out.data()[i] = sigma * std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * 3.14159265358979 * uniform());
    }
    return out;
}

}  // namespace

TEST(Estimation, RecoversKnownRigidSimilarityAndAffineTransformsExactly) {
    const Eigen::Matrix3Xd local = specimenPoints();
    const Eigen::Matrix4d rigid = knownSimilarity(1.0);
    EXPECT_LT((estimateTransform(local, apply(rigid, local), RegistrationModel::Rigid) - rigid).cwiseAbs().maxCoeff(), 1e-10);

    const Eigen::Matrix4d similarity = knownSimilarity(0.001);  // millimetres to metres
    EXPECT_LT((estimateTransform(local * 1000.0, apply(similarity, local * 1000.0), RegistrationModel::Similarity) - similarity)
                  .cwiseAbs().maxCoeff(), 1e-10);

    Eigen::Matrix4d affine = knownSimilarity(1.3);
    affine(0, 1) += 0.2;  // shear
    affine(2, 2) *= 0.8;  // anisotropic scale
    EXPECT_LT((estimateTransform(local, apply(affine, local), RegistrationModel::Affine) - affine).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(Estimation, NoisyDataStaysWithinTheNoise) {
    const Eigen::Matrix3Xd local = specimenPoints();
    const Eigen::Matrix4d truth = knownSimilarity(1.0);
    const double sigma = 0.002;  // 2 mm survey noise
    const Eigen::Matrix3Xd building = apply(truth, local) + noise(local.cols(), sigma, 7);
    for (RegistrationModel model : allRegistrationModels()) {
        const RegistrationResult r = registerControlPoints(pairs(local, building), model);
        // The RMS residual of a least-squares fit stays below the RMS of the 3D noise, sqrt(3) sigma
        // (the fit absorbs some of it: 7 or 12 parameters from 30 coordinates)...
        EXPECT_LT(r.rms, std::sqrt(3.0) * sigma) << registrationModelName(model);
        EXPECT_GT(r.rms, 0.5 * sigma) << registrationModelName(model);
        // ...and the estimated transform moves every point within a few sigma of the truth.
        const Eigen::Matrix3Xd error = apply(r.matrix, local) - apply(truth, local);
        EXPECT_LT(error.colwise().norm().maxCoeff(), 3.0 * sigma) << registrationModelName(model);
        for (const PointResidual& p : r.points) EXPECT_FALSE(p.suspect) << p.name << " flagged on pure noise";
        std::printf("[ figures  ] %-10s 10 points, sigma 2 mm: RMS residual %.2f mm, largest point error vs truth %.2f mm\n",
                    std::string(registrationModelName(model)).c_str(), 1000.0 * r.rms, 1000.0 * error.colwise().norm().maxCoeff());
    }
}

TEST(Estimation, RefusesTooFewAndDegeneratePointSets) {
    const auto expectRefused = [](const Eigen::Matrix3Xd& local, RegistrationModel model, const std::string& words) {
        try {
            estimateTransform(local, local, model);
            ADD_FAILURE() << "accepted a degenerate set; expected: " << words;
        } catch (const RegistrationError& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        }
    };
    Eigen::Matrix3Xd two(3, 2);
    two << 0, 1, 0, 0, 0, 0;
    expectRefused(two, RegistrationModel::Similarity, "needs at least 3 control points, got 2");
    Eigen::Matrix3Xd three(3, 3);
    three << 0, 1, 0, 0, 0, 1, 0, 0, 0;
    expectRefused(three, RegistrationModel::Affine, "needs at least 4 control points, got 3");

    Eigen::Matrix3Xd collinear(3, 4);
    collinear << 0, 1, 2, 3, 0, 2, 4, 6, 0, 0.5, 1, 1.5;
    for (RegistrationModel model : allRegistrationModels()) expectRefused(collinear, model, "collinear");

    Eigen::Matrix3Xd coplanar(3, 5);  // the specimen's top face
    coplanar << 0, 1.2, 1.2, 0, 0.6, 0, 0, 0.8, 0.8, 0.4, 0.3, 0.3, 0.3, 0.3, 0.3;
    expectRefused(coplanar, RegistrationModel::Affine, "coplanar");
    EXPECT_NO_THROW(estimateTransform(coplanar, coplanar, RegistrationModel::Similarity));  // enough for 7 parameters

    Eigen::Matrix3Xd coincident = Eigen::Matrix3Xd::Constant(3, 4, 2.5);
    expectRefused(coincident, RegistrationModel::Rigid, "coincide");

    Eigen::Matrix3Xd notFinite = specimenPoints();
    notFinite(1, 3) = std::nan("");
    expectRefused(notFinite, RegistrationModel::Rigid, "not a finite number");

    // Good local points mapped onto a line in the building: refused on the building side.
    const Eigen::Matrix3Xd local = specimenPoints();
    Eigen::Matrix3Xd building = local;
    building.row(1).setZero();
    building.row(2).setZero();
    EXPECT_THROW(estimateTransform(local, building, RegistrationModel::Similarity), RegistrationError);
}

TEST(Estimation, ResidualsMatchAHandComputation) {
    // Identity local -> building with one point displaced by (0.03, 0.04, 0): under the rigid fit
    // of the four points, the translation moves by a quarter of the displacement and the rotation
    // stays zero by symmetry of this square, so residuals are 0.0375 m... computed by hand below.
    Eigen::Matrix3Xd local(3, 4);
    local << -1, 1, 1, -1, -1, -1, 1, 1, 0, 0, 0, 0;
    Eigen::Matrix3Xd building = local;
    building(0, 0) += 0.03;
    building(1, 0) += 0.04;
    // Translation-only test transform: residual of each point is |T l - b| by definition.
    Eigen::Matrix4d shifted = Eigen::Matrix4d::Identity();
    shifted(0, 3) = 0.01;
    const Eigen::VectorXd r = residuals(shifted, local, building);
    EXPECT_NEAR(r[0], std::hypot(0.01 - 0.03, -0.04), 1e-15);
    for (int i = 1; i < 4; ++i) EXPECT_NEAR(r[i], 0.01, 1e-15);
    EXPECT_NEAR(rootMeanSquare(r), std::sqrt((0.0004 + 0.0016 + 3 * 0.0001) / 4.0), 1e-15);

    // Similarity fit: hand computation with centroids. Centroid of building = (0.0075, 0.01, 0);
    // the optimal rotation angle theta = atan2(sum(l x b), sum(l . b)) over centred points and the
    // scale s = sum(l . R b) / sum |l|^2.
    const RegistrationResult fit = registerControlPoints(pairs(local, building), RegistrationModel::Similarity);
    const Eigen::Vector3d mb(0.0075, 0.01, 0.0);
    double cross = 0.0, dot = 0.0, norm = 0.0;
    for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d l = local.col(i), b = building.col(i) - mb;
        cross += l.x() * b.y() - l.y() * b.x();
        dot += l.dot(b);
        norm += l.squaredNorm();
    }
    const double theta = std::atan2(cross, dot);
    const double s = std::hypot(cross, dot) / norm;
    double sumSquares = 0.0;
    for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d l = local.col(i);
        const Eigen::Vector3d mapped(s * (std::cos(theta) * l.x() - std::sin(theta) * l.y()) + mb.x(),
                                     s * (std::sin(theta) * l.x() + std::cos(theta) * l.y()) + mb.y(), 0.0);
        const double residual = (mapped - building.col(i)).norm();
        EXPECT_NEAR(fit.points[static_cast<std::size_t>(i)].residual, residual, 1e-12) << i;
        sumSquares += residual * residual;
    }
    EXPECT_NEAR(fit.rms, std::sqrt(sumSquares / 4.0), 1e-12);
    EXPECT_NEAR(fit.scale, s, 1e-12);
}

TEST(Estimation, LeaveOneOutFlagsTheMisPickedPoint) {
    const Eigen::Matrix3Xd local = specimenPoints();
    const Eigen::Matrix4d truth = knownSimilarity(1.0);
    Eigen::Matrix3Xd building = apply(truth, local) + noise(local.cols(), 0.002, 11);
    building.col(5) += Eigen::Vector3d(0.06, -0.03, 0.0);  // picked the wrong corner mark
    const RegistrationResult r = registerControlPoints(pairs(local, building), RegistrationModel::Similarity);
    for (std::size_t i = 0; i < r.points.size(); ++i) {
        EXPECT_EQ(r.points[i].suspect, i == 5) << r.points[i].name << " loo " << r.points[i].leaveOneOut;
    }
    EXPECT_NEAR(r.points[5].leaveOneOut, std::hypot(0.06, 0.03), 0.01);
    double othersMax = 0.0;
    for (std::size_t i = 0; i < r.points.size(); ++i) {
        if (i != 5) othersMax = std::max(othersMax, r.points[i].leaveOneOut);
    }
    std::printf("[ figures  ] mis-picked point (67 mm off): residual %.1f mm, leave-one-out %.1f mm; others' leave-one-out at most %.1f mm\n",
                1000.0 * r.points[5].residual, 1000.0 * r.points[5].leaveOneOut, 1000.0 * othersMax);
    // With exact data nothing is suspect, however small the residuals are relative to each other.
    const RegistrationResult exact = registerControlPoints(pairs(local, apply(truth, local)), RegistrationModel::Rigid);
    for (const PointResidual& p : exact.points) EXPECT_FALSE(p.suspect);
    EXPECT_LT(exact.rms, 1e-12);
}

TEST(Estimation, LeaveOneOutIsUndefinedWhenTheRestCannotDetermineTheModel) {
    Eigen::Matrix3Xd local(3, 4);
    local << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1;
    const RegistrationResult r = registerControlPoints(pairs(local, local), RegistrationModel::Affine);
    for (const PointResidual& p : r.points) {
        EXPECT_TRUE(std::isnan(p.leaveOneOut));
        EXPECT_FALSE(p.suspect);
    }
}

TEST(Estimation, RefusesDuplicateNames) {
    auto points = pairs(specimenPoints(), specimenPoints());
    points[3].name = points[1].name;
    EXPECT_THROW(registerControlPoints(points, RegistrationModel::Rigid), RegistrationError);
}

TEST(Estimation, JsonHasTheStableKeys) {
    const Eigen::Matrix3Xd local = specimenPoints();
    const RegistrationResult r = registerControlPoints(pairs(local, apply(knownSimilarity(2.0), local)), RegistrationModel::Similarity);
    const std::string json = registrationResultJson(r);
    for (const char* key : {"\"model\":\"similarity\"", "\"matrix\":[", "\"scale\":2", "\"rms\":", "\"residuals\":[",
                            "\"name\":\"P0\"", "\"residual\":", "\"suspect\":false"}) {
        EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
    }
    const std::string table = residualTable(r);
    EXPECT_NE(table.find("P9"), std::string::npos);
    EXPECT_NE(table.find("RMS"), std::string::npos);
}

TEST(Location, TurnsAndScalesAboutThePivotAfterTheEstimate) {
    Location l;
    l.pivot = {10.0, 0.0, 0.0};
    l.rotationDegrees = {0.0, 0.0, 90.0};
    l.scale = 2.0;
    l.translation = {0.0, 0.0, 1.0};
    const glm::dmat4 m = locationMatrix(l);
    const glm::dvec4 pivot = m * glm::dvec4(10.0, 0.0, 0.0, 1.0);
    EXPECT_NEAR(glm::distance(glm::dvec3(pivot), glm::dvec3(10.0, 0.0, 1.0)), 0.0, 1e-12);  // fixed point, then shifted
    const glm::dvec4 east = m * glm::dvec4(11.0, 0.0, 0.0, 1.0);
    EXPECT_NEAR(glm::distance(glm::dvec3(east), glm::dvec3(10.0, 2.0, 1.0)), 0.0, 1e-12);    // +x turned to +y, doubled

    glm::dmat4 estimated(1.0);
    estimated[3] = glm::dvec4(5.0, 0.0, 0.0, 1.0);
    const glm::dmat4 composed = composeLocation(l, estimated);
    const glm::dvec4 p = composed * glm::dvec4(5.0, 0.0, 0.0, 1.0);  // -> estimated (10, 0, 0) -> pivot
    EXPECT_NEAR(glm::distance(glm::dvec3(p), glm::dvec3(10.0, 0.0, 1.0)), 0.0, 1e-12);
    EXPECT_NEAR(glm::distance(glm::dvec3(toGlm(toEigen(composed)) * glm::dvec4(1, 2, 3, 1)), glm::dvec3(composed * glm::dvec4(1, 2, 3, 1))), 0.0, 0.0);

    l.scale = 0.0;
    EXPECT_THROW(locationMatrix(l), Error);
}
