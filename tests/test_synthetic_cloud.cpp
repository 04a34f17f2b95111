// Synthetic clouds: counts, outlier box, partial views (seed region and bottom cut), support plane, determinism,
// and the EMS parameter ranges of randomSuperquadric.
#include "pcl_haptic/geometry/superquadric_sampling.h"
#include "pcl_haptic/geometry/synthetic_cloud.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using namespace pcl_haptic;
using View = SyntheticCloudOptions::View;

namespace {

std::vector<Eigen::Vector3d> surfacePoints(const SyntheticCloud& c) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < c.points.size(); ++i)
    if (!c.is_outlier[i]) out.push_back(c.points[i]);
  return out;
}

}  // namespace

TEST(SyntheticCloud, CountsAndOutliersInTheEnlargedBox) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const Superquadric truth = randomSuperquadric(rng);
    SyntheticCloudOptions o;
    o.points = 300;
    o.outlier_fraction = 0.2;
    o.noise_sigma = 0.02;
    const SyntheticCloud c = makeSyntheticCloud(truth, o, rng);
    ASSERT_EQ(c.points.size(), 360u);
    ASSERT_EQ(c.is_outlier.size(), 360u);
    EXPECT_EQ(std::count(c.is_outlier.begin(), c.is_outlier.end(), 1), 60);
    const auto surface = surfacePoints(c);
    Eigen::Vector3d lo = surface[0], hi = surface[0];
    for (const auto& p : surface) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d centre = (lo + hi) / 2, half = 0.75 * (hi - lo);
    Eigen::Vector3d out_lo = Eigen::Vector3d::Constant(1e9), out_hi = -out_lo;
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      if (!c.is_outlier[i]) continue;
      EXPECT_TRUE(((c.points[i] - centre).cwiseAbs().array() <= half.array() + 1e-12).all());
      out_lo = out_lo.cwiseMin(c.points[i]);
      out_hi = out_hi.cwiseMax(c.points[i]);
    }
    // They fill the box rather than a corner of it.
    EXPECT_GT(((out_hi - out_lo).array() / (2 * half.array())).minCoeff(), 0.6);
    // Outliers are shuffled in, not appended.
    EXPECT_LT(std::count(c.is_outlier.begin() + 300, c.is_outlier.end(), 1), 60);
  }
}

TEST(SyntheticCloud, NoiseHasTheRequestedSigma) {
  std::mt19937 rng(2);
  Superquadric sphere;
  sphere.a = {1, 1, 1};
  SyntheticCloudOptions o;
  o.points = 20000;
  o.noise_sigma = 0.01;
  const SyntheticCloud c = makeSyntheticCloud(sphere, o, rng);
  // On a unit sphere the radial error of an isotropic offset is ~ its normal component: sigma.
  double sum2 = 0;
  for (const auto& p : c.points) sum2 += std::pow(p.norm() - 1.0, 2);
  EXPECT_NEAR(std::sqrt(sum2 / c.points.size()), 0.01, 0.0005);
}

TEST(SyntheticCloud, SeedRegionKeepsTheRequestedFractionOfTheSurface) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Superquadric truth = randomSuperquadric(rng);
    SyntheticCloudOptions o;
    o.points = 3000;  // of 5000 drawn: the kept fraction of the area is known to +-0.007 (1 sigma)
    o.view = View::seed_region;
    o.seed_keep_fraction = 0.6;
    const SyntheticCloud c = makeSyntheticCloud(truth, o, rng);
    ASSERT_EQ(c.points.size(), 3000u);
    ASSERT_TRUE(c.seed_point.allFinite());
    EXPECT_NEAR(truth.insideOutside(c.seed_point), 1.0, 1e-6);
    double radius = 0;
    for (const auto& p : c.points) radius = std::max(radius, (p - c.seed_point).norm());
    // The kept points are the ones within `radius` of the seed: that ball must hold 60 % of the area.
    const auto dense = sampleSurface(truth, 40000, rng);
    const auto inside = std::count_if(dense.begin(), dense.end(),
                                      [&](const Eigen::Vector3d& p) { return (p - c.seed_point).norm() <= radius; });
    EXPECT_NEAR(double(inside) / dense.size(), 0.6, 0.03) << "trial " << trial;
  }
}

TEST(SyntheticCloud, BottomCutRemovesExactlyTheLowestFractionOfTheHeight) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    Superquadric truth = randomSuperquadric(rng, trial % 2 == 0);
    truth.center = {0.3, -0.2, 1.7};
    SyntheticCloudOptions o;
    o.points = 2000;
    o.view = View::bottom_cut;
    o.bottom_cut_fraction = 0.25;
    const SyntheticCloud c = makeSyntheticCloud(truth, o, rng);
    ASSERT_EQ(c.points.size(), 2000u);
    const auto dense = sampleSurface(truth, 40000, rng);
    double lo = 1e9, hi = -1e9;
    for (const auto& p : dense) {
      lo = std::min(lo, p.z());
      hi = std::max(hi, p.z());
    }
    const double height = hi - lo;
    EXPECT_NEAR(c.cut_height, lo + 0.25 * height, 0.01 * height) << "trial " << trial;
    double kept_lo = 1e9, kept_hi = -1e9;
    for (const auto& p : c.points) {
      kept_lo = std::min(kept_lo, p.z());
      kept_hi = std::max(kept_hi, p.z());
      ASSERT_GE(p.z(), c.cut_height);
    }
    EXPECT_NEAR(kept_lo, c.cut_height, 0.02 * height) << "the cut removes the bottom, not more";
    EXPECT_NEAR(kept_hi, hi, 0.05 * height);
    // Support plane: z = lowest point of the true surface, normal +z.
    EXPECT_EQ(c.support_plane.head<3>(), Eigen::Vector3d::UnitZ());
    EXPECT_NEAR(-c.support_plane[3], lo, 0.01 * height);
    EXPECT_LE(-c.support_plane[3], lo + 1e-9);
    if (trial % 2 == 0) {
      EXPECT_NEAR(-c.support_plane[3], truth.center.z() - truth.a.z(), 1e-9);
    }
  }
}

