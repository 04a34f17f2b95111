/*
 * Ceres cost functions of the superquadric refiner (private to the library).
 *
 * The radial distance in the model's canonical frame is differentiated automatically (ceres::Jet, the shared kernel
 * of superquadric_function.h) with respect to the shape parameters and the canonical point; the rigid part
 * q = R^T (p - c) is chained by hand. That keeps the Jets at 10 (8 without taper) dimensions instead of 14 and
 * evaluates the rotation in doubles: 4x faster than differentiating the whole chain. Evaluations without Jacobians
 * use plain doubles.
 *
 * One cost function holds a chunk of points (one residual each) rather than one residual block per point: Ceres'
 * bookkeeping per residual block (preparing, validating and scattering each block) was a third of a fit's
 * instructions. Ceres would apply a robust loss to a block's whole squared norm, so the loss is folded into each
 * point's residual instead: r' = sign(r) sqrt(rho(r^2)), J' = rho'(r^2) |r| / sqrt(rho(r^2)) J. The cost
 * 1/2 sum rho(r^2) and its gradient are exactly those of a per-point loss; only the Gauss-Newton curvature of points
 * beyond the loss scale differs from Ceres' own weighting (rho' instead of rho'^2 r^2 / rho: at most 2x).
 */
#pragma once

#include "pcl_haptic/geometry/superquadric_function.h"

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <vector>

namespace pcl_haptic {
namespace detail {

/// Radial distance at the canonical point `q` and its gradient with respect to a, eps, taper and q.
template <bool kTaper>
double kernelWithGradient(const double* a, const double* eps, const double* taper, const double* q, double* d_a,
                          double* d_eps, double* d_taper, double* d_q) {
  constexpr int kDim = kTaper ? 10 : 8;
  using Jet = ceres::Jet<double, kDim>;
  Jet ja[3], je[2], jt[2], jq[3];
  int k = 0;
  for (int i = 0; i < 3; ++i) ja[i] = Jet(a[i], k++);
  for (int i = 0; i < 2; ++i) je[i] = Jet(eps[i], k++);
  for (int i = 0; i < 2; ++i) jt[i] = kTaper ? Jet(taper[i], k++) : Jet(taper[i]);
  for (int i = 0; i < 3; ++i) jq[i] = Jet(q[i], k++);
  const Jet r = superquadric::signedRadialDistance(ja, je, jt, jq);
  k = 0;
  for (int i = 0; i < 3; ++i) d_a[i] = r.v[k++];
  for (int i = 0; i < 2; ++i) d_eps[i] = r.v[k++];
  for (int i = 0; i < 2; ++i) d_taper[i] = kTaper ? r.v[k++] : 0.0;
  for (int i = 0; i < 3; ++i) d_q[i] = r.v[k++];
  return r.a;
}

/// Copies the shape part of the gradient into the Jacobian rows of blocks 0 (size), 1 (eps), 2 (taper).
inline void writeShapeRows(double* const* rows, const double* d_a, const double* d_eps, const double* d_taper) {
  if (rows[0]) std::copy(d_a, d_a + 3, rows[0]);
  if (rows[1]) std::copy(d_eps, d_eps + 2, rows[1]);
  if (rows[2]) std::copy(d_taper, d_taper + 2, rows[2]);
}

/// Free pose: blocks size (3), eps (2), taper (2), centre (3), rotation (Eigen quaternion x y z w, 4).
struct FreePose {
  static constexpr int kBlockSizes[] = {3, 2, 2, 3, 4};

  /// What every point of a chunk shares: the rotation matrix.
  explicit FreePose(double const* const* x) : quat(x[4]), R(quat.toRotationMatrix()) {}

  /// Residual of point p and, if `rows` is given, its Jacobian row in each requested block (rows[k] may be null).
  template <bool kTaper>
  double evaluate(double const* const* x, const Eigen::Vector3d& p, double* const* rows) const {
    const Eigen::Vector3d d = p - Eigen::Map<const Eigen::Vector3d>(x[3]);
    const Eigen::Vector3d q = R.transpose() * d;
    if (!rows) return superquadric::signedRadialDistance(x[0], x[1], x[2], q.data());
    double d_a[3], d_eps[2], d_taper[2];
    Eigen::Vector3d g;
    const double r = kernelWithGradient<kTaper>(x[0], x[1], x[2], q.data(), d_a, d_eps, d_taper, g.data());
    writeShapeRows(rows, d_a, d_eps, d_taper);
    if (rows[3]) Eigen::Map<Eigen::RowVector3d>{rows[3]} = -(R * g).transpose();
    if (rows[4]) {
      // q = R(quat)^T d with R^T d = (w^2 - v.v) d + 2 v (v.d) - 2 w (v x d), v = (x, y, z).
      const Eigen::Vector3d v = quat.vec();
      const double w = quat.w();
      Eigen::Matrix3d cross_d;
      cross_d << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0;
      const Eigen::Matrix3d dq_dv = -2 * d * v.transpose() + 2 * v.dot(d) * Eigen::Matrix3d::Identity() +
                                    2 * v * d.transpose() + 2 * w * cross_d;
      const Eigen::Vector3d dq_dw = 2 * w * d - 2 * v.cross(d);
      Eigen::Map<Eigen::RowVector3d>{rows[4]} = g.transpose() * dq_dv;
      rows[4][3] = g.dot(dq_dw);
    }
    return r;
  }

