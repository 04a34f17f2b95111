#include "pcl_haptic/fitting/superquadric_refiner.h"

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace pcl_haptic {
namespace {

/// Sizes are kept above this fraction of the cloud's RMS radius (a > 0 with a margin for the exponents).
constexpr double kMinNormalisedSize = 1e-3;
/// ... and below this multiple: a flat patch otherwise lets a size run away.
constexpr double kMaxNormalisedSize = 50.0;

/*
 * Cost functions. The radial distance in the model's canonical frame is differentiated automatically (ceres::Jet,
 * the shared kernel of superquadric_function.h) with respect to the shape parameters and the canonical point; the
 * rigid part q = R^T (p - c) is chained by hand. That keeps the Jets at 10 (8 without taper) dimensions instead of
 * 14 and evaluates the rotation in doubles: 4x faster than differentiating the whole chain (benchmark). Evaluations
 * without Jacobians use plain doubles.
 */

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

/// Copies the shape part of the gradient into Ceres' Jacobian blocks 0 (size), 1 (eps), 2 (taper).
void writeShapeJacobians(double** jacobians, const double* d_a, const double* d_eps, const double* d_taper) {
  if (jacobians[0]) std::copy(d_a, d_a + 3, jacobians[0]);
  if (jacobians[1]) std::copy(d_eps, d_eps + 2, jacobians[1]);
  if (jacobians[2]) std::copy(d_taper, d_taper + 2, jacobians[2]);
}

/// Free pose: blocks size (3), eps (2), taper (2), centre (3), rotation (Eigen quaternion x y z w, 4).
template <bool kTaper>
class FreePoseCost final : public ceres::SizedCostFunction<1, 3, 2, 2, 3, 4> {
 public:
  explicit FreePoseCost(const Eigen::Vector3d& p) : p_(p) {}
  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    const Eigen::Map<const Eigen::Quaterniond> quat(x[4]);
    const Eigen::Matrix3d R = quat.toRotationMatrix();
    const Eigen::Vector3d d = p_ - Eigen::Map<const Eigen::Vector3d>(x[3]);
    const Eigen::Vector3d q = R.transpose() * d;
    if (!jacobians) {
      residual[0] = superquadric::signedRadialDistance(x[0], x[1], x[2], q.data());
      return true;
    }
    double d_a[3], d_eps[2], d_taper[2];
    Eigen::Vector3d g;
    residual[0] = kernelWithGradient<kTaper>(x[0], x[1], x[2], q.data(), d_a, d_eps, d_taper, g.data());
    writeShapeJacobians(jacobians, d_a, d_eps, d_taper);
    if (jacobians[3]) Eigen::Map<Eigen::RowVector3d>{jacobians[3]} = -(R * g).transpose();
    if (jacobians[4]) {
      // q = R(quat)^T d with R^T d = (w^2 - v.v) d + 2 v (v.d) - 2 w (v x d), v = (x, y, z).
      const Eigen::Vector3d v = quat.vec();
      const double w = quat.w();
      Eigen::Matrix3d cross_d;
      cross_d << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0;
      const Eigen::Matrix3d dq_dv = -2 * d * v.transpose() + 2 * v.dot(d) * Eigen::Matrix3d::Identity() +
                                    2 * v * d.transpose() + 2 * w * cross_d;
      const Eigen::Vector3d dq_dw = 2 * w * d - 2 * v.cross(d);
      Eigen::Map<Eigen::RowVector3d>{jacobians[4]} = g.transpose() * dq_dv;
      jacobians[4][3] = g.dot(dq_dw);
    }
    return true;
  }

 private:
  Eigen::Vector3d p_;
};

/// Support-plane pose: the point is given in the plane frame (z = height above the plane); blocks size (3), eps (2),
/// taper (2), in-plane centre uv (2), gap (1: centre height = a3 + gap), yaw about the normal (1).
template <bool kTaper>
class SupportPoseCost final : public ceres::SizedCostFunction<1, 3, 2, 2, 2, 1, 1> {
 public:
  explicit SupportPoseCost(const Eigen::Vector3d& p) : p_(p) {}
  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    const double* a = x[0];
    const double dx = p_.x() - x[3][0], dy = p_.y() - x[3][1], dz = p_.z() - (a[2] + x[4][0]);
    const double c = std::cos(x[5][0]), s = std::sin(x[5][0]);
    const double q[3] = {c * dx + s * dy, -s * dx + c * dy, dz};
    if (!jacobians) {
      residual[0] = superquadric::signedRadialDistance(x[0], x[1], x[2], q);
      return true;
    }
    double d_a[3], d_eps[2], d_taper[2], g[3];
    residual[0] = kernelWithGradient<kTaper>(x[0], x[1], x[2], q, d_a, d_eps, d_taper, g);
    // d r / d centre = -(Rz g); the centre's height is a3 + gap.
    const double gc_x = c * g[0] - s * g[1], gc_y = s * g[0] + c * g[1], gc_z = g[2];
    d_a[2] -= gc_z;
    writeShapeJacobians(jacobians, d_a, d_eps, d_taper);
    if (jacobians[3]) { jacobians[3][0] = -gc_x; jacobians[3][1] = -gc_y; }
    if (jacobians[4]) jacobians[4][0] = -gc_z;
    if (jacobians[5]) jacobians[5][0] = g[0] * q[1] - g[1] * q[0];
    return true;
  }

 private:
  Eigen::Vector3d p_;
};