TEST(SyntheticCloud, DeterministicPerSeed) {
  const Superquadric truth = [] {
    std::mt19937 r(5);
    return randomSuperquadric(r, false, true);
  }();
  SyntheticCloudOptions o;
  o.noise_sigma = 0.01;
  o.outlier_fraction = 0.2;
  o.view = View::seed_region;
  std::mt19937 a(10), b(10), c(11);
  const SyntheticCloud ca = makeSyntheticCloud(truth, o, a), cb = makeSyntheticCloud(truth, o, b),
                       cc = makeSyntheticCloud(truth, o, c);
  EXPECT_EQ(ca.points, cb.points);
  EXPECT_EQ(ca.is_outlier, cb.is_outlier);
  EXPECT_NE(ca.points, cc.points);
  std::mt19937 r1(6), r2(6);
  const Superquadric s1 = randomSuperquadric(r1), s2 = randomSuperquadric(r2);
  EXPECT_EQ(s1.a, s2.a);
  EXPECT_EQ(s1.rotation, s2.rotation);
}

TEST(SyntheticCloud, RandomSuperquadricFollowsTheProtocol) {
  std::mt19937 rng(7);
  Eigen::Vector2d eps_lo(9, 9), eps_hi(0, 0);
  for (int i = 0; i < 2000; ++i) {
    const bool upright = i % 2 == 0, taper = i % 3 == 0;
    const Superquadric sq = randomSuperquadric(rng, upright, taper);
    ASSERT_TRUE(sq.isValid());
    EXPECT_TRUE((sq.a.array() >= 0.5).all() && (sq.a.array() <= 2.5).all());
    eps_lo = eps_lo.cwiseMin(sq.epsilon);
    eps_hi = eps_hi.cwiseMax(sq.epsilon);
    EXPECT_EQ(sq.center, Eigen::Vector3d::Zero());
    if (taper) {
      EXPECT_TRUE((sq.taper.array().abs() <= 0.5).all() && (sq.taper.array() != 0).all());
    } else {
      EXPECT_EQ(sq.taper, Eigen::Vector2d::Zero());
    }
    if (upright) {
      EXPECT_NEAR((sq.rotation.col(2) - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
    }
  }
  EXPECT_LT(eps_lo.maxCoeff(), 0.15);
  EXPECT_GT(eps_hi.minCoeff(), 1.95);
  // Uniform rotations: the model z axis is uniform on the sphere, so its cloud-z component is uniform in [-1, 1].
  double mean = 0, mean2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double z = randomSuperquadric(rng).rotation(2, 2);
    mean += z / n;
    mean2 += z * z / n;
  }
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(mean2, 1.0 / 3.0, 0.03);
}

TEST(SyntheticCloud, RejectsBadOptions) {
  std::mt19937 rng(8);
  Superquadric sq;
  SyntheticCloudOptions o;
  o.points = 0;
  EXPECT_THROW(makeSyntheticCloud(sq, o, rng), std::invalid_argument);
  o = {};
  o.noise_sigma = -1;
  EXPECT_THROW(makeSyntheticCloud(sq, o, rng), std::invalid_argument);
  o = {};
  o.outlier_fraction = std::nan("");
  EXPECT_THROW(makeSyntheticCloud(sq, o, rng), std::invalid_argument);
  o = {};
  o.seed_keep_fraction = 0;
  EXPECT_THROW(makeSyntheticCloud(sq, o, rng), std::invalid_argument);
  o = {};
  o.bottom_cut_fraction = 1;
  EXPECT_THROW(makeSyntheticCloud(sq, o, rng), std::invalid_argument);
  o = {};
  o.view = View::seed_region;
  o.seed_keep_fraction = 1e-9;  // would need 3e11 samples
  EXPECT_THROW(makeSyntheticCloud(sq, o, rng), std::invalid_argument);
  sq.epsilon = {3, 1};
  EXPECT_THROW(makeSyntheticCloud(sq, {}, rng), std::invalid_argument);
}

TEST(SyntheticCloud, ACutThatLeavesNothingFailsInsteadOfRunningForever) {
  // The top 1e-12 of an octahedron's height holds ~1e-24 of its area: no sample lands there.
  std::mt19937 rng(9);
  Superquadric octahedron;
  octahedron.epsilon = {2, 2};
  SyntheticCloudOptions o;
  o.points = 10;
  o.view = View::bottom_cut;
  o.bottom_cut_fraction = 1 - 1e-12;
  EXPECT_THROW(makeSyntheticCloud(octahedron, o, rng), std::runtime_error);
}
