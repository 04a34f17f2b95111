/*
 * SampleConsensusModelSuperquadric: a superquadric as a pcl::SampleConsensusModel, so that PCL's own estimators
 * (RandomSampleConsensus, MEstimatorSampleConsensus, LeastMedianSquares, ProgressiveSampleConsensus, ...) run it
 * unchanged.
 *
 * Model coefficients (14 floats, cloud frame; see superquadricFromCoefficients):
 *   [0..2]  a1 a2 a3        semi-axes
 *   [3..4]  eps1 eps2       shape exponents
 *   [5..6]  tx ty           tapering along the model z axis
 *   [7..9]  cx cy cz        centre
 *   [10..13] qw qx qy qz    rotation (unit quaternion; the model axes in the cloud frame)
 * Distances are the radial distance of Gross & Boult (absolute value).
 *
 * A minimal sample is kSampleSize points: computeModelCoefficients fits a superquadric (no taper) to them by
 * radial least squares from their moments. optimizeModelCoefficients refines all 13 parameters on the inliers
 * (SuperquadricRefiner). getModelType() returns pcl::SACMODEL_TORUS, a value PCL 1.13 declares but does not
 * implement: PCL's estimators never call it, and SACSegmentation cannot create this model by enum anyway.
 * computeModelCoefficients and countWithinDistance are thread-safe (RANSAC may run them in an OpenMP loop).
 */
#pragma once

#include "pcl_haptic/geometry/superquadric.h"

#include <pcl/sample_consensus/sac_model.h>

#include <Eigen/Core>

namespace pcl_haptic {

/// Number of coefficients of the superquadric SAC model.
constexpr unsigned kSuperquadricCoefficients = 14;

/// Coefficients <-> value type (the quaternion is normalised on the way in).
Superquadric superquadricFromCoefficients(const Eigen::VectorXf& coefficients);
Eigen::VectorXf superquadricToCoefficients(const Superquadric& sq);

template <typename PointT>
class SampleConsensusModelSuperquadric : public pcl::SampleConsensusModel<PointT> {
 public:
  using Base = pcl::SampleConsensusModel<PointT>;
  using PointCloud = typename Base::PointCloud;
  using PointCloudPtr = typename Base::PointCloudPtr;
  using PointCloudConstPtr = typename Base::PointCloudConstPtr;
  using Ptr = std::shared_ptr<SampleConsensusModelSuperquadric<PointT>>;
  using ConstPtr = std::shared_ptr<const SampleConsensusModelSuperquadric<PointT>>;

  /// Points in a minimal sample (more than the 11 untapered parameters, so the sample fit is overdetermined).
  static constexpr unsigned kSampleSize = 20;

  explicit SampleConsensusModelSuperquadric(const PointCloudConstPtr& cloud, bool random = false);
  SampleConsensusModelSuperquadric(const PointCloudConstPtr& cloud, const pcl::Indices& indices, bool random = false);
  ~SampleConsensusModelSuperquadric() override = default;

  bool computeModelCoefficients(const pcl::Indices& samples, Eigen::VectorXf& model_coefficients) const override;
  void getDistancesToModel(const Eigen::VectorXf& model_coefficients, std::vector<double>& distances) const override;
  void selectWithinDistance(const Eigen::VectorXf& model_coefficients, const double threshold,
                            pcl::Indices& inliers) override;
  std::size_t countWithinDistance(const Eigen::VectorXf& model_coefficients, const double threshold) const override;
  void optimizeModelCoefficients(const pcl::Indices& inliers, const Eigen::VectorXf& model_coefficients,
                                 Eigen::VectorXf& optimized_coefficients) const override;
  /// Projects each inlier onto the surface along the ray from the model's centre (projectRadially: the foot of the
  /// radial distance).
  void projectPoints(const pcl::Indices& inliers, const Eigen::VectorXf& model_coefficients,
                     PointCloud& projected_points, bool copy_data_fields = true) const override;
  bool doSamplesVerifyModel(const std::set<pcl::index_t>& indices, const Eigen::VectorXf& model_coefficients,
                            const double threshold) const override;
  /// pcl::SACMODEL_TORUS: an enum value PCL 1.13 does not implement (see the file comment).
  pcl::SacModel getModelType() const override { return pcl::SACMODEL_TORUS; }

 protected:
  using Base::indices_;
  using Base::input_;
  using Base::model_name_;
  using Base::model_size_;
  using Base::sample_size_;
  using Base::error_sqr_dists_;

  bool isModelValid(const Eigen::VectorXf& model_coefficients) const override;
  bool isSampleGood(const pcl::Indices& samples) const override;

 private:
  void initModel();
  std::vector<Eigen::Vector3d> gather(const pcl::Indices& indices) const;
};

}  // namespace pcl_haptic

#define PCL_INSTANTIATE_SampleConsensusModelSuperquadric(T) \
  template class pcl_haptic::SampleConsensusModelSuperquadric<T>;

#ifdef PCL_NO_PRECOMPILE
#include "pcl_haptic/sample_consensus/impl/sac_model_superquadric.hpp"
#endif
