// Surface sampling: every sample lies on the surface (signed powers right, tapering included), the density is
// uniform in area for round and box-like shapes alike (where (eta, omega)-uniform sampling is not), normals point
// outwards, and support points are the true extremes.
#include "pcl_haptic/geometry/superquadric_sampling.h"
#include "pcl_haptic/geometry/synthetic_cloud.h"

#include <gtest/gtest.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <cmath>
#include <random>

#include "superquadric_test_support.h"

using namespace pcl_haptic;

namespace {

using pcl_haptic::testing::shape;

/// Mean nearest-neighbour distance of the points, divided by its expectation 0.5 sqrt(area / n) for points
/// uniform in area (Poisson process): ~1 for uniform samples, well below 1 when points cluster.
double nearestNeighbourRatio(const std::vector<Eigen::Vector3d>& points, double area) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  pcl::Indices index(2);
  std::vector<float> sq_dist(2);
  double sum = 0;
  for (const auto& p : cloud->points) {
    tree.nearestKSearch(p, 2, index, sq_dist);
    sum += std::sqrt(sq_dist[1]);
  }
  return (sum / points.size()) / (0.5 * std::sqrt(area / points.size()));
}

/// The naive sampler that the area-uniform one replaces: uniform in (eta, omega).
std::vector<Eigen::Vector3d> sampleParameterUniform(const Superquadric& sq, std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<double> eta(-M_PI / 2, M_PI / 2), omega(-M_PI, M_PI);
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = eta(rng);
    out.push_back(sq.surfacePoint(e, omega(rng)));
  }
  return out;
}

}  // namespace

TEST(SuperquadricSampling, EverySampleLiesOnTheSurface) {
  std::mt19937 rng(3);
  // The extremes of the exponent range are where signed powers and overflow go wrong.
  const double extremes[] = {0.1, 0.1001, 0.5, 1.0, 1.9, 2.0};
  std::uniform_real_distribution<double> pick(0, 6), t(-0.8, 0.8), c(-5, 5);
  for (int trial = 0; trial < 120; ++trial) {
    Superquadric sq = randomSuperquadric(rng, false, false);
    if (trial % 3 != 0) sq.epsilon = {extremes[int(pick(rng))], extremes[int(pick(rng))]};
    if (trial % 2 == 1) sq.taper = {t(rng), t(rng)};
    sq.center = {c(rng), c(rng), c(rng)};
    for (const Eigen::Vector3d& p : sampleSurface(sq, 300, rng)) {
      ASSERT_NEAR(sq.insideOutside(p), 1.0, 1e-6)
          << "trial " << trial << " eps " << sq.epsilon.transpose() << " taper " << sq.taper.transpose();
    }
  }
}

TEST(SuperquadricSampling, SphereBandsOfEqualHeightGetEqualCounts) {
  // Archimedes: on a sphere, bands of equal height have equal area. Chi-square over 10 bands, 9 dof.
  std::mt19937 rng(11);
  const Superquadric sphere = shape({1, 1, 1}, {1, 1});
  const int n = 20000, bands = 10;
  std::vector<int> count(bands, 0);
  for (const auto& p : sampleSurface(sphere, n, rng)) ++count[std::min(bands - 1, int((p.z() + 1) / 2 * bands))];
  double chi2 = 0;
  for (int c : count) chi2 += std::pow(c - double(n) / bands, 2) / (double(n) / bands);
  EXPECT_LT(chi2, 27.9) << "p < 0.001 for a uniform density";
  // (eta, omega)-uniform sampling piles points onto the poles: the same statistic must catch it.
  std::vector<int> naive(bands, 0);
  for (const auto& p : sampleParameterUniform(sphere, n, rng)) ++naive[std::min(bands - 1, int((p.z() + 1) / 2 * bands))];
  double naive_chi2 = 0;
  for (int c : naive) naive_chi2 += std::pow(c - double(n) / bands, 2) / (double(n) / bands);
  EXPECT_GT(naive_chi2, 100.0);
}

TEST(SuperquadricSampling, BoxFacesHaveEqualDensity) {
  // Away from the rounded edges a box's faces are flat: inside |q_j / a_j|, |q_k / a_k| < 0.75 the face of the
  // eps = 0.1 box deviates from its projected rectangle by < 0.1 % in area. The density there must be the same on
  // the small and the large faces.
  std::mt19937 rng(5);
  const Eigen::Vector3d a(0.5, 1.5, 2.5);
  const Superquadric box = shape(a, {0.1, 0.1});
  const int n = 60000;
  Eigen::Vector3d count = Eigen::Vector3d::Zero();
  for (const auto& p : sampleSurface(box, n, rng)) {
    const Eigen::Vector3d u = p.cwiseQuotient(a).cwiseAbs();
    for (int i = 0; i < 3; ++i)
      if (u[(i + 1) % 3] < 0.75 && u[(i + 2) % 3] < 0.75 && u[i] > 0.9) count[i] += 1;
  }
  const Eigen::Vector3d area = 2 * 4 * 0.75 * 0.75 * Eigen::Vector3d(a[1] * a[2], a[0] * a[2], a[0] * a[1]);
  const Eigen::Vector3d density = count.cwiseQuotient(area);
  EXPECT_GT(count.minCoeff(), 3000);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(density[i] / density.mean(), 1.0, 0.05) << "axis " << i;
}

