#include "pcl_haptic/fitting/plane_fit.h"
#include "pcl_haptic/fitting/plane_fit_clouds.h"
#include "pcl_haptic/geometry/contour_sampler.h"

#include <gtest/gtest.h>
#include <pcl/common/io.h>
#include <pcl/common/transforms.h>
#include <pcl/conversions.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cmath>
#include <cstring>
#include <random>

namespace {

using pcl_haptic::PlaneFitter;
using pcl_haptic::PlaneFitError;
using pcl_haptic::PlaneFitResult;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Eigen::Isometry3d randomPose(std::mt19937& rng) { return pcl_haptic::randomContourPose(rng()); }

// n points uniform in a 0.2 x 0.1 rectangle of the plane z = 0 of `pose`, with Gaussian noise along its normal.
Cloud::Ptr planeCloud(const Eigen::Isometry3d& pose, int n, double noise, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.1, 0.1), v(-0.05, 0.05);
  std::normal_distribution<double> w(0.0, noise > 0 ? noise : 1.0);
  auto cloud = pcl::make_shared<Cloud>();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = pose * Eigen::Vector3d(u(rng), v(rng), noise > 0 ? w(rng) : 0.0);
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  return cloud;
}

PlaneFitResult fit(const Cloud::Ptr& cloud, double ransac = 0.0,
                   const Eigen::Vector3d& viewpoint = Eigen::Vector3d::Zero()) {
  PlaneFitter<pcl::PointXYZ> f;
  f.setInputCloud(cloud);
  f.setRansacDistanceThreshold(ransac);
  f.setViewPoint(viewpoint);
  PlaneFitResult r;
  f.compute(r);
  return r;
}

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.dot(b)))) * 180.0 / M_PI;
}

}  // namespace

TEST(PlaneFit, NoiseFreePlaneIsRecoveredExactly) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Isometry3d pose = randomPose(rng);
    const auto cloud = planeCloud(pose, 200, 0.0, rng());
    const PlaneFitResult r = fit(cloud);
    const Eigen::Vector3d truth = pose.linear().col(2);
    EXPECT_LT(angleDeg(r.normal, truth), 1e-4);
    EXPECT_NEAR(std::abs(r.d), std::abs(truth.dot(pose.translation())), 1e-6);
    EXPECT_LT(r.sigma, 1e-6);
    EXPECT_LT(r.eigenvalues[0], 1e-12);
    EXPECT_NEAR(r.flatness, 1.0, 1e-9);
    EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12);
    EXPECT_GT(r.min_distance, -1e-6);
    EXPECT_LT(r.max_distance, 1e-6);
    ASSERT_EQ(r.distances.size(), cloud->size());
    for (const double d : r.distances) EXPECT_LT(std::abs(d), 1e-6);
    EXPECT_EQ(r.inliers.size(), cloud->size());
    EXPECT_TRUE(r.outliers.empty());
    EXPECT_FALSE(r.robust);
    // Frame: right-handed, orthonormal, u the major axis (the rectangle's 0.2 m side).
    EXPECT_NEAR(r.u_axis.cross(r.v_axis).dot(r.normal), 1.0, 1e-9);
    EXPECT_LT(angleDeg(r.u_axis, pose.linear().col(0)), 5.0);
    const pcl::ModelCoefficients mc = r.modelCoefficients();
    ASSERT_EQ(mc.values.size(), 4u);
    EXPECT_FLOAT_EQ(mc.values[3], static_cast<float>(r.d));
  }
}

TEST(PlaneFit, SigmaIsTheStandardDeviationOfTheDistances) {
  // Points alternately h above and below z = 0.5: sigma = h, min/max = -h/+h, smallest eigenvalue h^2.
  auto cloud = pcl::make_shared<Cloud>();
  const double h = 0.004;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) cloud->push_back(pcl::PointXYZ(0.01 * i, 0.01 * j, 0.5 + (((i + j) % 2) ? h : -h)));
  const PlaneFitResult r = fit(cloud);
  EXPECT_NEAR(r.sigma, h, 1e-7);
  EXPECT_NEAR(r.min_distance, -h, 1e-7);
  EXPECT_NEAR(r.max_distance, h, 1e-7);
  EXPECT_NEAR(r.eigenvalues[0], h * h, 1e-9);
  EXPECT_NEAR(r.centroid.z(), 0.5, 1e-7);
  // flatness = 1 - lambda0 / lambda1, lambda1 = variance of 0, 0.01, ..., 0.09 = 0.01^2 * 99 / 12.
  EXPECT_NEAR(r.flatness, 1.0 - h * h / (1e-4 * 99 / 12), 1e-6);
}

