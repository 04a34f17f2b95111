/*
 * When a point set is too flat for a fit: one rule for every fitter (a plane needs two directions of spread, a
 * superquadric or a sample consensus sample of it three).
 *
 * The rule compares the eigenvalues of the points' covariance (any normalisation; ascending, as
 * Eigen::SelfAdjointEigenSolver returns them): a direction whose variance is below kDegenerateVarianceRatio times the
 * largest one carries no information (1e-10 in variance = 1e-5 in standard deviation: float coordinates carry about
 * 1e-7 relative precision, so real spread is far above it).
 */
#pragma once

#include <Eigen/Core>

namespace pcl_haptic {

/// A variance below this fraction of the largest one counts as none (see above).
constexpr double kDegenerateVarianceRatio = 1e-10;

enum class Degeneracy {
  none,        ///< spread in all three directions
  coplanar,    ///< spread in two directions only
  collinear,   ///< spread in one direction only
  coincident,  ///< no spread (or not finite)
};

/// The degeneracy of a point set from its covariance eigenvalues, ascending.
inline Degeneracy degeneracyOf(const Eigen::Vector3d& ascending_eigenvalues) {
  const Eigen::Vector3d& ev = ascending_eigenvalues;
  if (!(ev[2] > 0)) return Degeneracy::coincident;
  if (ev[1] < kDegenerateVarianceRatio * ev[2]) return Degeneracy::collinear;
  if (ev[0] < kDegenerateVarianceRatio * ev[2]) return Degeneracy::coplanar;
  return Degeneracy::none;
}

}  // namespace pcl_haptic
