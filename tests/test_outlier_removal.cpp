// PCL's own StatisticalOutlierRemoval / RadiusOutlierRemoval on pcl::PCLPointCloud2 (every field kept), which a user
// of the library reaches for first. These tests pin the PCL 1.13 behaviour a caller must know (pcd_remove_outliers
// runs the templated PointXYZ filters instead, compiled in for start-up time, and copies the fields itself): the
// neighbour counts of the PCLPointCloud2 filters include the query point, their removed indices are ascending cloud
// indices, and a statistical multiplier of 0 must be passed as the smallest positive double.
#include <gtest/gtest.h>
#include <pcl/conversions.h>
#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <limits>
#include <random>

namespace {

// A dense blob of 200 points in a 1 cm cube plus 5 points far away, shuffled, with an extra label field.
pcl::PCLPointCloud2 blobWithFarPoints(pcl::PointCloud<pcl::PointXYZ>* xyz = nullptr) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.f, 0.01f);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  for (int i = 0; i < 200; ++i) {
    pcl::PointXYZL p;
    p.x = u(rng), p.y = u(rng), p.z = u(rng), p.label = 0;
    cloud.push_back(p);
  }
  for (int i = 0; i < 5; ++i) {
    pcl::PointXYZL p;
    p.x = 1.f + i, p.y = -1.f, p.z = 2.f, p.label = 1;
    cloud.push_back(p);
  }
  std::shuffle(cloud.begin(), cloud.end(), rng);
  if (xyz) pcl::copyPointCloud(cloud, *xyz);
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  return blob;
}

pcl::Indices removedBy(pcl::FilterIndices<pcl::PCLPointCloud2>& filter, const pcl::PCLPointCloud2& blob,
                       pcl::PCLPointCloud2* kept = nullptr) {
  filter.setInputCloud(pcl::make_shared<pcl::PCLPointCloud2>(blob));
  pcl::PCLPointCloud2 out;
  filter.filter(out);
  if (kept) *kept = out;
  return *filter.getRemovedIndices();
}

template <typename Filter>
pcl::Indices removedByXYZ(Filter& filter, const pcl::PointCloud<pcl::PointXYZ>& xyz) {
  filter.setInputCloud(pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>(xyz));
  pcl::Indices kept;
  filter.filter(kept);
  pcl::Indices removed = *filter.getRemovedIndices();
  std::sort(removed.begin(), removed.end());
  return removed;
}

pcl::Indices farPoints(const pcl::PCLPointCloud2& blob) {
  pcl::PointCloud<pcl::PointXYZL> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  pcl::Indices far;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud[i].label == 1) far.push_back(static_cast<pcl::index_t>(i));
  return far;
}

}  // namespace

TEST(OutlierRemoval, StatisticalRemovesExactlyTheFarPointsAsAscendingCloudIndices) {
  const pcl::PCLPointCloud2 blob = blobWithFarPoints();
  pcl::StatisticalOutlierRemoval<pcl::PCLPointCloud2> filter(true);
  filter.setMeanK(8 + 1);
  filter.setStddevMulThresh(1.0);
  pcl::PCLPointCloud2 kept;
  EXPECT_EQ(removedBy(filter, blob, &kept), farPoints(blob));
  EXPECT_EQ(kept.width * kept.height, 200u);
  EXPECT_EQ(kept.fields.size(), blob.fields.size());  // the label field is kept
}

TEST(OutlierRemoval, RadiusRemovesExactlyTheFarPointsAsAscendingCloudIndices) {
  const pcl::PCLPointCloud2 blob = blobWithFarPoints();
  pcl::RadiusOutlierRemoval<pcl::PCLPointCloud2> filter(true);
  filter.setRadiusSearch(0.005);
  filter.setMinNeighborsInRadius(2 + 1);
  EXPECT_EQ(removedBy(filter, blob), farPoints(blob));
}

// The tool's -k and -n mean "neighbours other than the point", as in PCL's PointXYZ filters.
TEST(OutlierRemoval, Cloud2NeighbourCountsIncludeTheQueryPoint) {
  pcl::PointCloud<pcl::PointXYZ> xyz;
  const pcl::PCLPointCloud2 blob = blobWithFarPoints(&xyz);
  for (const int k : {1, 3, 8}) {
    for (const double s : {0.5, 1.0, 2.0}) {
      pcl::StatisticalOutlierRemoval<pcl::PCLPointCloud2> cloud2(true);
      cloud2.setMeanK(k + 1);
      cloud2.setStddevMulThresh(s);
      pcl::StatisticalOutlierRemoval<pcl::PointXYZ> points(true);
      points.setMeanK(k);
      points.setStddevMulThresh(s);
      EXPECT_EQ(removedBy(cloud2, blob), removedByXYZ(points, xyz)) << "k " << k << ", s " << s;
    }
  }
  for (const int n : {0, 2, 5}) {
    pcl::RadiusOutlierRemoval<pcl::PCLPointCloud2> cloud2(true);
    cloud2.setRadiusSearch(0.002);
    cloud2.setMinNeighborsInRadius(n + 1);
    pcl::RadiusOutlierRemoval<pcl::PointXYZ> points(true);
    points.setRadiusSearch(0.002);
    points.setMinNeighborsInRadius(n);
    EXPECT_EQ(removedBy(cloud2, blob), removedByXYZ(points, xyz)) << "n " << n;
  }
}

// -s 0: PCL's PCLPointCloud2 filter treats 0 as "not set"; the smallest positive multiplier is the threshold "mean".
TEST(OutlierRemoval, ZeroMultiplierIsTheSmallestPositiveOne) {
  pcl::PointCloud<pcl::PointXYZ> with_far;
  blobWithFarPoints(&with_far);
  pcl::PointCloud<pcl::PointXYZ> xyz;  // the dense blob alone: "above the mean" is about half of it
  for (const auto& p : with_far)
    if (p.x < 0.5f) xyz.push_back(p);
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(xyz, blob);
  pcl::StatisticalOutlierRemoval<pcl::PCLPointCloud2> cloud2(true);
  cloud2.setMeanK(4 + 1);
  cloud2.setStddevMulThresh(std::numeric_limits<double>::denorm_min());
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> points(true);
  points.setMeanK(4);
  points.setStddevMulThresh(0.0);
  const pcl::Indices removed = removedBy(cloud2, blob);
  EXPECT_GT(removed.size(), 50u);
  EXPECT_LT(removed.size(), 150u);
  EXPECT_EQ(removed, removedByXYZ(points, xyz));
}
