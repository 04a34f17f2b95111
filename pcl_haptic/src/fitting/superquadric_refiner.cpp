#include "pcl_haptic/fitting/superquadric_refiner.h"

#include "superquadric_costs.h"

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
/// Points per cost function (see superquadric_costs.h): large enough that Ceres' per-block work is negligible, small
/// enough that its scratch Jacobian of one block stays small.
constexpr std::size_t kChunkPoints = 256;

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

SuperquadricRefinementResult SuperquadricRefiner::refine(const std::vector<Eigen::Vector3d>& points,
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
  Eigen::Map<Eigen::Vector3d>(x.size) = initial.a / scale;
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
  ceres::Problem problem(problem_options);
  // The loss is folded into the chunks' residuals (superquadric_costs.h), not handed to Ceres.
  std::unique_ptr<ceres::LossFunction> loss(makeLoss(opt.loss, opt.loss_scale / scale));
  std::vector<Eigen::Vector3d> local(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d pn = (points[i] - mean) / scale;
    local[i] = support ? Eigen::Vector3d(plane_basis.transpose() * pn + Eigen::Vector3d(0, 0, plane_offset)) : pn;
  }
  for (std::size_t begin = 0; begin < local.size(); begin += kChunkPoints) {
    const int count = static_cast<int>(std::min(kChunkPoints, local.size() - begin));
    const Eigen::Vector3d* chunk = local.data() + begin;
    using detail::FreePose;
    using detail::PointChunkCost;
    using detail::SupportPose;
    if (support) {
      ceres::CostFunction* cost =
          opt.fit_taper ? static_cast<ceres::CostFunction*>(new PointChunkCost<SupportPose, true>(chunk, count, loss.get()))
                        : new PointChunkCost<SupportPose, false>(chunk, count, loss.get());
      problem.AddResidualBlock(cost, nullptr, x.size, x.eps, x.taper, x.uv, x.gap, x.yaw);
    } else {
      ceres::CostFunction* cost =
          opt.fit_taper ? static_cast<ceres::CostFunction*>(new PointChunkCost<FreePose, true>(chunk, count, loss.get()))
                        : new PointChunkCost<FreePose, false>(chunk, count, loss.get());
      problem.AddResidualBlock(cost, nullptr, x.size, x.eps, x.taper, x.center, x.quat);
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
  // 13 parameters in a normalised frame: the normal equations are well conditioned, and cheaper than QR of the
  // n x 13 Jacobian (8 % of the instructions).
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = opt.max_iterations;
  solver_options.function_tolerance = opt.function_tolerance;
  solver_options.num_threads = 1;
  // Bounded problems get Ceres' projected line search on every step. It pays (partial views: 5 points more success,
  // 15 % fewer iterations than without it); quadratic interpolation lets it test the step with the cost alone, where
  // the default cubic one evaluates the Jacobian a second time per iteration (40 % of the fit's time).
  solver_options.line_search_interpolation_type = ceres::QUADRATIC;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);

  // Back to the cloud frame.
  SuperquadricRefinementResult out;
  Superquadric& m = out.model;
  m.a = Eigen::Map<Eigen::Vector3d>(x.size) * scale;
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
        s.a = sd.segment<3>(k) * scale; k += 3;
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
