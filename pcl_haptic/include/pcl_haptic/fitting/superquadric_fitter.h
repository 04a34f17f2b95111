/*
 * SuperquadricFitter<PointT>: the entry point most users call. PCL style: setInputCloud / setIndices, options,
 * then fit() -- the robust pipeline of fitSuperquadric (superquadric_fit.h) on the selected points.
 *
 *   pcl_haptic::SuperquadricFitter<pcl::PointXYZ> fitter;
 *   fitter.setInputCloud(cloud);
 *   fitter.options().support_plane = Eigen::Vector4d(0, 0, 1, 0);  // the table, normal up
 *   const pcl_haptic::SuperquadricFit fit = fitter.fit();           // fit.model, fit.stddev, fit.inliers, ...
 *
 * fit() throws FitError for clouds that cannot be fitted (fewer than kMinSuperquadricFitPoints points, collinear or
 * coplanar points, non-finite coordinates). Inlier and outlier indices refer to the input cloud.
 */
#pragma once

#include "pcl_haptic/fitting/superquadric_fit.h"

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>

namespace pcl_haptic {

template <typename PointT>
class SuperquadricFitter : public pcl::PCLBase<PointT> {
 public:
  using Ptr = std::shared_ptr<SuperquadricFitter<PointT>>;
  using ConstPtr = std::shared_ptr<const SuperquadricFitter<PointT>>;

  SuperquadricFitter() = default;
  explicit SuperquadricFitter(const SuperquadricFitterOptions& options) : options_(options) {}

  SuperquadricFitterOptions& options() { return options_; }
  const SuperquadricFitterOptions& options() const { return options_; }
  void setOptions(const SuperquadricFitterOptions& options) { options_ = options; }

  /// Fits the input cloud (restricted to the indices, if set).
  SuperquadricFit fit();
  /// Same, PCL style.
  void compute(SuperquadricFit& result) { result = fit(); }

 private:
  SuperquadricFitterOptions options_;
};

}  // namespace pcl_haptic

#define PCL_INSTANTIATE_SuperquadricFitter(T) template class pcl_haptic::SuperquadricFitter<T>;

#ifdef PCL_NO_PRECOMPILE
#include "pcl_haptic/fitting/impl/superquadric_fitter.hpp"
#endif
