// The fit-quality verdict: good fits pass, each untrustworthy case is caught with its own reason.
#include "pcl_haptic/fitting/fit_quality.h"
#include "pcl_haptic/fitting/plane_fit.h"
#include "pcl_haptic/fitting/plane_fit_clouds.h"
#include "pcl_haptic/geometry/contour_sampler.h"
#include "pcl_haptic/geometry/superquadric_sampling.h"
#include "pcl_haptic/geometry/synthetic_cloud.h"

#include <gtest/gtest.h>
#include <pcl/common/io.h>

#include <numeric>
#include <random>
#include <string>

namespace {

using namespace pcl_haptic;

bool hasReason(const FitQuality& q, const std::string& text) {
  for (const auto& r : q.reasons)
    if (r.find(text) != std::string::npos) return true;
  return false;
}

std::string reasons(const FitQuality& q) {
  std::string out;
  for (const auto& r : q.reasons) out += r + "; ";
  return out;
}

// A hand-made "fit": the model itself, points exactly on it, all inliers, a threshold of 2 % of the size.
struct ExactFit {
  std::vector<Eigen::Vector3d> points;
  SuperquadricFitResult fit;
  explicit ExactFit(std::size_t n = 400) {
    fit.model.a = Eigen::Vector3d(0.04, 0.03, 0.02);
    fit.model.epsilon = Eigen::Vector2d(0.5, 0.8);
    fit.model.center = Eigen::Vector3d(0.1, 0.2, 0.02);
    std::mt19937 rng(3);
    points = sampleSurface(fit.model, n, rng);
    fit.inliers.resize(points.size());
    std::iota(fit.inliers.begin(), fit.inliers.end(), 0);
    fit.threshold = 0.02 * fit.model.a.mean();
    fit.rms = 0.3 * fit.threshold;
  }
};

}  // namespace

TEST(FitQuality, ExactSuperquadricFitIsOk) {
  const ExactFit e;
  const FitQuality q = assessSuperquadricFit(e.points, e.fit, Eigen::Vector4d(0, 0, 1, 0));  // it stands on z = 0
  EXPECT_TRUE(q.ok) << reasons(q);
  EXPECT_TRUE(q.reasons.empty());
}

TEST(FitQuality, RobustFitsOfTheBenchmarkCloudsAreOk) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Superquadric truth = randomSuperquadric(rng);
    SyntheticCloudOptions so;
    so.noise_sigma = 0.02 * truth.a.mean();
    so.outlier_fraction = 0.2;
    const SyntheticCloud cloud = makeSyntheticCloud(truth, so, rng);
    SuperquadricFitOptions fo;
    fo.seed = static_cast<unsigned>(trial + 1);
    const SuperquadricFitResult fit = fitSuperquadric(cloud.points, fo);
    const FitQuality q = assessSuperquadricFit(cloud.points, fit);
    EXPECT_TRUE(q.ok) << "trial " << trial << ": " << reasons(q);
  }
}

