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
 * (SuperquadricRefiner). getModelType() returns SACMODEL_SUPERQUADRIC, a value that is none of PCL's SacModel
 * enumerators (see there): PCL's estimators never call it, and neither SACSegmentation nor a user's switch on PCL's
 * model types can mistake it for one of PCL's models.
 * computeModelCoefficients and countWithinDistance are thread-safe (RANSAC may run them in an OpenMP loop).
 */
#pragma once

#include "pcl_haptic/geometry/superquadric.h"

#include "pcl_haptic/fitting/superquadric_fit.h"

#include <pcl/sample_consensus/model_types.h>
#include <pcl/sample_consensus/sac_model.h>

#include <Eigen/Core>

namespace pcl_haptic {

/// The model type of SampleConsensusModelSuperquadric. pcl::SacModel has no fixed underlying type, so only values
/// in the range of its enumerators' bits are valid (0 .. 31 for PCL 1.13's 0 .. 18; a cast of anything larger,
/// e.g. 1000, is undefined behaviour and trips -fsanitize=enum). 31 is the largest valid value, no PCL enumerator
/// now, and the last one PCL would reach by adding models.
constexpr int kSacModelSuperquadricValue = 31;
static_assert(pcl::SACMODEL_ELLIPSE3D < kSacModelSuperquadricValue,
              "PCL's SacModel reached the superquadric's value: pick another unused one");
constexpr pcl::SacModel SACMODEL_SUPERQUADRIC = static_cast<pcl::SacModel>(kSacModelSuperquadricValue);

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

  /// Points in a minimal sample: the fewest a superquadric fit accepts (more than the 11 untapered parameters, so
  /// the sample fit is overdetermined).
  static constexpr unsigned kSampleSize = static_cast<unsigned>(kMinSuperquadricFitPoints);
  static_assert(kSampleSize > 11, "the sample fit needs more points than the 11 untapered parameters");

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
  /// SACMODEL_SUPERQUADRIC: none of PCL's model types (see there).
  pcl::SacModel getModelType() const override { return SACMODEL_SUPERQUADRIC; }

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
};

}  // namespace pcl_haptic

#ifdef PCL_NO_PRECOMPILE
#include "pcl_haptic/sample_consensus/impl/sac_model_superquadric.hpp"
#endif
