/*
 * PCA plane of a contact cloud, as in the paper's planar contour experiment: the plane through the centroid whose
 * normal is the eigenvector of the smallest eigenvalue of the covariance, and sigma, the standard deviation of the
 * points' distances to that plane.
 *
 * Orientation rule: the normal points towards the viewpoint (default the origin, i.e. the camera of the cloud's
 * frame; setViewPoint changes it), so "above the plane" (positive signed distance) is the viewpoint's side. When the
 * viewpoint lies in the plane (closer than 1e-9 of the cloud's extent), the normal's largest component is made
 * positive instead.
 *
 * Robust mode (setRansacDistanceThreshold > 0): PCL's SampleConsensusModelPlane + RandomSampleConsensus find the
 * points within the distance of the best plane; the PCA then runs on those inliers only (selected once more within
 * the distance of that PCA plane). PCL's RANSAC uses a fixed seed, so the result is deterministic.
 *
 * Errors (PlaneFitError): fewer than 3 points, a non-finite point, all points (nearly) collinear or coincident,
 * too few RANSAC inliers.
 */
#pragma once

#include "pcl_haptic/common/exceptions.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace pcl_haptic {

struct PlaneFitResult {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< mean of the inliers
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit normal, oriented by the rule above
  double d = 0.0;                                      ///< plane: normal . p + d = 0
  /// Eigenvalues of the inliers' covariance (normalised by the number of points), ascending; units m^2.
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  /// In-plane frame: u = major principal axis, v = normal x u; (u, v, normal) is right-handed.
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v_axis = Eigen::Vector3d::UnitY();
  /// Standard deviation of the inliers' distances to the plane = sqrt(eigenvalues[0]) (their mean distance is 0).
  double sigma = 0.0;
  double min_distance = 0.0;  ///< smallest signed distance among the inliers (<= 0)
  double max_distance = 0.0;  ///< largest signed distance among the inliers (>= 0)
  /// 1 - eigenvalues[0] / eigenvalues[1], in [0, 1]: 1 for points exactly in a plane, near 0 when the spread
  /// across the plane is as large as the smaller in-plane spread (the normal is then ill-defined).
  double flatness = 1.0;
  pcl::Indices indices;           ///< the points considered (setIndices or all), in input order
  std::vector<double> distances;  ///< signed distance of each of `indices` to the plane, same order
  pcl::Indices inliers;           ///< the points the plane was fitted to (all of `indices` without RANSAC)
  pcl::Indices outliers;          ///< indices \ inliers, in input order
  bool robust = false;            ///< RANSAC was used

  /// Coefficients in pcl::ModelCoefficients / SACMODEL_PLANE order: a, b, c, d.
  Eigen::Vector4d coefficients() const { return {normal.x(), normal.y(), normal.z(), d}; }
  pcl::ModelCoefficients modelCoefficients() const;
  double signedDistance(const Eigen::Vector3d& p) const { return normal.dot(p) + d; }
  /// Orthogonal projection of p onto the plane.
  Eigen::Vector3d project(const Eigen::Vector3d& p) const { return p - signedDistance(p) * normal; }
  /// In-plane coordinates (u, v) of p relative to the centroid.
  Eigen::Vector2d toPlane(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = p - centroid;
    return {u_axis.dot(q), v_axis.dot(q)};
  }
  /// The plane point with in-plane coordinates uv.
  Eigen::Vector3d fromPlane(const Eigen::Vector2d& uv) const { return centroid + uv.x() * u_axis + uv.y() * v_axis; }
};

/// The PCA part, shared by all point types: plane of `points` (3 x N, already finite), oriented towards `viewpoint`.
/// Fills every field but indices, distances, inliers, outliers, robust. Throws PlaneFitError.
void fitPcaPlane(const Eigen::Matrix3Xd& points, const Eigen::Vector3d& viewpoint, PlaneFitResult& result);

template <typename PointT>
class PlaneFitter : public pcl::PCLBase<PointT> {
 public:
  using Ptr = std::shared_ptr<PlaneFitter<PointT>>;
  using ConstPtr = std::shared_ptr<const PlaneFitter<PointT>>;
  using PointCloud = pcl::PointCloud<PointT>;

  PlaneFitter() = default;

  /// The point the normal points towards (default: origin).
  void setViewPoint(const Eigen::Vector3d& viewpoint) { viewpoint_ = viewpoint; }
  const Eigen::Vector3d& getViewPoint() const { return viewpoint_; }

  /// Robust mode: RANSAC with this inlier distance (cloud units) before the PCA; 0 (default) disables it.
  void setRansacDistanceThreshold(double distance) { ransac_distance_ = distance; }
  double getRansacDistanceThreshold() const { return ransac_distance_; }
  void setRansacMaxIterations(int iterations) { ransac_iterations_ = iterations; }
  int getRansacMaxIterations() const { return ransac_iterations_; }
  void setRansacProbability(double probability) { ransac_probability_ = probability; }
  double getRansacProbability() const { return ransac_probability_; }

  /// Fits the plane to the input cloud (restricted to the indices, if set). Throws PlaneFitError.
  void compute(PlaneFitResult& result);

 protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::initCompute;
  using pcl::PCLBase<PointT>::deinitCompute;

 private:
  pcl::Indices ransacInliers() const;

  Eigen::Vector3d viewpoint_ = Eigen::Vector3d::Zero();
  double ransac_distance_ = 0.0;
  int ransac_iterations_ = 1000;
  double ransac_probability_ = 0.99;
};

}  // namespace pcl_haptic

#ifdef PCL_NO_PRECOMPILE
#include "pcl_haptic/fitting/impl/plane_fit.hpp"
#endif