  Eigen::Map<const Eigen::Quaterniond> quat;
  Eigen::Matrix3d R;
};

/// Support-plane pose: points are given in the plane frame (z = height above the plane); blocks size (3), eps (2),
/// taper (2), in-plane centre uv (2), gap (1: centre height = a3 + gap), yaw about the normal (1).
struct SupportPose {
  static constexpr int kBlockSizes[] = {3, 2, 2, 2, 1, 1};

  explicit SupportPose(double const* const* x) : c(std::cos(x[5][0])), s(std::sin(x[5][0])) {}

  template <bool kTaper>
  double evaluate(double const* const* x, const Eigen::Vector3d& p, double* const* rows) const {
    const double* a = x[0];
    const double dx = p.x() - x[3][0], dy = p.y() - x[3][1], dz = p.z() - (a[2] + x[4][0]);
    const double q[3] = {c * dx + s * dy, -s * dx + c * dy, dz};
    if (!rows) return superquadric::signedRadialDistance(x[0], x[1], x[2], q);
    double d_a[3], d_eps[2], d_taper[2], g[3];
    const double r = kernelWithGradient<kTaper>(x[0], x[1], x[2], q, d_a, d_eps, d_taper, g);
    // d r / d centre = -(Rz g); the centre's height is a3 + gap.
    const double gc_x = c * g[0] - s * g[1], gc_y = s * g[0] + c * g[1], gc_z = g[2];
    d_a[2] -= gc_z;
    writeShapeRows(rows, d_a, d_eps, d_taper);
    if (rows[3]) { rows[3][0] = -gc_x; rows[3][1] = -gc_y; }
    if (rows[4]) rows[4][0] = -gc_z;
    if (rows[5]) rows[5][0] = g[0] * q[1] - g[1] * q[0];
    return r;
  }

  double c, s;
};

/// The radial residuals of a chunk of points (normalised frame, or the plane frame for SupportPose), with an
/// optional robust loss folded in (see the file comment). Points and loss must outlive the cost function.
template <class Pose, bool kTaper>
class PointChunkCost final : public ceres::CostFunction {
 public:
  static constexpr int kBlocks = static_cast<int>(std::size(Pose::kBlockSizes));

  PointChunkCost(const Eigen::Vector3d* points, int count, const ceres::LossFunction* loss)
      : points_(points), loss_(loss) {
    set_num_residuals(count);
    for (int size : Pose::kBlockSizes) mutable_parameter_block_sizes()->push_back(size);
  }

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const Pose pose(x);
    double* rows[kBlocks];
    for (int i = 0; i < num_residuals(); ++i) {
      if (jacobians)
        for (int k = 0; k < kBlocks; ++k) rows[k] = jacobians[k] ? jacobians[k] + i * Pose::kBlockSizes[k] : nullptr;
      double r = pose.template evaluate<kTaper>(x, points_[i], jacobians ? rows : nullptr);
      if (loss_) r = foldLoss(r, jacobians ? rows : nullptr);
      residuals[i] = r;
    }
    return true;
  }

 private:
  /// r -> sign(r) sqrt(rho(r^2)); scales the point's Jacobian rows by d r' / d r.
  double foldLoss(double r, double* const* rows) const {
    const double s = r * r;
    double rho[3];
    loss_->Evaluate(s, rho);
    const double root = std::sqrt(rho[0]);
    if (rows) {
      // d r'/d r = rho' |r| / sqrt(rho) -> 1 as r -> 0 (rho(s) ~ s for every loss Ceres ships).
      const double slope = root > 0 ? rho[1] * std::abs(r) / root : 1.0;
      for (int k = 0; k < kBlocks; ++k)
        if (rows[k])
          for (int j = 0; j < Pose::kBlockSizes[k]; ++j) rows[k][j] *= slope;
    }
    return r < 0 ? -root : root;
  }

  const Eigen::Vector3d* points_;
  const ceres::LossFunction* loss_;
};

}  // namespace detail
}  // namespace pcl_haptic