/// An orthonormal frame whose third column is the unit normal n.
Eigen::Matrix3d planeFrame(const Eigen::Vector3d& n) {
  const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = (helper - helper.dot(n) * n).normalized();
  Eigen::Matrix3d B;
  B.col(0) = e1;
  B.col(1) = n.cross(e1);
  B.col(2) = n;
  return B;
}

ceres::LossFunction* makeLoss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::huber: return new ceres::HuberLoss(scale);
    case RobustLoss::cauchy: return new ceres::CauchyLoss(scale);
    case RobustLoss::none: break;
  }
  return nullptr;
}

/// The parameter blocks of one refinement, in the normalised frame.
struct Parameters {
  double size[3], eps[2], taper[2];
  // free pose
  double center[3], quat[4];
  // support pose
  double uv[2], gap[1], yaw[1];
};

}  // namespace

int superquadricParameterCount(const SuperquadricRefinerOptions& options) {
  int n = 3 + 2 + (options.fit_taper ? 2 : 0);
  if (options.support_plane) n += 2 + (options.rest_on_support ? 0 : 1) + 1;
  else n += 3 + 3;
  return n;
}

SuperquadricRefinement SuperquadricRefiner::refine(const std::vector<Eigen::Vector3d>& points,
                                                   const Superquadric& initial) const {
  const SuperquadricRefinerOptions& opt = options_;
  const int n_params = superquadricParameterCount(opt);
  if (static_cast<int>(points.size()) < n_params)
    throw std::invalid_argument("superquadric refinement needs at least " + std::to_string(n_params) +
                                " points, got " + std::to_string(points.size()));
  std::string why;
  if (!initial.isValid(&why)) throw std::invalid_argument("invalid initial superquadric: " + why);
  if (opt.loss != RobustLoss::none && !(opt.loss_scale > 0))
    throw std::invalid_argument("a robust loss needs a positive loss_scale");

  // Normalised frame: centroid at the origin, unit RMS radius.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("superquadric refinement: non-finite point");
    mean += p;
  }
  mean /= static_cast<double>(points.size());
  double sum_sq = 0;
  for (const auto& p : points) sum_sq += (p - mean).squaredNorm();
  double scale = std::sqrt(sum_sq / points.size());
  if (!(scale > 0)) throw std::invalid_argument("superquadric refinement: all points coincide");

  Parameters x{};
  Eigen::Map<Eigen::Vector3d>(x.size) = initial.size / scale;
  Eigen::Map<Eigen::Vector2d>(x.eps) = initial.epsilon;
  Eigen::Map<Eigen::Vector2d>(x.taper) = initial.taper;
  for (int i = 0; i < 3; ++i) x.size[i] = std::clamp(x.size[i], 2 * kMinNormalisedSize, kMaxNormalisedSize / 2);

  // Support plane in the normalised frame: n.p' + d' = 0.
  Eigen::Matrix3d plane_basis = Eigen::Matrix3d::Identity();
  double plane_offset = 0;
  const bool support = opt.support_plane.has_value();
  if (support) {
    const Eigen::Vector4d& pl = *opt.support_plane;
    const double norm = pl.head<3>().norm();
    if (!pl.allFinite() || !(norm > 0)) throw std::invalid_argument("support plane needs a finite non-zero normal");
    const Eigen::Vector3d n = pl.head<3>() / norm;
    plane_offset = (pl[3] / norm + n.dot(mean)) / scale;
    plane_basis = planeFrame(n);
    // Initial pose: centre in the plane frame, yaw from the initial x axis projected onto the plane.
    const Eigen::Vector3d c_plane = plane_basis.transpose() * ((initial.center - mean) / scale) +
                                    Eigen::Vector3d(0, 0, plane_offset);
    x.uv[0] = c_plane.x();
    x.uv[1] = c_plane.y();
    x.gap[0] = opt.rest_on_support ? 0.0 : std::max(0.0, c_plane.z() - x.size[2]);
    const Eigen::Vector3d ax = plane_basis.transpose() * initial.rotation.col(0);
    x.yaw[0] = std::atan2(ax.y(), ax.x());
  } else {
    Eigen::Map<Eigen::Vector3d>(x.center) = (initial.center - mean) / scale;
    Eigen::Map<Eigen::Quaterniond>(x.quat) = Eigen::Quaterniond(initial.rotation).normalized();
  }

  ceres::Problem::Options problem_options;
  problem_options.disable_all_safety_checks = true;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  // One loss object shared by all residuals; the problem must not delete it once per residual.
  std::unique_ptr<ceres::LossFunction> loss(makeLoss(opt.loss, opt.loss_scale / scale));
  std::vector<Eigen::Vector3d> local(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d pn = (points[i] - mean) / scale;
    if (support) {
      local[i] = plane_basis.transpose() * pn + Eigen::Vector3d(0, 0, plane_offset);
      ceres::CostFunction* cost = opt.fit_taper ? static_cast<ceres::CostFunction*>(new SupportPoseCost<true>(local[i]))
                                                : new SupportPoseCost<false>(local[i]);
      problem.AddResidualBlock(cost, loss.get(), x.size, x.eps, x.taper, x.uv, x.gap, x.yaw);
    } else {
      local[i] = pn;
      ceres::CostFunction* cost = opt.fit_taper ? static_cast<ceres::CostFunction*>(new FreePoseCost<true>(pn))
                                                : new FreePoseCost<false>(pn);
      problem.AddResidualBlock(cost, loss.get(), x.size, x.eps, x.taper, x.center, x.quat);
    }
  }
  for (int i = 0; i < 3; ++i) {
    problem.SetParameterLowerBound(x.size, i, kMinNormalisedSize);
    problem.SetParameterUpperBound(x.size, i, kMaxNormalisedSize);
  }
  for (int i = 0; i < 2; ++i) {
    problem.SetParameterLowerBound(x.eps, i, kMinEpsilon);
    problem.SetParameterUpperBound(x.eps, i, kMaxEpsilon);
    problem.SetParameterLowerBound(x.taper, i, -kMaxTaper);
    problem.SetParameterUpperBound(x.taper, i, kMaxTaper);
  }
  if (!opt.fit_taper) problem.SetParameterBlockConstant(x.taper);
  if (support) {
    problem.SetParameterLowerBound(x.gap, 0, 0.0);
    if (opt.rest_on_support) problem.SetParameterBlockConstant(x.gap);
  } else {
    problem.SetManifold(x.quat, new ceres::EigenQuaternionManifold);
  }

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = opt.max_iterations;
  solver_options.function_tolerance = opt.function_tolerance;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);

  // Back to the cloud frame.
  SuperquadricRefinement out;
  Superquadric& m = out.model;
  m.size = Eigen::Map<Eigen::Vector3d>(x.size) * scale;
  m.epsilon = Eigen::Map<Eigen::Vector2d>(x.eps);
  m.taper = Eigen::Map<Eigen::Vector2d>(x.taper);
  if (support) {
    m.rotation = plane_basis * Eigen::AngleAxisd(x.yaw[0], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d c_plane(x.uv[0], x.uv[1], x.size[2] + x.gap[0] - plane_offset);
    m.center = plane_basis * c_plane * scale + mean;
  } else {
    const Eigen::Quaterniond q = Eigen::Map<Eigen::Quaterniond>(x.quat).normalized();
    m.rotation = q.toRotationMatrix();
    m.center = Eigen::Map<Eigen::Vector3d>(x.center) * scale + mean;
  }
  double sum_r2 = 0;
  for (const auto& p : points) {
    const double r = m.signedRadialDistance(p);
    sum_r2 += r * r;
  }
  out.rms = std::sqrt(sum_r2 / points.size());
  out.final_cost = summary.final_cost;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.converged = summary.termination_type == ceres::CONVERGENCE;

  if (opt.compute_stddev && static_cast<int>(points.size()) > n_params) {
    ceres::Covariance::Options cov_options;
    cov_options.algorithm_type = ceres::DENSE_SVD;
    cov_options.null_space_rank = -1;  // a sphere's rotation is unobservable: pseudo-inverse, not failure
    cov_options.num_threads = 1;
    ceres::Covariance covariance(cov_options);
    std::vector<const double*> blocks = {x.size, x.eps};
    if (opt.fit_taper) blocks.push_back(x.taper);
    if (support) {
      blocks.push_back(x.uv);
      if (!opt.rest_on_support) blocks.push_back(x.gap);
      blocks.push_back(x.yaw);
    } else {
      blocks.push_back(x.center);
      blocks.push_back(x.quat);
    }
    if (covariance.Compute(blocks, &problem)) {
      Eigen::MatrixXd C(n_params, n_params);
      if (covariance.GetCovarianceMatrixInTangentSpace(blocks, C.data())) {
        // Residual variance in normalised units (Ceres assumes unit variance).
        const double sigma2 = sum_r2 / (scale * scale) / (points.size() - n_params);
        C *= sigma2;
        const Eigen::VectorXd sd = C.diagonal().cwiseMax(0).cwiseSqrt();
        SuperquadricStdDev& s = out.stddev;
        int k = 0;
        s.size = sd.segment<3>(k) * scale; k += 3;
        s.epsilon = sd.segment<2>(k); k += 2;
        if (opt.fit_taper) { s.taper = sd.segment<2>(k); k += 2; }
        if (support) {
          // centre = B (u, v, a3 + gap) (normalised): propagate the covariance through that linear map.
          Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, n_params);
          const int iu = k;
          J.block<3, 1>(0, 2) = plane_basis.col(2);  // d centre / d a3
          J.block<3, 1>(0, iu) = plane_basis.col(0);
          J.block<3, 1>(0, iu + 1) = plane_basis.col(1);
          k += 2;
          if (!opt.rest_on_support) { J.block<3, 1>(0, k) = plane_basis.col(2); k += 1; }
          const Eigen::Matrix3d Cc = J * C * J.transpose();
          s.center = Cc.diagonal().cwiseMax(0).cwiseSqrt() * scale;
          s.rotation = Eigen::Vector3d(0, 0, sd[k]);
        } else {
          s.center = sd.segment<3>(k) * scale; k += 3;
          // The manifold's tangent is a world-frame rotation vector of half the angle: angle = 2 |delta|.
          const Eigen::Matrix3d Cr = 4.0 * m.rotation.transpose() * C.block<3, 3>(k, k) * m.rotation;
          s.rotation = Cr.diagonal().cwiseMax(0).cwiseSqrt();
        }
        out.has_stddev = true;
      }
    }
  }
  return out;
}

}  // namespace pcl_haptic
