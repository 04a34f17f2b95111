// SuperquadricRefiner: recovers random parameters from clean clouds, is scale invariant, ignores outliers with a
// robust loss, keeps the model on the support plane, and its standard deviations behave like standard deviations.
#include "pcl_haptic/fitting/superquadric_refiner.h"
#include "pcl_haptic/geometry/superquadric_sampling.h"
#include "pcl_haptic/geometry/synthetic_cloud.h"

#include <gtest/gtest.h>

#include <random>

using namespace pcl_haptic;

namespace {

/// The truth with every parameter moved a little: a start inside the basin of attraction.
Superquadric perturbed(const Superquadric& truth, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Superquadric s = truth;
  for (int i = 0; i < 3; ++i) s.a[i] *= 1 + 0.1 * u(rng);
  for (int i = 0; i < 2; ++i) s.epsilon[i] = std::clamp(s.epsilon[i] + 0.1 * u(rng), kMinEpsilon, kMaxEpsilon);
  s.center += 0.05 * truth.a.mean() * Eigen::Vector3d(u(rng), u(rng), u(rng));
  s.rotation = s.rotation * Eigen::AngleAxisd(0.1, Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized());
  return s;
}

}  // namespace

TEST(SuperquadricRefiner, RecoversRandomParametersFromCleanClouds) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    Superquadric truth = randomSuperquadric(rng, false, trial % 2 == 1);
    truth.center = Eigen::Vector3d(1, -2, 3);
    const auto points = sampleSurface(truth, 300, rng);
    SuperquadricRefinerOptions options;
    options.fit_taper = trial % 2 == 1;
    const SuperquadricRefinementResult r = SuperquadricRefiner(options).refine(points, perturbed(truth, rng));
    EXPECT_LT(r.rms, 1e-3 * truth.largestSemiAxis()) << "trial " << trial;
    for (const auto& p : points) ASSERT_NEAR(r.model.signedRadialDistance(p), 0, 5e-3 * truth.largestSemiAxis());
  }
}

TEST(SuperquadricRefiner, SameResultInMillimetresAndMetres) {
  std::mt19937 rng(5);
  const Superquadric truth = randomSuperquadric(rng, false, true);
  auto points = sampleSurface(truth, 200, rng);
  std::normal_distribution<double> noise(0, 0.01);
  for (auto& p : points) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const Superquadric start = perturbed(truth, rng);
  std::vector<Eigen::Vector3d> mm = points;
  for (auto& p : mm) p *= 1000;
  const SuperquadricRefiner refiner;
  const SuperquadricRefinementResult m = refiner.refine(points, start), k = refiner.refine(mm, start.scaled(1000));
  EXPECT_TRUE(k.model.a.isApprox(m.model.a * 1000, 1e-5));
  EXPECT_TRUE(k.model.epsilon.isApprox(m.model.epsilon, 1e-5));
  EXPECT_TRUE(k.model.center.isApprox(m.model.center * 1000, 1e-5));
  EXPECT_NEAR(k.rms, m.rms * 1000, 1e-5 * k.rms);
}

TEST(SuperquadricRefiner, RobustLossIgnoresOutliers) {
  std::mt19937 rng(8);
  Superquadric truth;
  truth.a = {1, 1.5, 2};
  truth.epsilon = {0.6, 1.2};
  SyntheticCloudOptions so;
  so.points = 300;
  so.outlier_fraction = 0.2;
  const SyntheticCloud cloud = makeSyntheticCloud(truth, so, rng);
  SuperquadricRefinerOptions plain, robust;
  plain.fit_taper = robust.fit_taper = false;
  robust.loss = RobustLoss::cauchy;
  robust.loss_scale = 0.05;
  const Superquadric start = perturbed(truth, rng);
  const Superquadric p = SuperquadricRefiner(plain).refine(cloud.points, start).model;
  const Superquadric r = SuperquadricRefiner(robust).refine(cloud.points, start).model;
  EXPECT_LT((r.a - truth.a).norm(), 0.02);
  EXPECT_GT((p.a - truth.a).norm(), 0.05);  // without the loss the outliers pull the fit
}

