/*
 * Outlier removal on clouds of any layout: PCL's StatisticalOutlierRemoval and RadiusOutlierRemoval decide on the
 * x, y, z coordinates; the result is a split of the input's indices, so callers keep every field of the points
 * (finger id, time, normals, ...) with pcl::copyPointCloud.
 */
#pragma once

#include <pcl/PCLPointCloud2.h>
#include <pcl/types.h>

namespace pcl_haptic {

struct OutlierSplit {
  pcl::Indices kept;     ///< indices of the points that pass, in input order
  pcl::Indices removed;  ///< indices of the points that were dropped, in input order
};

/// Statistical filter: a point is removed when its mean distance to its `k` nearest neighbours exceeds
/// mean + `stddev_mult` * stddev of that quantity over the cloud. Non-finite points are always removed.
/// Throws std::invalid_argument for k < 1 or a negative multiplier.
OutlierSplit splitStatisticalOutliers(const pcl::PCLPointCloud2& cloud, int k, double stddev_mult);

/// Radius filter: a point is removed when fewer than `min_neighbors` other points lie within `radius`
/// (cloud units). Non-finite points are always removed. Throws std::invalid_argument for radius <= 0.
OutlierSplit splitRadiusOutliers(const pcl::PCLPointCloud2& cloud, double radius, int min_neighbors);

}  // namespace pcl_haptic
