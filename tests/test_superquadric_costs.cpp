// The chunked cost functions of the refiner (pcl_haptic/src/fitting/superquadric_costs.h, private to the library):
// a chunk with the robust loss folded into its residuals must give Ceres the same cost and gradient as one residual
// block per point with Ceres' own loss.
#include "fitting/superquadric_costs.h"

#include "pcl_haptic/geometry/synthetic_cloud.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

using namespace pcl_haptic;
using detail::FreePose;
using detail::PointChunkCost;
using detail::SupportPose;

namespace {

struct Evaluation {
  double cost = 0;
  std::vector<double> gradient;
};

/// Cost and gradient of a problem over `points` at the parameters `x`, either as one chunk with the loss folded in
/// or as one residual block per point with the loss given to Ceres.
template <class Pose>
Evaluation evaluate(const std::vector<Eigen::Vector3d>& points, std::vector<std::vector<double>> x,
                    ceres::LossFunction* loss, bool chunked) {
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  std::vector<double*> blocks;
  for (auto& b : x) blocks.push_back(b.data());
  const int n = static_cast<int>(points.size());
  if (chunked) {
    problem.AddResidualBlock(new PointChunkCost<Pose, true>(points.data(), n, loss), nullptr, blocks);
  } else {
    for (int i = 0; i < n; ++i)
      problem.AddResidualBlock(new PointChunkCost<Pose, true>(&points[i], 1, nullptr), loss, blocks);
  }
  Evaluation e;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &e.cost, nullptr, &e.gradient, nullptr);
  return e;
}

std::vector<Eigen::Vector3d> noisyCloud(std::mt19937& rng, const Superquadric& truth) {
  SyntheticCloudOptions so;
  so.points = 200;
  so.noise_sigma = 0.05 * truth.a.mean();
  so.outlier_fraction = 0.2;  // residuals far beyond the loss scale
  return makeSyntheticCloud(truth, so, rng).points;
}

template <class Pose>
void expectSameCostAndGradient(const std::vector<Eigen::Vector3d>& points, const std::vector<std::vector<double>>& x) {
  for (double scale : {0.02, 0.1}) {
    ceres::HuberLoss huber(scale);
    ceres::CauchyLoss cauchy(scale);
    for (ceres::LossFunction* loss : {static_cast<ceres::LossFunction*>(&huber), static_cast<ceres::LossFunction*>(&cauchy),
                                      static_cast<ceres::LossFunction*>(nullptr)}) {
      const Evaluation chunk = evaluate<Pose>(points, x, loss, true);
      const Evaluation single = evaluate<Pose>(points, x, loss, false);
      EXPECT_NEAR(chunk.cost, single.cost, 1e-9 * single.cost);
      ASSERT_EQ(chunk.gradient.size(), single.gradient.size());
      for (std::size_t j = 0; j < chunk.gradient.size(); ++j)
        EXPECT_NEAR(chunk.gradient[j], single.gradient[j], 1e-9 * (1 + std::abs(single.gradient[j]))) << "entry " << j;
    }
  }
}

}  // namespace

TEST(SuperquadricCosts, FoldedLossGivesCeresLossCostAndGradientFreePose) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Superquadric truth = randomSuperquadric(rng);
    const std::vector<Eigen::Vector3d> points = noisyCloud(rng, truth);
    // Parameters near, not at, the truth: residuals of both signs and of every size.
    const Eigen::Quaterniond q(Eigen::Quaterniond(truth.rotation) *
                               Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX())));
    std::vector<std::vector<double>> x = {
        {truth.a[0] * 1.1, truth.a[1] * 0.9, truth.a[2]},
        {std::min(truth.epsilon[0] + 0.1, 2.0), truth.epsilon[1]},
        {0.1, -0.2},
        {truth.center.x() + 0.05, truth.center.y(), truth.center.z() - 0.05},
        {q.x(), q.y(), q.z(), q.w()}};
    expectSameCostAndGradient<FreePose>(points, x);
  }
}

TEST(SuperquadricCosts, FoldedLossGivesCeresLossCostAndGradientSupportPose) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 5; ++trial) {
    const Superquadric truth = randomSuperquadric(rng, /*upright=*/true);
    std::vector<Eigen::Vector3d> points = noisyCloud(rng, truth);
    // The support pose works in a plane frame: z is the height above the plane z = -a3 of the truth.
    for (auto& p : points) p = truth.rotation.transpose() * (p - truth.center) + Eigen::Vector3d(0, 0, truth.a[2]);
    std::vector<std::vector<double>> x = {
        {truth.a[0] * 1.1, truth.a[1] * 0.9, truth.a[2] * 1.05},
        {truth.epsilon[0], std::max(truth.epsilon[1] - 0.1, 0.1)},
        {-0.1, 0.2},
        {0.05, -0.03},
        {0.01},
        {0.2}};
    expectSameCostAndGradient<SupportPose>(points, x);
  }
}
