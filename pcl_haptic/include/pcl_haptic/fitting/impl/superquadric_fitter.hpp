#pragma once

#include "pcl_haptic/fitting/superquadric_fitter.h"

namespace pcl_haptic {

template <typename PointT>
SuperquadricFit SuperquadricFitter<PointT>::fit() {
  if (!this->input_) throw FitError("SuperquadricFitter: no input cloud");
  if (!this->initCompute()) throw FitError("SuperquadricFitter: invalid input cloud or indices");
  const pcl::Indices& indices = *this->indices_;
  std::vector<Eigen::Vector3d> points;
  points.reserve(indices.size());
  for (const auto i : indices) {
    const PointT& p = (*this->input_)[i];
    points.emplace_back(p.x, p.y, p.z);
  }
  SuperquadricFit result;
  try {
    result = fitSuperquadric(points, options_);
  } catch (...) {
    this->deinitCompute();
    throw;
  }
  // Back from positions in `points` to indices of the input cloud.
  for (auto& i : result.inliers) i = indices[i];
  for (auto& i : result.outliers) i = indices[i];
  this->deinitCompute();
  return result;
}

}  // namespace pcl_haptic
