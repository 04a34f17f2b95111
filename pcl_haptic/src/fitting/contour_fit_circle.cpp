#include "contour_fit_detail.h"

#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_circle.h>
// PCL's own templates compiled in here rather than called in libpcl_sample_consensus / libpcl_search: those
// libraries (and kdtree, octree behind them) are bound symbol by symbol when a tool starts (bench_startup).
#include <pcl/sample_consensus/impl/ransac.hpp>
#include <pcl/sample_consensus/impl/sac_model_circle.hpp>

#include <cmath>

namespace pcl_haptic {

using namespace contour_detail;

CircleContour fitCircle(const Eigen::Matrix2Xd& points, const ContourFitOptions& options,
                        const pcl::Indices& indices) {
  checkIndices(indices, points.cols());
  const Normalised n = normalise(points, options, 3, "circle");
  auto model = pcl::make_shared<pcl::SampleConsensusModelCircle2D<pcl::PointXYZ>>(n.cloud);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, n.threshold);
  ransac.setMaxIterations(options.max_iterations);
  if (!ransac.computeModel()) throw ContourFitError("circle: RANSAC found no circle (collinear points?)");
  pcl::Indices inliers;
  ransac.getInliers(inliers);
  Eigen::VectorXf coefficients;
  ransac.getModelCoefficients(coefficients);
  // RANSAC's circle passes through 3 samples; the model's LM fit uses all inliers. Repeat until the set settles.
  for (int round = 0; round < options.refine_iterations && inliers.size() >= 3; ++round) {
    Eigen::VectorXf refined;
    model->optimizeModelCoefficients(inliers, coefficients, refined);
    coefficients = refined;
    pcl::Indices reselected;
    model->selectWithinDistance(coefficients, n.threshold, reselected);
    if (reselected == inliers) break;
    inliers.swap(reselected);
  }
  if (inliers.size() < 3) throw ContourFitError("circle: fewer than 3 points within the threshold of the circle");
  CircleContour out;
  const Eigen::Vector2d center(coefficients[0], coefficients[1]);
  double sum = 0.0;
  for (const auto i : inliers) {
    const double r = (n.points.col(i) - center).norm() - coefficients[2];
    sum += r * r;
  }
  out.center = n.restore(center);
  out.radius = coefficients[2] * n.scale;
  out.rms = std::sqrt(sum / static_cast<double>(inliers.size())) * n.scale;
  std::vector<double> angles;
  for (const auto i : inliers) {
    const Eigen::Vector2d q = n.points.col(i) - center;
    angles.push_back((std::atan2(q.y(), q.x()) + M_PI) / (2 * M_PI));
  }
  out.coverage = coverage(angles, 2 * M_PI * coefficients[2], n.threshold);
  checkCoverage(out.coverage, options.min_coverage, "circle: the circle");
  out.inliers = toCloudIndices(std::move(inliers), indices);
  return out;
}

}  // namespace pcl_haptic