TEST(PlaneFit, NormalPointsTowardsTheViewpoint) {
  auto cloud = planeCloud(pcl_haptic::contourPose({0, 0, 1}, {0, 0, 1}, 0), 50, 0.0, 1);
  EXPECT_LT(angleDeg(fit(cloud).normal, {0, 0, 1}), 1e-6);
  EXPECT_LT(fit(cloud).normal.z(), 0);  // the origin (camera) is below z = 1
  EXPECT_GT(fit(cloud).d, 0);           // so the origin has a positive signed distance
  EXPECT_GT(fit(cloud, 0.0, {0, 0, 5}).normal.z(), 0);
  // Viewpoint in the plane: documented fallback, largest component positive.
  auto through_origin = planeCloud(pcl_haptic::contourPose({0, 0, 0}, {0.2, -0.3, -1}, 0.3), 50, 0.0, 2);
  const Eigen::Vector3d n = fit(through_origin).normal;
  EXPECT_GT(n.z(), 0);
}

TEST(PlaneFit, InvariantUnderRandomRigidTransformsAndScale) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 20; ++trial) {
    const auto cloud = planeCloud(randomPose(rng), 150, 0.005, rng());
    const Eigen::Vector3d viewpoint(0.1, -0.2, 0.05);
    const PlaneFitResult a = fit(cloud, 0.0, viewpoint);
    const Eigen::Isometry3d t = randomPose(rng);
    auto moved = pcl::make_shared<Cloud>();
    pcl::transformPointCloud(*cloud, *moved, t.matrix().cast<float>());
    const PlaneFitResult b = fit(moved, 0.0, t * viewpoint);
    EXPECT_LT((t.linear() * a.normal - b.normal).norm(), 1e-4) << "trial " << trial;
    EXPECT_LT((t * a.centroid - b.centroid).norm(), 1e-5);
    EXPECT_NEAR(a.sigma, b.sigma, 1e-6);
    EXPECT_NEAR(a.flatness, b.flatness, 1e-5);
    EXPECT_LT((a.eigenvalues - b.eigenvalues).norm(), 1e-8);
    // Scale: sigma scales, the normal and flatness do not.
    auto scaled = pcl::make_shared<Cloud>();
    pcl::transformPointCloud(*cloud, *scaled, Eigen::Affine3f(Eigen::Scaling(1000.f)));
    const PlaneFitResult s = fit(scaled, 0.0, 1000 * viewpoint);
    EXPECT_LT((s.normal - a.normal).norm(), 1e-5);
    EXPECT_NEAR(s.sigma, 1000 * a.sigma, 1e-3);
    EXPECT_NEAR(s.flatness, a.flatness, 1e-6);
  }
}

TEST(PlaneFit, AgreesWithPclSacSegmentationWithOptimisedCoefficients) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const auto cloud = planeCloud(randomPose(rng), 300, 0.004, rng());
    // With a threshold that keeps every point, PCL's optimised plane is the PCA of all points: ours must match.
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setOptimizeCoefficients(true);
    seg.setDistanceThreshold(1.0);
    seg.setInputCloud(cloud);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    seg.segment(inliers, coefficients);
    ASSERT_EQ(inliers.indices.size(), cloud->size());
    const Eigen::Vector3d pcl_normal(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
    const PlaneFitResult ours = fit(cloud);
    const double sign = pcl_normal.dot(ours.normal) < 0 ? -1.0 : 1.0;
    EXPECT_LT((sign * pcl_normal - ours.normal).norm(), 1e-4) << "trial " << trial;
    EXPECT_NEAR(sign * coefficients.values[3], ours.d, 1e-5);
  }
}

