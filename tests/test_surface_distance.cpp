// The benchmark score: 0 for the same surface however it is parameterised, the exact offset for concentric
// spheres, and invariant to rigid transforms and to scale.
#include "pcl_haptic/geometry/surface_distance.h"
#include "pcl_haptic/geometry/synthetic_cloud.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

#include "superquadric_test_support.h"

using namespace pcl_haptic;

namespace {

using pcl_haptic::testing::shape;

Eigen::Matrix3d rotZ(double degrees) { return Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d rotX(double degrees) { return Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rotY(double degrees) { return Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

}  // namespace

TEST(SurfaceDistance, IdenticalSurfacesScoreZero) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 10; ++trial) {
    const Superquadric sq = randomSuperquadric(rng, false, true);
    EXPECT_EQ(chamferScore(sq, sq), 0.0);
  }
}

TEST(SurfaceDistance, ConcentricSpheresScoreTheirGapOverTheTruthRadius) {
  // Every point of either sphere is exactly 0.1 from the other: score = 0.1 / 1.1.
  const Superquadric fitted = shape({1, 1, 1}, {1, 1}), truth = shape({1.1, 1.1, 1.1}, {1, 1});
  EXPECT_NEAR(chamferScore(fitted, truth), 0.1 / 1.1, 1e-3);
  EXPECT_NEAR(chamferScore(truth, fitted), 0.1 / 1.0, 1e-3);
  EXPECT_NEAR(chamferDistance(fitted, truth), 0.1, 1e-3);
}

TEST(SurfaceDistance, DifferentlySampledCopiesOfOneSurfaceScoreNearZero) {
  // A rotated sphere is the same surface sampled at other places: point-to-point distances would give
  // ~0.5 sqrt(4 pi / 4000) = 0.028 here; the tangent-plane distance must not.
  const Superquadric sphere = shape({1, 1, 1}, {1, 1});
  Superquadric rotated = sphere;
  rotated.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_LT(chamferScore(rotated, sphere), 2e-3);
  EXPECT_LT(chamferScore(sphere, sphere, 4000, 1), 1e-12);
  EXPECT_LT(chamferDistance(sphere, sphere, 4000, 1), 1e-12);
}

TEST(SurfaceDistance, SuperquadricSymmetriesScoreNearZero) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 10; ++trial) {
    const Superquadric sq = randomSuperquadric(rng, false, false);
    // a1 <-> a2 with a quarter turn about the model z axis.
    Superquadric swapped = sq;
    swapped.a = {sq.a[1], sq.a[0], sq.a[2]};
    swapped.rotation = sq.rotation * rotZ(90);
    EXPECT_LT(chamferScore(swapped, sq), 5e-3) << "trial " << trial;
    // Half turns about any model axis; about x (or y) they flip z, so the tapering changes sign.
    Superquadric tapered = sq;
    tapered.taper = {0.4, -0.3};
    Superquadric flipped = tapered;
    flipped.rotation = tapered.rotation * rotX(180);
    flipped.taper = -tapered.taper;
    EXPECT_LT(chamferScore(flipped, tapered), 5e-3) << "trial " << trial;
    // eps1 = eps2: every axis permutation, e.g. model z <-> x (sizes permuted with the axes).
    Superquadric round = sq;
    round.epsilon[1] = round.epsilon[0];
    Superquadric permuted = round;
    permuted.a = {round.a[2], round.a[1], round.a[0]};
    permuted.rotation = round.rotation * rotY(90);
    EXPECT_LT(chamferScore(permuted, round), 5e-3) << "trial " << trial;
    // ... and the test can fail: the same permutation without equal exponents is a different shape.
    Superquadric unequal = round;
    unequal.epsilon = {0.2, 1.8};
    Superquadric unequal_permuted = permuted;
    unequal_permuted.epsilon = unequal.epsilon;
    EXPECT_GT(chamferScore(unequal_permuted, unequal), 0.01) << "trial " << trial;
  }
}

TEST(SurfaceDistance, Eps2DualityWithAQuarterTwistIsClose) {
  // For a1 = a2 the cross-section with exponent eps2 is close to the one with 2 - eps2 turned by 45 degrees and
  // enlarged by 2^((1 - eps2) / 2), which puts the dual's axis points on the original's corners (x = y).
  // Approximate (exact for eps2 = 1 and in the limit eps2 -> 0); the fitter's multi-start relies on it.
  for (double e2 : {0.1, 0.3, 0.5, 0.7}) {
    const Superquadric section = shape({1, 1, 1.5}, {0.5, e2});
    const double s = std::pow(2.0, (1 - e2) / 2);
    Superquadric dual = shape({s, s, 1.5}, {0.5, 2 - e2});
    dual.rotation = rotZ(45);
    EXPECT_LT(chamferScore(dual, section, 2000), 0.01) << "eps2 " << e2;
    Superquadric untwisted = dual;
    untwisted.rotation.setIdentity();
    EXPECT_GT(chamferScore(untwisted, section, 2000), 0.02) << "eps2 " << e2;
  }
}

TEST(SurfaceDistance, InvariantToRigidTransformsAndScale) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> c(-100, 100), k(1e-3, 1e3);
  for (int trial = 0; trial < 10; ++trial) {
    const Superquadric truth = randomSuperquadric(rng, false, true);
    Superquadric fitted = truth;
    fitted.a *= 1.05;
    fitted.epsilon = fitted.epsilon.cwiseMin(1.9) + Eigen::Vector2d(0.1, 0.05);
    fitted.center = {0.05, -0.02, 0.03};
    const double score = chamferScore(fitted, truth);
    EXPECT_GT(score, 0.005);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = randomRotation(rng);
    t.translation() = Eigen::Vector3d(c(rng), c(rng), c(rng));
    EXPECT_NEAR(chamferScore(fitted.transformed(t), truth.transformed(t)), score, 1e-4 * score);
    const double factor = k(rng);
    EXPECT_NEAR(chamferScore(fitted.scaled(factor), truth.scaled(factor)), score, 1e-4 * score);
    EXPECT_NEAR(chamferDistance(fitted.scaled(factor), truth.scaled(factor)), factor * chamferDistance(fitted, truth),
                1e-4 * factor * score * truth.largestSemiAxis());
  }
}

TEST(SurfaceDistance, RejectsInvalidInput) {
  Superquadric ok, bad;
  bad.a = {1, -1, 1};
  EXPECT_THROW(chamferScore(bad, ok), std::invalid_argument);
  EXPECT_THROW(chamferScore(ok, bad), std::invalid_argument);
  EXPECT_THROW(chamferScore(ok, ok, 0), std::invalid_argument);
}
