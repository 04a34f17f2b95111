#include "pcl_haptic/filters/outlier_removal.h"

#include <pcl/conversions.h>
#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <stdexcept>

namespace pcl_haptic {
namespace {

template <typename Filter>
OutlierSplit runSplit(Filter& filter, const pcl::PCLPointCloud2& cloud) {
  OutlierSplit split;
  // PCL 1.13's fromPCLPointCloud2 takes &points[0] even of an empty cloud: undefined behaviour (UBSan aborts on it).
  if (std::size_t{cloud.width} * cloud.height == 0) return split;
  auto xyz = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::fromPCLPointCloud2(cloud, *xyz);
  filter.setInputCloud(xyz);
  filter.filter(split.kept);
  split.removed = *filter.getRemovedIndices();
  std::sort(split.kept.begin(), split.kept.end());
  std::sort(split.removed.begin(), split.removed.end());
  return split;
}

}  // namespace

OutlierSplit splitStatisticalOutliers(const pcl::PCLPointCloud2& cloud, int k, double stddev_mult) {
  if (k < 1) throw std::invalid_argument("statistical outlier removal needs k >= 1 neighbours");
  if (!(stddev_mult >= 0)) throw std::invalid_argument("statistical outlier removal needs a stddev multiplier >= 0");
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> filter(/*extract_removed_indices=*/true);
  filter.setMeanK(k);
  filter.setStddevMulThresh(stddev_mult);
  return runSplit(filter, cloud);
}

OutlierSplit splitRadiusOutliers(const pcl::PCLPointCloud2& cloud, double radius, int min_neighbors) {
  if (!(radius > 0)) throw std::invalid_argument("radius outlier removal needs a radius > 0");
  if (min_neighbors < 0) throw std::invalid_argument("radius outlier removal needs min neighbours >= 0");
  pcl::RadiusOutlierRemoval<pcl::PointXYZ> filter(/*extract_removed_indices=*/true);
  filter.setRadiusSearch(radius);
  filter.setMinNeighborsInRadius(min_neighbors);
  return runSplit(filter, cloud);
}

}  // namespace pcl_haptic