TEST(PlaneFit, RobustModeAgreesWithPclSacSegmentationUnderOutliers) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 5; ++trial) {
    pcl_haptic::ContourSampleOptions o;
    o.shape = pcl_haptic::ContourShape::triangle;
    o.points = 300;
    o.plane_noise = 0.005;
    o.in_plane_noise = 0.003;
    o.outlier_fraction = 0.2;
    o.pose = randomPose(rng);
    o.seed = rng();
    const auto sample = pcl_haptic::sampleContour(o);
    auto cloud = pcl::make_shared<Cloud>();
    pcl::copyPointCloud(sample.cloud, *cloud);
    const double threshold = 0.015;
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setOptimizeCoefficients(true);
    seg.setDistanceThreshold(threshold);
    seg.setInputCloud(cloud);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    seg.segment(inliers, coefficients);
    const Eigen::Vector3d pcl_normal(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
    const PlaneFitResult robust = fit(cloud, threshold);
    const PlaneFitResult plain = fit(cloud);
    EXPECT_TRUE(robust.robust);
    // Both refit by PCA on their inliers, but select them slightly differently (PCL: RANSAC inliers, refit,
    // reselect; ours: refit, reselect, refit): the planes agree within the noise, ours at least as close to the truth.
    EXPECT_LT(angleDeg(robust.normal, pcl_normal), 1.0) << "trial " << trial;
    EXPECT_LT(angleDeg(robust.normal, sample.truth.normal), angleDeg(pcl_normal, sample.truth.normal) + 0.3);
    EXPECT_LT(angleDeg(robust.normal, sample.truth.normal), 1.5);
    EXPECT_NEAR(static_cast<double>(robust.inliers.size()), static_cast<double>(inliers.indices.size()),
                0.03 * cloud->size());
    EXPECT_EQ(robust.inliers.size() + robust.outliers.size(), cloud->size());
    // The plain PCA is pulled by the outliers: its sigma is far larger than the noise, the robust one is not.
    EXPECT_GT(plain.sigma, 3 * o.plane_noise);
    EXPECT_LT(robust.sigma, 1.3 * o.plane_noise);
    // Most rejected points are true outliers (label 1).
    int true_outliers = 0;
    for (const auto i : robust.outliers) true_outliers += sample.cloud[i].label == 1;
    EXPECT_GT(true_outliers, 0.9 * robust.outliers.size());
  }
}

TEST(PlaneFit, IndicesRestrictTheFit) {
  // Two planes; the indices pick the second.
  auto a = planeCloud(pcl_haptic::contourPose({0, 0, 1}, {0, 0, 1}, 0), 50, 0.0, 1);
  auto b = planeCloud(pcl_haptic::contourPose({0, 0, 2}, {1, 0, 1}, 0), 50, 0.0, 2);
  *a += *b;
  PlaneFitter<pcl::PointXYZ> f;
  f.setInputCloud(a);
  auto indices = pcl::make_shared<pcl::Indices>();
  for (int i = 50; i < 100; ++i) indices->push_back(i);
  f.setIndices(indices);
  PlaneFitResult r;
  f.compute(r);
  EXPECT_LT(angleDeg(r.normal, Eigen::Vector3d(1, 0, 1).normalized()), 1e-4);
  EXPECT_EQ(r.distances.size(), 50u);
  EXPECT_EQ(r.indices.front(), 50);
}

TEST(PlaneFit, OtherPointTypes) {
  pcl::PointCloud<pcl::PointNormal>::Ptr cloud(new pcl::PointCloud<pcl::PointNormal>);
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud_i(new pcl::PointCloud<pcl::PointXYZI>);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      pcl::PointNormal p;
      p.x = i * 0.01f;
      p.y = j * 0.01f;
      p.z = 0.3f;
      cloud->push_back(p);
      pcl::PointXYZI q;
      q.x = p.x;
      q.y = 0.2f;
      q.z = p.y;
      cloud_i->push_back(q);
    }
  PlaneFitter<pcl::PointNormal> f;
  f.setInputCloud(cloud);
  PlaneFitResult r;
  f.compute(r);
  EXPECT_NEAR(r.normal.z(), -1.0, 1e-9);
  PlaneFitter<pcl::PointXYZI> fi;
  fi.setInputCloud(cloud_i);
  fi.compute(r);
  EXPECT_NEAR(r.normal.y(), -1.0, 1e-9);
}