TEST(SuperquadricSampling, NearestNeighbourSpacingIsThatOfUniformPoints) {
  std::mt19937 rng(9);
  const int n = 5000;
  const Superquadric sphere = shape({1, 1, 1}, {1, 1});
  EXPECT_NEAR(nearestNeighbourRatio(sampleSurface(sphere, n, rng), 4 * M_PI), 1.0, 0.05);
  const Eigen::Vector3d a(0.6, 1.0, 2.0);
  const Superquadric box = shape(a, {0.1, 0.1});
  const double box_area = 8 * (a[0] * a[1] + a[1] * a[2] + a[0] * a[2]);
  EXPECT_NEAR(nearestNeighbourRatio(sampleSurface(box, n, rng), box_area), 1.0, 0.05);
  // The statistic does tell: (eta, omega)-uniform points on the box crowd its edges.
  EXPECT_LT(nearestNeighbourRatio(sampleParameterUniform(box, n, rng), box_area), 0.6);
}

TEST(SuperquadricSampling, DeterministicPerRngState) {
  Superquadric sq = shape({1, 2, 0.7}, {0.3, 1.4});
  sq.taper = {0.3, -0.2};
  std::mt19937 a(77), b(77), c(78);
  const auto pa = sampleSurface(sq, 500, a), pb = sampleSurface(sq, 500, b), pc = sampleSurface(sq, 500, c);
  ASSERT_EQ(pa.size(), 500u);
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_EQ(pa[i], pb[i]);
  EXPECT_NE(pa[0], pc[0]);
  std::mt19937 d(77);
  std::vector<Eigen::Vector3d> points, normals;
  sampleSurfaceWithNormals(sq, 500, d, points, normals);
  EXPECT_EQ(points, pa);
}

TEST(SuperquadricSampling, NormalsAreOutwardUnitGradients) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> t(-0.6, 0.6);
  for (int trial = 0; trial < 50; ++trial) {
    Superquadric sq = randomSuperquadric(rng, false, false);
    if (trial % 2) sq.taper = {t(rng), t(rng)};
    sq.center = {1, -2, 3};
    std::vector<Eigen::Vector3d> points, normals;
    sampleSurfaceWithNormals(sq, 100, rng, points, normals);
    for (std::size_t i = 0; i < points.size(); ++i) {
      ASSERT_NEAR(normals[i].norm(), 1.0, 1e-9);
      // Moving along the normal leaves the surface outwards: F grows.
      const double h = 1e-4 * sq.largestSemiAxis();
      EXPECT_GT(sq.insideOutside(points[i] + h * normals[i]), 1.0) << "trial " << trial;
      EXPECT_LT(sq.insideOutside(points[i] - h * normals[i]), 1.0) << "trial " << trial;
      // Steps along the tangent plane stay on the surface to first order (F changes much less than along n).
      const Eigen::Vector3d tangent = normals[i].unitOrthogonal();
      const double along_n = sq.insideOutside(points[i] + h * normals[i]) - 1.0;
      const double along_t = std::abs(sq.insideOutside(points[i] + h * tangent) - 1.0);
      EXPECT_LT(along_t, 0.05 * along_n + 1e-9) << "trial " << trial << " eps " << sq.epsilon.transpose();
    }
  }
}

TEST(SuperquadricSampling, ExtremeSurfacePointIsTheSupportPoint) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 30; ++trial) {
    Superquadric sq = randomSuperquadric(rng, trial % 2 == 0, trial % 3 == 0);
    sq.center = {0.5, -1, 2};
    const Eigen::Vector3d lowest = extremeSurfacePoint(sq, -Eigen::Vector3d::UnitZ());
    EXPECT_NEAR(sq.insideOutside(lowest), 1.0, 1e-5);
    double dense_min = 1e9;
    for (const auto& p : sampleSurface(sq, 5000, rng)) dense_min = std::min(dense_min, p.z());
    EXPECT_LE(lowest.z(), dense_min + 1e-9) << "trial " << trial;
    EXPECT_GT(lowest.z(), dense_min - 0.05 * sq.largestSemiAxis()) << "trial " << trial;
    if (trial % 2 == 0) {
      EXPECT_NEAR(lowest.z(), sq.center.z() - sq.a.z(), 1e-9) << "upright: the pole";
    }
  }
}

TEST(SuperquadricSampling, ProjectRadiallyIsTheFootOfTheRadialDistance) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> factor(0.2, 3.0), t(-0.6, 0.6);
  for (int trial = 0; trial < 50; ++trial) {
    Superquadric sq = randomSuperquadric(rng, false, false);
    sq.center = {2, -1, 0.5};
    for (const Eigen::Vector3d& on : sampleSurface(sq, 20, rng)) {
      EXPECT_NEAR((projectRadially(sq, on) - on).norm(), 0, 1e-9 * sq.largestSemiAxis());
      const Eigen::Vector3d p = sq.center + factor(rng) * (on - sq.center);
      const Eigen::Vector3d foot = projectRadially(sq, p);
      EXPECT_NEAR((foot - on).norm(), 0, 1e-9 * sq.largestSemiAxis()) << "same ray, same foot";
      EXPECT_NEAR((p - foot).norm(), sq.radialDistance(p), 1e-6 * sq.largestSemiAxis());
    }
    sq.taper = {t(rng), t(rng)};
    for (const Eigen::Vector3d& on : sampleSurface(sq, 20, rng)) {
      EXPECT_NEAR((projectRadially(sq, on) - on).norm(), 0, 1e-9 * sq.largestSemiAxis());
      const Eigen::Vector3d off = sq.center + 1.5 * (on - sq.center);
      EXPECT_NEAR(sq.insideOutside(projectRadially(sq, off)), 1.0, 1e-6);
    }
  }
  Superquadric unit;
  EXPECT_NEAR((projectRadially(unit, unit.center) - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
}
