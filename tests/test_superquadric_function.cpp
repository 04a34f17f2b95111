// The superquadric's F and radial distance: surface points give F = 1 and distance 0 for random parameters,
// the sign tells inside from outside, and the centre does not blow up.
#include "pcl_haptic/geometry/superquadric.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using pcl_haptic::Superquadric;

namespace {

Superquadric randomSuperquadric(std::mt19937& rng, bool with_taper) {
  std::uniform_real_distribution<double> size(0.5, 2.5), eps(pcl_haptic::kMinEpsilon, 2.0), t(-0.8, 0.8),
      c(-3, 3);
  Superquadric sq;
  sq.a = {size(rng), size(rng), size(rng)};
  sq.epsilon = {eps(rng), eps(rng)};
  if (with_taper) sq.taper = {t(rng), t(rng)};
  sq.center = {c(rng), c(rng), c(rng)};
  sq.rotation = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
  return sq;
}

}  // namespace

TEST(SuperquadricFunction, SurfacePointsLieOnTheSurface) {
  std::mt19937 rng(42);
  std::srand(42);  // Eigen's UnitRandom uses rand()
  std::uniform_real_distribution<double> eta(-M_PI / 2, M_PI / 2), omega(-M_PI, M_PI);
  for (int trial = 0; trial < 200; ++trial) {
    const Superquadric sq = randomSuperquadric(rng, trial % 2 == 1);
    ASSERT_TRUE(sq.isValid());
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d p = sq.surfacePoint(eta(rng), omega(rng));
      EXPECT_NEAR(sq.insideOutside(p), 1.0, 1e-4) << "trial " << trial;
      EXPECT_NEAR(sq.signedRadialDistance(p), 0.0, 1e-4 * sq.largestSemiAxis()) << "trial " << trial;
    }
  }
}

TEST(SuperquadricFunction, SignedDistanceTellsInsideFromOutside) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> eta(-1.2, 1.2), omega(-M_PI, M_PI);
  for (int trial = 0; trial < 100; ++trial) {
    const Superquadric sq = randomSuperquadric(rng, false);
    const Eigen::Vector3d q = sq.toCanonical(sq.surfacePoint(eta(rng), omega(rng)));
    const Eigen::Vector3d outside = sq.fromCanonical(1.3 * q), inside = sq.fromCanonical(0.7 * q);
    EXPECT_GT(sq.insideOutside(outside), 1.0);
    EXPECT_LT(sq.insideOutside(inside), 1.0);
    // Without tapering the radial distance is exact along the ray: 0.3 |q| outside, -0.3 |q| inside.
    EXPECT_NEAR(sq.signedRadialDistance(outside), 0.3 * q.norm(), 1e-3 * q.norm());
    EXPECT_NEAR(sq.signedRadialDistance(inside), -0.3 * q.norm(), 1e-3 * q.norm());
  }
}

TEST(SuperquadricFunction, CentreIsFinite) {
  Superquadric sq;
  sq.a = {1, 2, 3};
  sq.epsilon = {0.1, 0.1};
  const double d = sq.signedRadialDistance(sq.center);
  EXPECT_TRUE(std::isfinite(d));
  EXPECT_LT(d, 0.0);
}

TEST(SuperquadricFunction, SignedPowerKeepsTheSign) {
  EXPECT_DOUBLE_EQ(pcl_haptic::signedPower(-8.0, 1.0 / 3.0), -2.0);
  EXPECT_DOUBLE_EQ(pcl_haptic::signedPower(8.0, 1.0 / 3.0), 2.0);
  EXPECT_DOUBLE_EQ(pcl_haptic::signedPower(0.0, 0.1), 0.0);
}

TEST(SuperquadricFunction, TransformAndScaleMoveTheSurface) {
  std::mt19937 rng(3);
  const Superquadric sq = randomSuperquadric(rng, true);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.5, -2, 4);
  const Superquadric moved = sq.transformed(T), big = sq.scaled(1000.0);
  const Eigen::Vector3d p = sq.surfacePoint(0.3, 1.1);
  EXPECT_NEAR(moved.insideOutside(T * p), 1.0, 1e-6);
  EXPECT_NEAR(big.insideOutside(1000.0 * p), 1.0, 1e-6);
}

TEST(SuperquadricFunction, ValidityNamesTheProblem) {
  Superquadric sq;
  std::string why;
  sq.epsilon = {0.01, 1};
  EXPECT_FALSE(sq.isValid(&why));
  EXPECT_NE(why.find("epsilon"), std::string::npos);
  sq.epsilon = {1, 1};
  sq.rotation(0, 0) = -1;
  EXPECT_FALSE(sq.isValid(&why));
  EXPECT_NE(why.find("rotation"), std::string::npos);
}

// The refiner differentiates the kernel with ceres::Jet: its gradient must match central differences of the double
// evaluation (the powers are exp(p log u), whose Jet rules must compose to the right derivative).
TEST(SuperquadricFunction, JetGradientMatchesFiniteDifferences) {
  using Jet = ceres::Jet<double, 10>;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> size(0.5, 2.5), eps(0.2, 1.9), t(-0.5, 0.5), q(-2, 2);
  for (int trial = 0; trial < 50; ++trial) {
    double x[10] = {size(rng), size(rng), size(rng), eps(rng), eps(rng), t(rng), t(rng), q(rng), q(rng), q(rng)};
    Jet j[10];
    for (int i = 0; i < 10; ++i) j[i] = Jet(x[i], i);
    const Jet r = pcl_haptic::superquadric::signedRadialDistance(j, j + 3, j + 5, j + 7);
    auto value = [](const double* v) { return pcl_haptic::superquadric::signedRadialDistance(v, v + 3, v + 5, v + 7); };
    EXPECT_NEAR(r.a, value(x), 1e-12);
    for (int i = 0; i < 10; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
      double plus[10], minus[10];
      std::copy(x, x + 10, plus);
      std::copy(x, x + 10, minus);
      plus[i] += h;
      minus[i] -= h;
      const double fd = (value(plus) - value(minus)) / (2 * h);
      EXPECT_NEAR(r.v[i], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "trial " << trial << " parameter " << i;
    }
  }
}
