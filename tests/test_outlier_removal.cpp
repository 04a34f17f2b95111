#include "pcl_haptic/filters/outlier_removal.h"

#include <gtest/gtest.h>
#include <pcl/conversions.h>
#include <pcl/point_types.h>

#include <random>

namespace {

// A dense blob of 200 points in a 1 cm cube plus 5 points far away.
pcl::PCLPointCloud2 blobWithFarPoints() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.f, 0.01f);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (int i = 0; i < 200; ++i) cloud.push_back({u(rng), u(rng), u(rng)});
  for (int i = 0; i < 5; ++i) cloud.push_back({1.f + i, -1.f, 2.f});
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  return blob;
}

}  // namespace

TEST(OutlierRemoval, StatisticalRemovesExactlyTheFarPoints) {
  const auto split = pcl_haptic::splitStatisticalOutliers(blobWithFarPoints(), 8, 1.0);
  ASSERT_EQ(split.removed.size(), 5u);
  EXPECT_EQ(split.removed.front(), 200);
  EXPECT_EQ(split.kept.size(), 200u);
}

TEST(OutlierRemoval, RadiusRemovesExactlyTheFarPoints) {
  const auto split = pcl_haptic::splitRadiusOutliers(blobWithFarPoints(), 0.005, 2);
  EXPECT_EQ(split.removed.size(), 5u);
  EXPECT_EQ(split.kept.size(), 200u);
}

TEST(OutlierRemoval, BadParametersThrow) {
  EXPECT_THROW(pcl_haptic::splitStatisticalOutliers(blobWithFarPoints(), 0, 1.0), std::invalid_argument);
  EXPECT_THROW(pcl_haptic::splitRadiusOutliers(blobWithFarPoints(), 0.0, 1), std::invalid_argument);
}

TEST(OutlierRemoval, EmptyCloudGivesEmptySplit) {
  pcl::PointCloud<pcl::PointXYZ> empty;
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(empty, blob);
  const auto split = pcl_haptic::splitStatisticalOutliers(blob, 8, 1.0);
  EXPECT_TRUE(split.kept.empty());
  EXPECT_TRUE(split.removed.empty());
}