TEST(SuperquadricRefiner, SupportPlaneKeepsTheModelOnTheTable) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 6; ++trial) {
    Superquadric truth = randomSuperquadric(rng, true);
    SyntheticCloudOptions so;
    so.view = SyntheticCloudOptions::View::bottom_cut;
    so.noise_sigma = 0.02 * truth.a.mean();
    const SyntheticCloud cloud = makeSyntheticCloud(truth, so, rng);
    for (bool rest : {true, false}) {
      SuperquadricRefinerOptions options;
      options.support_plane = cloud.support_plane;
      options.rest_on_support = rest;
      Superquadric start = perturbed(truth, rng);
      start.center.z() += 0.3;  // starts floating above the table
      const Superquadric m = SuperquadricRefiner(options).refine(cloud.points, start).model;
      const Eigen::Vector3d n = cloud.support_plane.head<3>();
      EXPECT_NEAR(m.rotation.col(2).dot(n), 1.0, 1e-9) << "model z along the normal";
      const double bottom = n.dot(extremeSurfacePoint(m, -n)) + cloud.support_plane[3];
      EXPECT_GE(bottom, -1e-6) << "trial " << trial;
      if (rest) {
        EXPECT_NEAR(bottom, 0, 1e-6);
      }
    }
  }
}

TEST(SuperquadricRefiner, StandardDeviationsShrinkWithMorePointsAndLessNoise) {
  std::mt19937 rng(2);
  Superquadric truth;
  truth.a = {1, 1.5, 2};
  truth.epsilon = {0.5, 0.8};
  truth.rotation = randomRotation(rng);
  auto sdFor = [&](std::size_t n, double sigma) {
    SyntheticCloudOptions so;
    so.points = n;
    so.noise_sigma = sigma;
    const SyntheticCloud cloud = makeSyntheticCloud(truth, so, rng);
    SuperquadricRefinerOptions options;
    options.compute_stddev = true;
    const SuperquadricRefinementResult r = SuperquadricRefiner(options).refine(cloud.points, truth);
    EXPECT_TRUE(r.has_stddev);
    EXPECT_TRUE((r.stddev.a.array() > 0).all());
    return r.stddev;
  };
  const SuperquadricStdDev few = sdFor(200, 0.02), many = sdFor(3200, 0.02), quiet = sdFor(200, 0.002);
  // sigma / sqrt(n): 16x the points is about 4x smaller; 10x less noise about 10x smaller.
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(many.a[i], few.a[i] / 2.5);
    EXPECT_LT(quiet.a[i], few.a[i] / 5);
    EXPECT_LT(many.center[i], few.center[i] / 2.5);
    EXPECT_LT(many.rotation[i], few.rotation[i] / 2.5);
  }
  for (int i = 0; i < 2; ++i) EXPECT_LT(many.epsilon[i], few.epsilon[i] / 2.5);
  // And they are the right size: the actual error of a noisy fit is within a few standard deviations.
  SyntheticCloudOptions so;
  so.points = 400;
  so.noise_sigma = 0.02;
  const SyntheticCloud cloud = makeSyntheticCloud(truth, so, rng);
  SuperquadricRefinerOptions options;
  options.compute_stddev = true;
  options.fit_taper = false;
  const SuperquadricRefinementResult r = SuperquadricRefiner(options).refine(cloud.points, truth);
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(r.model.a[i] - truth.a[i]), 5 * r.stddev.a[i] + 1e-4);
}

TEST(SuperquadricRefiner, RejectsBadInput) {
  SuperquadricRefiner refiner;
  Superquadric sq;
  std::vector<Eigen::Vector3d> few(5, Eigen::Vector3d::Ones());
  EXPECT_THROW(refiner.refine(few, sq), std::invalid_argument);
  std::mt19937 rng(1);
  auto points = sampleSurface(sq, 50, rng);
  points[3].x() = std::nan("");
  EXPECT_THROW(refiner.refine(points, sq), std::invalid_argument);
  points[3].x() = 0;
  Superquadric bad = sq;
  bad.epsilon[0] = 0.01;
  EXPECT_THROW(refiner.refine(points, bad), std::invalid_argument);
  SuperquadricRefinerOptions no_scale;
  no_scale.loss = RobustLoss::huber;
  EXPECT_THROW(SuperquadricRefiner(no_scale).refine(points, sq), std::invalid_argument);
}