TEST(FitQuality, EachSuperquadricCriterionHasItsReason) {
  {  // more outliers than inliers
    ExactFit e;
    const std::size_t n = e.points.size();
    for (std::size_t i = 0; i < 2 * n; ++i) e.fit.outliers.push_back(static_cast<pcl::index_t>(n + i));
    const FitQuality q = assessSuperquadricFit(e.points, e.fit);
    EXPECT_FALSE(q.ok);
    EXPECT_TRUE(hasReason(q, "of the points are inliers")) << reasons(q);
  }
  {  // rms large against the size
    ExactFit e;
    e.fit.rms = 0.3 * e.fit.model.a.mean();
    EXPECT_TRUE(hasReason(assessSuperquadricFit(e.points, e.fit), "rms"));
  }
  {  // threshold large against the size
    ExactFit e;
    e.fit.threshold = e.fit.model.a.mean();
    EXPECT_TRUE(hasReason(assessSuperquadricFit(e.points, e.fit), "inlier threshold"));
  }
  {  // points inside the model: every point moved halfway to the centre
    ExactFit e;
    for (auto& p : e.points) p = e.fit.model.center + 0.5 * (p - e.fit.model.center);
    EXPECT_TRUE(hasReason(assessSuperquadricFit(e.points, e.fit), "inside the model"));
  }
  {  // model much larger than its inliers: only the points near one spot are inliers
    ExactFit e(4000);
    const Eigen::Vector3d spot = e.points.front();
    e.fit.inliers.clear();
    for (std::size_t i = 0; i < e.points.size(); ++i)
      (e.points[i] - spot).norm() < 0.005 ? e.fit.inliers.push_back(static_cast<pcl::index_t>(i))
                                          : e.fit.outliers.push_back(static_cast<pcl::index_t>(i));
    e.fit.outliers.clear();  // keep the inlier fraction check out of it
    ASSERT_GE(e.fit.inliers.size(), 3u);
    const FitQuality q = assessSuperquadricFit(e.points, e.fit);
    EXPECT_TRUE(hasReason(q, "times the half-extent of its inliers")) << reasons(q);
  }
  {  // support plane far below the object (the 1 m under a 5 cm object)
    const ExactFit e;
    const FitQuality q = assessSuperquadricFit(e.points, e.fit, Eigen::Vector4d(0, 0, 1, 0.95));
    EXPECT_FALSE(q.ok);
    EXPECT_TRUE(hasReason(q, "support plane 0.95 m from the nearest point")) << reasons(q);
  }
  {  // support plane above the object: its normal points away
    const ExactFit e;
    const FitQuality q = assessSuperquadricFit(e.points, e.fit, Eigen::Vector4d(0, 0, 1, -0.05));
    EXPECT_TRUE(hasReason(q, "below the support plane")) << reasons(q);
  }
  {  // no inliers at all
    ExactFit e;
    e.fit.outliers = e.fit.inliers;
    e.fit.inliers.clear();
    const FitQuality q = assessSuperquadricFit(e.points, e.fit);
    EXPECT_FALSE(q.ok);
    EXPECT_TRUE(hasReason(q, "no inliers"));
  }
}

TEST(FitQuality, VolumeFillingCloudIsFlagged) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 400; ++i) points.emplace_back(0.1 * u(rng), 0.06 * u(rng), 0.04 * u(rng));
  const SuperquadricFitResult fit = fitSuperquadric(points, SuperquadricFitOptions());
  const FitQuality q = assessSuperquadricFit(points, fit);
  EXPECT_FALSE(q.ok);
  EXPECT_TRUE(hasReason(q, "inside the model")) << reasons(q);
}

TEST(FitQuality, FitWithFewerInliersThanAFitNeedsIsAFitError) {
  std::mt19937 rng(2);
  const Superquadric truth = randomSuperquadric(rng);
  SyntheticCloudOptions so;
  so.noise_sigma = 0.02 * truth.a.mean();
  const SyntheticCloud cloud = makeSyntheticCloud(truth, so, rng);
  SuperquadricFitOptions fo;
  fo.threshold = 1e-9;
  try {
    fitSuperquadric(cloud.points, fo);
    FAIL() << "a fit with no inliers was returned";
  } catch (const FitError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 20 inliers"), std::string::npos) << e.what();
  }
}

namespace {

PlaneFitResult planeOf(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, double ransac = 0.0) {
  PlaneFitter<pcl::PointXYZ> fit;
  fit.setInputCloud(cloud);
  fit.setRansacDistanceThreshold(ransac);
  PlaneFitResult plane;
  fit.compute(plane);
  return plane;
}

ContourSample paperSample(ContourShape shape, int points, std::uint32_t seed) {
  ContourSampleOptions o;
  o.shape = shape;
  o.points = points;
  o.plane_noise = 0.006;
  o.in_plane_noise = 0.003;
  o.outlier_fraction = 0.1;
  o.pose = randomContourPose(seed);
  o.seed = seed;
  return sampleContour(o);
}

}  // namespace

TEST(FitQuality, PaperContourFitsAreOk) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    for (const auto shape : {ContourShape::circle, ContourShape::triangle, ContourShape::grid}) {
      const ContourSample s = paperSample(shape, shape == ContourShape::grid ? 1387 : 259, seed);
      auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      pcl::copyPointCloud(s.cloud, *cloud);
      const PlaneFitResult plane = planeOf(cloud, 0.018);
      const FitQuality pq = assessPlaneFit(plane);
      EXPECT_TRUE(pq.ok) << reasons(pq);
      ContourFitOptions options;
      options.threshold = defaultContourThreshold(plane);
      const Eigen::Matrix2Xd uv = inPlaneCoordinates(*cloud, plane.inliers, plane);
      const std::size_t n = static_cast<std::size_t>(uv.cols());
      FitQuality cq;
      const double t = options.threshold;
      if (shape == ContourShape::circle) cq = assessContourFit(fitCircle(uv, options), n, t);
      else if (shape == ContourShape::triangle) cq = assessContourFit(fitPolygon(uv, 3, options), n, t);
      else cq = assessContourFit(fitGrid(uv, 3, 3, options), n, t);
      EXPECT_TRUE(cq.ok) << toString(shape) << " seed " << seed << ": " << reasons(cq);
    }
  }
}

