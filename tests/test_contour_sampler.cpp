#include "pcl_haptic/geometry/contour_sampler.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace pcl_haptic;

namespace {

// Distance of a shape-frame point to the noise-free contour.
double contourDistance(ContourShape shape, double size, const Eigen::Vector2d& p) {
  const double h = size / 2;
  auto seg = [](const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    return (p - a - t * (b - a)).norm();
  };
  if (shape == ContourShape::circle) return std::abs(p.norm() - h);
  if (shape == ContourShape::triangle)
    return std::min({seg(p, {-h, -h}, {h, -h}), seg(p, {h, -h}, {0, h}), seg(p, {0, h}, {-h, -h})});
  double best = 1e9;
  for (int k = 0; k <= 3; ++k) {
    const double c = -h + size * k / 3;
    best = std::min({best, seg(p, {-h, c}, {h, c}), seg(p, {c, -h}, {c, h})});
  }
  return best;
}

}  // namespace

TEST(ContourSampler, NoiseFreePointsLieOnTheShapeInItsPose) {
  for (const auto shape : {ContourShape::circle, ContourShape::triangle, ContourShape::grid}) {
    ContourSampleOptions o;
    o.shape = shape;
    o.points = 500;
    o.pose = randomContourPose(5);
    const ContourSample s = sampleContour(o);
    ASSERT_EQ(s.cloud.size(), 500u);
    for (const auto& p : s.cloud) {
      EXPECT_EQ(p.label, 0u);
      const Eigen::Vector3d q = o.pose.inverse() * p.getVector3fMap().cast<double>();
      EXPECT_NEAR(q.z(), 0.0, 1e-6);
      EXPECT_LT(contourDistance(shape, o.size, q.head<2>()), 1e-6);
      EXPECT_NEAR(s.truth.normal.dot(p.getVector3fMap().cast<double>()) + s.truth.d, 0.0, 1e-6);
    }
  }
}

TEST(ContourSampler, TruthDescribesThePaperShapes) {
  ContourSampleOptions o;
  o.shape = ContourShape::triangle;
  const ContourTruth t = sampleContour(o).truth;
  ASSERT_EQ(t.vertices.size(), 3u);
  EXPECT_NEAR(t.side_lengths[0], 0.160, 1e-12);
  EXPECT_NEAR(t.side_lengths[1], std::hypot(0.08, 0.16), 1e-12);
  EXPECT_NEAR(t.interior_angles_deg[0] + t.interior_angles_deg[1] + t.interior_angles_deg[2], 180.0, 1e-9);
  EXPECT_NEAR(t.interior_angles_deg[0], std::atan(2.0) * 180 / M_PI, 1e-9);
  o.shape = ContourShape::grid;
  o.rows = 2;
  o.cols = 4;
  const ContourTruth g = sampleContour(o).truth;
  EXPECT_NEAR(g.row_pitch, 0.08, 1e-12);
  EXPECT_NEAR(g.col_pitch, 0.04, 1e-12);
  o.shape = ContourShape::circle;
  EXPECT_NEAR(sampleContour(o).truth.radius, 0.08, 1e-12);
}

TEST(ContourSampler, NoiseOutliersAndSeed) {
  ContourSampleOptions o;
  o.shape = ContourShape::circle;
  o.points = 2000;
  o.plane_noise = 0.005;
  o.in_plane_noise = 0.002;
  o.outlier_fraction = 0.1;
  o.seed = 7;
  const ContourSample a = sampleContour(o);
  int outliers = 0;
  double sum_z2 = 0, sum_r2 = 0;
  int n = 0;
  for (const auto& p : a.cloud) {
    if (p.label == 1) {
      ++outliers;
      continue;
    }
    sum_z2 += p.z * p.z;
    const double r = std::hypot(p.x, p.y) - 0.08;
    sum_r2 += r * r;
    ++n;
  }
  EXPECT_EQ(outliers, 200);
  EXPECT_NEAR(std::sqrt(sum_z2 / n), 0.005, 0.0005);
  EXPECT_NEAR(std::sqrt(sum_r2 / n), 0.002, 0.0003);
  const ContourSample b = sampleContour(o);
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  for (std::size_t i = 0; i < a.cloud.size(); ++i) EXPECT_EQ(a.cloud[i].x, b.cloud[i].x);
  o.seed = 8;
  EXPECT_NE(sampleContour(o).cloud[0].x, a.cloud[0].x);
}

TEST(ContourSampler, PosesAndBadOptions) {
  const Eigen::Isometry3d pose = contourPose({1, 2, 3}, {0, 0, -2}, 0.5);
  EXPECT_NEAR((pose.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((pose.linear() * pose.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_THROW(contourPose({0, 0, 0}, {0, 0, 0}, 0), std::invalid_argument);
  const Eigen::Isometry3d r = randomContourPose(3);
  EXPECT_NEAR(r.linear().determinant(), 1.0, 1e-12);
  EXPECT_GE(r.translation().z(), 0.3);
  ContourSampleOptions o;
  o.points = 0;
  EXPECT_THROW(sampleContour(o), std::invalid_argument);
  o = {};
  o.size = -1;
  EXPECT_THROW(sampleContour(o), std::invalid_argument);
  o = {};
  o.outlier_fraction = 1.5;
  EXPECT_THROW(sampleContour(o), std::invalid_argument);
  o = {};
  o.plane_noise = -0.1;
  EXPECT_THROW(sampleContour(o), std::invalid_argument);
  o = {};
  o.shape = ContourShape::grid;
  o.rows = 0;
  EXPECT_THROW(sampleContour(o), std::invalid_argument);
  EXPECT_THROW(parseContourShape("hexagon"), std::invalid_argument);
  EXPECT_EQ(parseContourShape("grid"), ContourShape::grid);
}
