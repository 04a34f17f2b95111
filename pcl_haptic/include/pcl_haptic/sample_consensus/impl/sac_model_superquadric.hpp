#pragma once

#include "pcl_haptic/common/degeneracy.h"
#include "pcl_haptic/common/point_adapter.h"
#include "pcl_haptic/fitting/superquadric_fit.h"
#include "pcl_haptic/fitting/superquadric_refiner.h"
#include "pcl_haptic/geometry/superquadric_sampling.h"
#include "pcl_haptic/sample_consensus/sac_model_superquadric.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <exception>

namespace pcl_haptic {

template <typename PointT>
SampleConsensusModelSuperquadric<PointT>::SampleConsensusModelSuperquadric(const PointCloudConstPtr& cloud,
                                                                           bool random)
    : Base(cloud, random) {
  initModel();
}

template <typename PointT>
SampleConsensusModelSuperquadric<PointT>::SampleConsensusModelSuperquadric(const PointCloudConstPtr& cloud,
                                                                           const pcl::Indices& indices, bool random)
    : Base(cloud, indices, random) {
  initModel();
}

template <typename PointT>
void SampleConsensusModelSuperquadric<PointT>::initModel() {
  model_name_ = "SampleConsensusModelSuperquadric";
  sample_size_ = kSampleSize;
  model_size_ = kSuperquadricCoefficients;
}

template <typename PointT>
bool SampleConsensusModelSuperquadric<PointT>::isSampleGood(const pcl::Indices& samples) const {
  if (samples.size() != sample_size_) return false;
  // Enough spread in all three directions: no collinear or coplanar samples.
  const std::vector<Eigen::Vector3d> pts = gatherPoints(*input_, samples);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) {
    if (!p.allFinite()) return false;
    mean += p;
  }
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  return degeneracyOf(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov, Eigen::EigenvaluesOnly).eigenvalues()) ==
         Degeneracy::none;
}

template <typename PointT>
bool SampleConsensusModelSuperquadric<PointT>::computeModelCoefficients(const pcl::Indices& samples,
                                                                        Eigen::VectorXf& model_coefficients) const {
  if (samples.size() != sample_size_) return false;
  try {
    // Radial least squares from the sample's moments: one start, no taper, no stddev (cheap, thread-safe).
    SuperquadricFitOptions options;
    options.reject_outliers = false;
    options.fit_taper = false;
    options.compute_stddev = false;
    const SuperquadricFitResult fit = fitSuperquadric(gatherPoints(*input_, samples), options);
    model_coefficients = superquadricToCoefficients(fit.model);
  } catch (const std::exception&) {
    return false;  // degenerate sample
  }
  return isModelValid(model_coefficients);
}

template <typename PointT>
void SampleConsensusModelSuperquadric<PointT>::getDistancesToModel(const Eigen::VectorXf& model_coefficients,
                                                                   std::vector<double>& distances) const {
  if (!isModelValid(model_coefficients)) {
    distances.clear();
    return;
  }
  const Superquadric sq = superquadricFromCoefficients(model_coefficients);
  distances.resize(indices_->size());
  for (std::size_t i = 0; i < indices_->size(); ++i) {
    distances[i] = sq.radialDistance(toEigen((*input_)[(*indices_)[i]]));
  }
}

template <typename PointT>
void SampleConsensusModelSuperquadric<PointT>::selectWithinDistance(const Eigen::VectorXf& model_coefficients,
                                                                    const double threshold, pcl::Indices& inliers) {
  inliers.clear();
  error_sqr_dists_.clear();
  if (!isModelValid(model_coefficients)) return;
  const Superquadric sq = superquadricFromCoefficients(model_coefficients);
  for (const auto i : *indices_) {
    const double d = sq.radialDistance(toEigen((*input_)[i]));
    if (d < threshold) {
      inliers.push_back(i);
      error_sqr_dists_.push_back(d * d);
    }
  }
}

template <typename PointT>
std::size_t SampleConsensusModelSuperquadric<PointT>::countWithinDistance(const Eigen::VectorXf& model_coefficients,
                                                                         const double threshold) const {
  if (!isModelValid(model_coefficients)) return 0;
  const Superquadric sq = superquadricFromCoefficients(model_coefficients);
  std::size_t count = 0;
  for (const auto i : *indices_) {
    if (sq.radialDistance(toEigen((*input_)[i])) < threshold) ++count;
  }
  return count;
}

template <typename PointT>
void SampleConsensusModelSuperquadric<PointT>::optimizeModelCoefficients(const pcl::Indices& inliers,
                                                                         const Eigen::VectorXf& model_coefficients,
                                                                         Eigen::VectorXf& optimized_coefficients) const {
  optimized_coefficients = model_coefficients;
  if (!isModelValid(model_coefficients)) return;
  SuperquadricRefinerOptions options;
  if (inliers.size() <= static_cast<std::size_t>(superquadricParameterCount(options))) return;
  try {
    const SuperquadricRefinementResult r =
        SuperquadricRefiner(options).refine(gatherPoints(*input_, inliers), superquadricFromCoefficients(model_coefficients));
    optimized_coefficients = superquadricToCoefficients(r.model);
  } catch (const std::exception&) {
    optimized_coefficients = model_coefficients;  // e.g. non-finite inliers: keep the input, as PCL's models do
  }
}

template <typename PointT>
void SampleConsensusModelSuperquadric<PointT>::projectPoints(const pcl::Indices& inliers,
                                                             const Eigen::VectorXf& model_coefficients,
                                                             PointCloud& projected_points,
                                                             bool copy_data_fields) const {
  if (!isModelValid(model_coefficients)) {
    projected_points.clear();
    return;
  }
  const Superquadric sq = superquadricFromCoefficients(model_coefficients);
  auto project = [&sq](const PointT& in, PointT& out) {
    PointTraits<PointT>::setPosition(out, projectRadially(sq, toEigen(in)));
  };
  if (copy_data_fields) {
    projected_points = *input_;
    for (const auto i : inliers) project((*input_)[i], projected_points[i]);
  } else {
    projected_points.resize(inliers.size());
    projected_points.width = static_cast<std::uint32_t>(inliers.size());
    projected_points.height = 1;
    projected_points.is_dense = input_->is_dense;
    for (std::size_t k = 0; k < inliers.size(); ++k) {
      projected_points[k] = (*input_)[inliers[k]];
      project((*input_)[inliers[k]], projected_points[k]);
    }
  }
}

template <typename PointT>
bool SampleConsensusModelSuperquadric<PointT>::doSamplesVerifyModel(const std::set<pcl::index_t>& indices,
                                                                    const Eigen::VectorXf& model_coefficients,
                                                                    const double threshold) const {
  if (!isModelValid(model_coefficients)) return false;
  const Superquadric sq = superquadricFromCoefficients(model_coefficients);
  for (const auto i : indices) {
    if (sq.radialDistance(toEigen((*input_)[i])) > threshold) return false;
  }
  return true;
}

template <typename PointT>
bool SampleConsensusModelSuperquadric<PointT>::isModelValid(const Eigen::VectorXf& model_coefficients) const {
  if (!Base::isModelValid(model_coefficients)) return false;
  if (!model_coefficients.allFinite() || model_coefficients.tail<4>().norm() < 1e-6f) return false;
  return superquadricFromCoefficients(model_coefficients).isValid();
}

}  // namespace pcl_haptic

#define PCL_INSTANTIATE_SampleConsensusModelSuperquadric(T) \
  template class pcl_haptic::SampleConsensusModelSuperquadric<T>;