TEST(FitQuality, EachPlaneCriterionHasItsReason) {
  {  // a cube of points: no plane at all
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> u(0.0f, 0.1f);
    for (int i = 0; i < 500; ++i) cloud->push_back(pcl::PointXYZ(u(rng), u(rng), u(rng)));
    const FitQuality q = assessPlaneFit(planeOf(cloud));
    EXPECT_FALSE(q.ok);
    EXPECT_TRUE(hasReason(q, "not planar")) << reasons(q);
    EXPECT_TRUE(hasReason(q, "flatness")) << reasons(q);
  }
  {  // a flat but thin strip: the spread across is close to the smaller in-plane spread
    PlaneFitResult plane;
    plane.eigenvalues = Eigen::Vector3d(0.5e-4, 1e-4, 1e-2);
    plane.sigma = std::sqrt(plane.eigenvalues[0]);
    plane.flatness = 0.5;
    const FitQuality q = assessPlaneFit(plane);
    EXPECT_TRUE(hasReason(q, "flatness")) << reasons(q);
    EXPECT_FALSE(hasReason(q, "not planar")) << reasons(q);
  }
  {  // RANSAC kept a minority of the points
    PlaneFitResult plane;
    plane.eigenvalues = Eigen::Vector3d(1e-6, 1e-2, 1e-2);
    plane.sigma = 1e-3;
    plane.flatness = 0.9999;
    plane.indices.resize(100);
    plane.inliers.resize(30);
    EXPECT_TRUE(hasReason(assessPlaneFit(plane), "30 % of the points are inliers"));
  }
}

TEST(FitQuality, EachContourCriterionHasItsReason) {
  const double kThreshold = 0.01;
  {  // a circle asked of a triangle
    const ContourSample s = paperSample(ContourShape::triangle, 259, 2);
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::copyPointCloud(s.cloud, *cloud);
    const PlaneFitResult plane = planeOf(cloud, 0.018);
    ContourFitOptions options;
    options.threshold = defaultContourThreshold(plane);
    const Eigen::Matrix2Xd uv = inPlaneCoordinates(*cloud, plane.inliers, plane);
    const FitQuality q = assessContourFit(fitCircle(uv, options), static_cast<std::size_t>(uv.cols()),
                                          options.threshold);
    EXPECT_FALSE(q.ok);
    EXPECT_TRUE(hasReason(q, "of the points are inliers") || hasReason(q, "contour rms")) << reasons(q);
  }
  CircleContour circle;
  circle.radius = 0.08;
  circle.rms = 0.001;
  circle.coverage = 1.0;
  circle.inliers.resize(90);
  EXPECT_TRUE(assessContourFit(circle, 100, kThreshold).ok);
  CircleContour noisy = circle;
  noisy.rms = 0.016;
  EXPECT_TRUE(hasReason(assessContourFit(noisy, 100, kThreshold), "contour rms 0.016 m is 20 % of the radius"));
  CircleContour band = circle;  // residuals spread over the whole band: not the traced shape
  band.rms = 0.005;
  const FitQuality bq = assessContourFit(band, 100, kThreshold);
  EXPECT_TRUE(hasReason(bq, "0.5 of the inlier threshold 0.01 m")) << reasons(bq);
  EXPECT_FALSE(hasReason(bq, "of the radius")) << reasons(bq);
  CircleContour partial = circle;
  partial.coverage = 0.6;
  EXPECT_TRUE(hasReason(assessContourFit(partial, 100, kThreshold), "coverage 0.6"));
  EXPECT_TRUE(hasReason(assessContourFit(circle, 1000, kThreshold), "9 % of the points are inliers"));
  PolygonContour polygon;
  polygon.side_lengths = {0.16, 0.18, 0.01};
  polygon.rms = 0.002;
  polygon.coverage = 1.0;
  polygon.inliers.resize(100);
  EXPECT_TRUE(hasReason(assessContourFit(polygon, 100, kThreshold), "of the shortest side 0.01 m"));
  GridContour grid;
  grid.pitch = {0.05, 0.01};
  grid.rms = 0.002;
  grid.coverage = 1.0;
  grid.inliers.resize(100);
  EXPECT_TRUE(hasReason(assessContourFit(grid, 100, kThreshold), "of the smallest pitch 0.01 m"));
}
