#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <glm/mat4x4.hpp>

#include "bauvox/core/LayerRegistration.hpp"

namespace bauvox::registration {

/// How well one control point fits the estimated transform.
struct PointResidual {
    std::string name;
    /// T(local) - building, in building units.
    Eigen::Vector3d error = Eigen::Vector3d::Zero();
    /// |error|.
    double residual = 0.0;
    /// The residual of this point under the transform estimated from all the *other* points;
    /// NaN when the others alone cannot determine the model (too few, or degenerate).
    double leaveOneOut = 0.0;
    /// True when leaveOneOut is far above the others' (RegistrationOptions::suspectFactor times
    /// their median, and above numerical noise): a likely mis-picked point.
    bool suspect = false;
};

/// The transform estimated from a set of control points, with its error figures.
struct RegistrationResult {
    RegistrationModel model = RegistrationModel::Similarity;
    /// local -> building, a 4x4 affine.
    Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
    /// transformScale(matrix).
    double scale = 1.0;
    /// Root mean square of the residuals, building units.
    double rms = 0.0;
    double maxResidual = 0.0;
    /// One entry per control point, in input order.
    std::vector<PointResidual> points;
};

/// Options of registerControlPoints.
struct RegistrationOptions {
    /// A point is suspect when its leave-one-out residual exceeds this many times the median
    /// leave-one-out residual of the other points.
    double suspectFactor = 3.0;
};

/// Estimates the local -> building transform of @p model from @p points and reports per-point
/// residuals, the RMS, and leave-one-out residuals with suspect flags.
/// @throws RegistrationError (too few or degenerate points, duplicate or empty names).
RegistrationResult registerControlPoints(std::span<const ControlPoint> points, RegistrationModel model,
                                         const RegistrationOptions& options = {});

/// @p result as the stable JSON object of `bauvox register --json`:
/// {"model":..., "matrix":[16 numbers, row-major, local->building], "scale":s, "rms":r,
///  "max_residual":m, "residuals":[{"name":..., "residual":d, "leave_one_out":d|null,
///  "suspect":bool, "error":[dx,dy,dz]}, ...]}
std::string registrationResultJson(const RegistrationResult& result);

/// @p result as a plain-text table for the terminal (one line per point, then RMS and scale).
std::string residualTable(const RegistrationResult& result);

/// The local -> building transform a scene layer's control points determine (its model, its
/// points): what places the layer in place of its file's own transform.
/// @throws RegistrationError (too few or degenerate points).
glm::dmat4 estimateLocalToBuilding(const LayerRegistration& registration);

/// The control points' local and building coordinates as 3 x n matrices (columns in order).
void toMatrices(std::span<const ControlPoint> points, Eigen::Matrix3Xd& local, Eigen::Matrix3Xd& building);

}  // namespace bauvox::registration
