#pragma once

#include "pcl_haptic/common/point_adapter.h"
#include "pcl_haptic/fitting/plane_fit.h"

#include <pcl/common/point_tests.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <cmath>
#include <string>

namespace pcl_haptic {

template <typename PointT>
pcl::Indices PlaneFitter<PointT>::ransacInliers() const {
  auto model = std::make_shared<pcl::SampleConsensusModelPlane<PointT>>(input_, *indices_);
  pcl::RandomSampleConsensus<PointT> ransac(model, ransac_distance_);
  ransac.setMaxIterations(ransac_iterations_);
  ransac.setProbability(ransac_probability_);
  if (!ransac.computeModel())
    throw PlaneFitError("RANSAC found no plane among " + std::to_string(indices_->size()) + " points");
  pcl::Indices inliers;
  ransac.getInliers(inliers);
  return inliers;
}

template <typename PointT>
void PlaneFitter<PointT>::compute(PlaneFitResult& result) {
  if (!initCompute()) throw PlaneFitError("no input cloud set");
  result = PlaneFitResult{};
  result.indices = *indices_;
  const pcl::Indices& indices = result.indices;
  for (const auto index : indices) {
    if (!pcl::isXYZFinite((*input_)[index]))
      throw PlaneFitError("point " + std::to_string(index) + " is not finite (x, y or z is NaN or infinite)");
  }
  // The PCA of all points first: it rejects too few, coincident and collinear points with a clear message,
  // which RANSAC would only report as "no model".
  fitPcaPlane(gatherMatrix(*input_, indices), viewpoint_, result);
  pcl::Indices inliers = indices;
  if (ransac_distance_ > 0) {
    result.robust = true;
    inliers = ransacInliers();
    if (inliers.size() < 3)
      throw PlaneFitError("RANSAC kept only " + std::to_string(inliers.size()) + " inliers within " +
                          std::to_string(ransac_distance_) + " of a plane");
    fitPcaPlane(gatherMatrix(*input_, inliers), viewpoint_, result);
    // RANSAC's plane passes through 3 sampled points; select again around the PCA plane, which is less noisy.
    pcl::Indices reselected;
    for (const auto index : indices) {
      if (std::abs(result.signedDistance(toEigen((*input_)[index]))) <= ransac_distance_)
        reselected.push_back(index);
    }
    if (reselected.size() >= 3 && reselected != inliers) {
      inliers.swap(reselected);
      fitPcaPlane(gatherMatrix(*input_, inliers), viewpoint_, result);
    }
  }
  std::vector<bool> is_inlier(input_->size(), false);
  for (const auto index : inliers) is_inlier[index] = true;
  result.distances.reserve(indices.size());
  for (const auto index : indices) {
    result.distances.push_back(result.signedDistance(toEigen((*input_)[index])));
    if (!is_inlier[index]) result.outliers.push_back(index);
  }
  result.inliers = std::move(inliers);
  deinitCompute();
}

}  // namespace pcl_haptic

#define PCL_INSTANTIATE_PlaneFitter(T) template class pcl_haptic::PlaneFitter<T>;
