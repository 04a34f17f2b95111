/*
 * A superquadric (superellipsoid) with Solina-Bajcsy tapering along its z axis, placed in space.
 *
 * Canonical frame: q = R^T (p - center); the columns of `rotation` are the model's x, y, z axes in the cloud frame.
 * Surface (eta in [-pi/2, pi/2], omega in [-pi, pi)):
 *   x = a1 C(eta)^eps1 C(omega)^eps2,  y = a2 C(eta)^eps1 S(omega)^eps2,  z = a3 S(eta)^eps1
 * with signed powers C(t)^e = sign(cos t) |cos t|^e, then tapered: x *= (tx z/a3 + 1), y *= (ty z/a3 + 1).
 * eps1 shapes the z profile, eps2 the x-y cross-section: box ~ (0.1, 0.1), cylinder ~ (0.1, 1), ellipsoid (1, 1).
 */
#pragma once

#include "pcl_haptic/geometry/superquadric_function.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

namespace pcl_haptic {

struct Superquadric {
  Eigen::Vector3d a = Eigen::Vector3d::Ones();        ///< semi-axes a1, a2, a3 (> 0), cloud units; JSON "a"
  Eigen::Vector2d epsilon = Eigen::Vector2d::Ones();  ///< eps1 (z profile), eps2 (x-y cross-section)
  Eigen::Vector2d taper = Eigen::Vector2d::Zero();    ///< tx, ty in [-1, 1]
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< columns: model axes in the cloud frame

  /// q = R^T (p - center).
  Eigen::Vector3d toCanonical(const Eigen::Vector3d& p) const { return rotation.transpose() * (p - center); }
  /// p = R q + center.
  Eigen::Vector3d fromCanonical(const Eigen::Vector3d& q) const { return rotation * q + center; }

  /// Inside-outside function F(p): 1 on the surface, < 1 inside, > 1 outside.
  double insideOutside(const Eigen::Vector3d& p) const;
  /// Radial distance |q| (1 - F^(-eps1/2)): > 0 outside, < 0 inside, 0 on the surface.
  double signedRadialDistance(const Eigen::Vector3d& p) const;
  double radialDistance(const Eigen::Vector3d& p) const { return std::abs(signedRadialDistance(p)); }

  /// Surface point for the parameters (eta, omega), in the cloud frame.
  Eigen::Vector3d surfacePoint(double eta, double omega) const;

  /// Largest semi-axis, the scale used by scores and normalisation.
  double largestSemiAxis() const { return a.maxCoeff(); }

  /// The same surface after p -> transform * p.
  Superquadric transformed(const Eigen::Isometry3d& transform) const;
  /// The same surface after p -> factor * p (factor > 0).
  Superquadric scaled(double factor) const;

  /// Parameters within their bounds (a > 0, eps in [kMinEpsilon, kMaxEpsilon], |t| <= 1, R a rotation, finite).
  /// On failure `why` (if given) says which.
  bool isValid(std::string* why = nullptr) const;
};

/// sign(v) |v|^e: the signed power the parametric surface needs (std::pow of a negative base is NaN).
double signedPower(double v, double e);

}  // namespace pcl_haptic
