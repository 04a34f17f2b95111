#include "pcl_haptic/fitting/plane_fit.h"

#include "pcl_haptic/common/degeneracy.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <string>

namespace pcl_haptic {
namespace {

// The viewpoint is "in the plane" when closer than this fraction of the cloud's extent.
constexpr double kViewpointInPlane = 1e-9;

// Deterministic sign for a direction that has no physical orientation: largest component positive.
Eigen::Vector3d canonicalSign(const Eigen::Vector3d& axis) {
  Eigen::Index largest = 0;
  axis.cwiseAbs().maxCoeff(&largest);
  return axis[largest] < 0 ? Eigen::Vector3d(-axis) : axis;
}

}  // namespace

pcl::ModelCoefficients PlaneFitResult::modelCoefficients() const {
  pcl::ModelCoefficients out;
  const Eigen::Vector4d c = coefficients();
  out.values.assign({static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]),
                     static_cast<float>(c[3])});
  return out;
}

void fitPcaPlane(const Eigen::Matrix3Xd& points, const Eigen::Vector3d& viewpoint, PlaneFitResult& result) {
  const Eigen::Index n = points.cols();
  if (n < 3) throw PlaneFitError("a plane needs at least 3 points, got " + std::to_string(n));
  if (!points.allFinite()) throw PlaneFitError("the points are not all finite");
  // Two passes in double, centred on the centroid: exact enough for clouds far from the origin.
  const Eigen::Vector3d centroid = points.rowwise().mean();
  const Eigen::Matrix3Xd centred = points.colwise() - centroid;
  const Eigen::Matrix3d covariance = centred * centred.transpose() / static_cast<double>(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d eigenvalues = solver.eigenvalues().cwiseMax(0.0);
  const Degeneracy degeneracy = degeneracyOf(eigenvalues);
  if (degeneracy == Degeneracy::coincident) throw PlaneFitError("all " + std::to_string(n) + " points coincide");
  if (degeneracy == Degeneracy::collinear)
    throw PlaneFitError("the " + std::to_string(n) + " points are collinear: they do not define a plane");

  Eigen::Vector3d normal = solver.eigenvectors().col(0).normalized();
  const double extent = std::sqrt(eigenvalues[2]);
  const double towards_viewpoint = normal.dot(viewpoint - centroid);
  if (std::abs(towards_viewpoint) <= kViewpointInPlane * extent)
    normal = canonicalSign(normal);
  else if (towards_viewpoint < 0)
    normal = -normal;
  const Eigen::Vector3d u = canonicalSign(solver.eigenvectors().col(2).normalized());

  result.centroid = centroid;
  result.normal = normal;
  result.d = -normal.dot(centroid);
  result.eigenvalues = eigenvalues;
  result.u_axis = u;
  result.v_axis = normal.cross(u).normalized();
  // sigma from the distances rather than sqrt(eigenvalue): exact down to 0 for points in a plane.
  const Eigen::RowVectorXd distances = normal.transpose() * centred;
  result.sigma = std::sqrt(distances.squaredNorm() / static_cast<double>(n));
  result.min_distance = std::min(0.0, distances.minCoeff());
  result.max_distance = std::max(0.0, distances.maxCoeff());
  result.flatness = eigenvalues[1] > 0 ? 1.0 - eigenvalues[0] / eigenvalues[1] : 0.0;
}

}  // namespace pcl_haptic

#ifndef PCL_NO_PRECOMPILE
#include "pcl_haptic/fitting/impl/plane_fit.hpp"

// PCL's own templates compiled in here rather than called in libpcl_sample_consensus / libpcl_search: those
// libraries (and kdtree, octree behind them) are bound symbol by symbol when a tool starts (bench_startup).
#include <pcl/sample_consensus/impl/ransac.hpp>
#include <pcl/sample_consensus/impl/sac_model_plane.hpp>

#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

PCL_INSTANTIATE(PlaneFitter, PCL_XYZ_POINT_TYPES)
#endif  // PCL_NO_PRECOMPILE
