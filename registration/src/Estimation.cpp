#include "bauvox/registration/Estimation.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "bauvox/registration/RegistrationError.hpp"

namespace bauvox::registration {

namespace {

std::string formatLength(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", v);
    return text;
}

/// The shape of a point set: RMS spread along its principal axes (descending) and the largest
/// distance of any point from the best-fit line and plane.
struct Shape {
    Eigen::Vector3d spread;
    double offLine = 0.0;
    double offPlane = 0.0;
};

Shape shapeOf(const Eigen::Matrix3Xd& points) {
    const Eigen::Vector3d mean = points.rowwise().mean();
    const Eigen::Matrix3Xd centred = points.colwise() - mean;
    const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred, Eigen::ComputeFullU);
    Shape shape;
    shape.spread = svd.singularValues() / std::sqrt(static_cast<double>(points.cols()));
    const Eigen::Matrix3Xd inAxes = svd.matrixU().transpose() * centred;
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
        shape.offLine = std::max(shape.offLine, inAxes.col(i).tail<2>().norm());
        shape.offPlane = std::max(shape.offPlane, std::abs(inAxes(2, i)));
    }
    return shape;
}

void checkSet(const Eigen::Matrix3Xd& points, const char* frame, const char* unit, RegistrationModel model) {
    if (!points.allFinite()) {
        throw RegistrationError(std::string("a ") + frame + " control point coordinate is not a finite number");
    }
    const Shape s = shapeOf(points);
    const double magnitude = std::max(1.0, points.cwiseAbs().maxCoeff());
    if (s.spread[0] <= 1e-12 * magnitude) {
        throw RegistrationError(std::string("the control points coincide in ") + frame +
                                " coordinates: they determine no transform");
    }
    if (s.spread[1] < kDegenerateThickness * s.spread[0]) {
        throw RegistrationError(std::string("the control points are collinear in ") + frame +
                                " coordinates (every point lies within " + formatLength(s.offLine) + unit +
                                " of one line), so the rotation about that line is undetermined; "
                                "add a control point away from the line");
    }
    if (model == RegistrationModel::Affine && s.spread[2] < kDegenerateThickness * s.spread[0]) {
        throw RegistrationError(std::string("the control points are coplanar in ") + frame +
                                " coordinates (every point lies within " + formatLength(s.offPlane) + unit +
                                " of one plane), so an affine transform is undetermined across it; "
                                "add a control point off the plane or use the similarity model");
    }
}

}  // namespace

void checkConfiguration(const Eigen::Matrix3Xd& local, const Eigen::Matrix3Xd& building, RegistrationModel model) {
    if (local.cols() != building.cols()) {
        throw RegistrationError("local and building control point counts differ (" + std::to_string(local.cols()) +
                                " and " + std::to_string(building.cols()) + ")");
    }
    const auto needed = static_cast<Eigen::Index>(minimumControlPoints(model));
    if (local.cols() < needed) {
        throw RegistrationError("the " + std::string(registrationModelName(model)) + " model needs at least " +
                                std::to_string(needed) + " control points, got " + std::to_string(local.cols()));
    }
    checkSet(local, "local", " units", model);
    checkSet(building, "building", " m", model);
}

Eigen::Matrix4d estimateTransform(const Eigen::Matrix3Xd& local, const Eigen::Matrix3Xd& building,
                                  RegistrationModel model) {
    checkConfiguration(local, building, model);
    if (model != RegistrationModel::Affine) {
        return Eigen::umeyama(local, building, model == RegistrationModel::Similarity);
    }
    const Eigen::Index n = local.cols();
    Eigen::MatrixXd design(n, 4);
    design.leftCols<3>() = local.transpose();
    design.col(3).setOnes();
    const Eigen::MatrixXd solution = design.colPivHouseholderQr().solve(building.transpose());  // 4 x 3
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topRows<3>() = solution.transpose();
    // Both sets span 3D, yet a least-squares map can still collapse them when the pairs disagree wildly.
    const Eigen::Matrix3d linear = m.topLeftCorner<3, 3>();
    const double norm = linear.norm();
    if (!m.allFinite() || std::abs(linear.determinant()) <= 1e-12 * norm * norm * norm) {
        throw RegistrationError("the affine fit is singular: the control points do not determine a 3D map");
    }
    return m;
}

Eigen::VectorXd residuals(const Eigen::Matrix4d& transform, const Eigen::Matrix3Xd& local,
                          const Eigen::Matrix3Xd& building) {
    const Eigen::Matrix3Xd mapped =
        (transform.topLeftCorner<3, 3>() * local).colwise() + transform.topRightCorner<3, 1>();
    return (mapped - building).colwise().norm().transpose();
}

double rootMeanSquare(const Eigen::VectorXd& r) noexcept {
    if (r.size() == 0) return 0.0;
    return std::sqrt(r.squaredNorm() / static_cast<double>(r.size()));
}

double transformScale(const Eigen::Matrix4d& transform) noexcept {
    return std::cbrt(std::abs(transform.topLeftCorner<3, 3>().determinant()));
}

}  // namespace bauvox::registration
