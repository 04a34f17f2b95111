#pragma once

#include "pcl_haptic/common/point_adapter.h"
#include "pcl_haptic/fitting/superquadric_fitter.h"

namespace pcl_haptic {

template <typename PointT>
void SuperquadricFitter<PointT>::compute(SuperquadricFitResult& result) {
  if (!this->input_) throw SuperquadricFitError("SuperquadricFitter: no input cloud");
  if (!this->initCompute()) throw SuperquadricFitError("SuperquadricFitter: invalid input cloud or indices");
  const pcl::Indices& indices = *this->indices_;
  try {
    result = fitSuperquadric(gatherPoints(*this->input_, indices), options_);
  } catch (...) {
    this->deinitCompute();
    throw;
  }
  // Back from positions in the gathered points to indices of the input cloud.
  for (auto& i : result.inliers) i = indices[i];
  for (auto& i : result.outliers) i = indices[i];
  this->deinitCompute();
}

}  // namespace pcl_haptic

#define PCL_INSTANTIATE_SuperquadricFitter(T) template class pcl_haptic::SuperquadricFitter<T>;