TEST(PlaneFit, BadInputsGiveClearErrors) {
  auto expectError = [](const Cloud::Ptr& cloud, const std::string& fragment, double ransac = 0.0) {
    try {
      fit(cloud, ransac);
      ADD_FAILURE() << "no error for '" << fragment << "'";
    } catch (const PlaneFitError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  auto cloud = pcl::make_shared<Cloud>();
  expectError(cloud, "at least 3 points, got 0");
  cloud->push_back(pcl::PointXYZ(0, 0, 1));
  cloud->push_back(pcl::PointXYZ(1, 0, 1));
  expectError(cloud, "at least 3 points, got 2");
  for (int i = 2; i < 20; ++i) cloud->push_back(pcl::PointXYZ(i, 2 * i, 1));  // not collinear with the first two
  cloud->points.erase(cloud->points.begin(), cloud->points.begin() + 2);
  cloud->width = cloud->size();
  expectError(cloud, "collinear");
  expectError(cloud, "collinear", 0.01);  // also in robust mode, before RANSAC
  auto same = pcl::make_shared<Cloud>();
  for (int i = 0; i < 5; ++i) same->push_back(pcl::PointXYZ(0.1f, 0.2f, 0.3f));
  expectError(same, "coincide");
  auto nan = planeCloud(Eigen::Isometry3d::Identity(), 10, 0.0, 1);
  (*nan)[4].y = std::numeric_limits<float>::quiet_NaN();
  expectError(nan, "point 4 is not finite");
  PlaneFitter<pcl::PointXYZ> no_input;
  PlaneFitResult r;
  EXPECT_THROW(no_input.compute(r), PlaneFitError);
}

TEST(PlaneFitClouds, ColoursAreRedBelowGreenAboveBrighterFarther) {
  auto cloud = pcl::make_shared<Cloud>();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) cloud->push_back(pcl::PointXYZ(0.01f * i, 0.01f * j, 1.0f));
  (*cloud)[5].z = 1.002f;   // away from the origin: below the plane (the normal points to the origin)
  (*cloud)[10].z = 0.999f;  // towards the origin: above
  const PlaneFitResult plane = fit(cloud);
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(*cloud, blob);
  const pcl::PCLPointCloud2 coloured = pcl_haptic::colorByPlaneDistance(blob, plane);
  pcl::PointCloud<pcl::PointXYZRGB> rgb;
  pcl::fromPCLPointCloud2(coloured, rgb);
  ASSERT_EQ(rgb.size(), cloud->size());
  EXPECT_GT(rgb[5].r, 200);
  EXPECT_EQ(rgb[5].g, 0);
  EXPECT_GT(rgb[10].g, rgb[0].g);
  EXPECT_EQ(rgb[10].r, 0);
  EXPECT_EQ(rgb[5].z, (*cloud)[5].z);
  EXPECT_EQ(pcl_haptic::planeDistanceColor(-1.0, 1.0), 255u << 16);
  EXPECT_EQ(pcl_haptic::planeDistanceColor(0.0, 1.0), 64u << 8);
  // An existing rgb field is overwritten, not duplicated.
  const pcl::PCLPointCloud2 twice = pcl_haptic::colorByPlaneDistance(coloured, plane);
  EXPECT_EQ(twice.fields.size(), coloured.fields.size());
  EXPECT_EQ(twice.data, coloured.data);
}

TEST(PlaneFitClouds, ProjectionLiesInThePlaneWithUV) {
  const auto cloud = planeCloud(pcl_haptic::randomContourPose(4), 100, 0.01, 4);
  const PlaneFitResult plane = fit(cloud);
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(*cloud, blob);
  const pcl::PCLPointCloud2 projected = pcl_haptic::projectOntoPlane(blob, plane);
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::PointCloud<pcl::PointUV> uv;
  pcl::fromPCLPointCloud2(projected, xyz);
  pcl::fromPCLPointCloud2(projected, uv);
  ASSERT_EQ(xyz.size(), cloud->size());
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    const Eigen::Vector3d p = xyz[i].getVector3fMap().cast<double>();
    EXPECT_LT(std::abs(plane.signedDistance(p)), 1e-6);
    EXPECT_LT((plane.fromPlane(Eigen::Vector2d(uv[i].u, uv[i].v)) - p).norm(), 1e-6);
  }
  EXPECT_THROW(pcl_haptic::projectOntoPlane(projected, plane), std::invalid_argument);  // already has u, v
}
