#pragma once

#include <Eigen/Core>

#include "bauvox/core/LayerRegistration.hpp"

namespace bauvox::registration {

/// Relative thickness below which a point set counts as collinear or coplanar: the RMS spread
/// across the best-fit line (plane) divided by the RMS spread along its main axis.
inline constexpr double kDegenerateThickness = 1e-3;

/// Checks that the corresponding columns of @p local and @p building can determine @p model.
/// @throws RegistrationError when there are fewer than minimumControlPoints(model) pairs, the
///         column counts differ, a coordinate is not finite, or either set is coincident,
///         collinear (every model) or coplanar (affine); the message says by how much.
void checkConfiguration(const Eigen::Matrix3Xd& local, const Eigen::Matrix3Xd& building,
                        RegistrationModel model);

/// The least-squares local -> building transform of @p model (a 4x4 affine, last row 0 0 0 1).
///
/// Rigid and similarity: Umeyama's closed form (SVD of the cross-covariance, with the reflection
/// correction, so the rotation is proper), which minimises sum |T l_i - b_i|^2 over rotations,
/// translations and (similarity) a uniform scale. Affine: the linear least-squares solution of
/// [l_i 1] X = b_i (column-pivoting QR). Calls checkConfiguration first.
/// @throws RegistrationError as checkConfiguration, or for an affine fit whose linear part is singular.
Eigen::Matrix4d estimateTransform(const Eigen::Matrix3Xd& local, const Eigen::Matrix3Xd& building,
                                  RegistrationModel model);

/// |T l_i - b_i| for every pair, in building units. Precondition: equal column counts.
Eigen::VectorXd residuals(const Eigen::Matrix4d& transform, const Eigen::Matrix3Xd& local,
                          const Eigen::Matrix3Xd& building);

/// sqrt(mean(r_i^2)); 0 for no residuals.
double rootMeanSquare(const Eigen::VectorXd& residuals) noexcept;

/// The scale factor of an affine transform: |det A|^(1/3) of its linear part A (exactly s for a
/// similarity, 1 for a rigid transform, the volume-preserving mean for an affine one).
double transformScale(const Eigen::Matrix4d& transform) noexcept;

}  // namespace bauvox::registration
