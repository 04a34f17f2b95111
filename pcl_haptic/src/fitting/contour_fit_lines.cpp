#include "contour_fit_detail.h"

#include "pcl_haptic/fitting/plane_fit.h"

#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_line.h>
#include <pcl/search/kdtree.h>
// PCL's own templates compiled in here rather than called in libpcl_sample_consensus / libpcl_search: those
// libraries (and kdtree, octree behind them) are bound symbol by symbol when a tool starts (bench_startup).
#include <pcl/kdtree/impl/kdtree_flann.hpp>
#include <pcl/sample_consensus/impl/ransac.hpp>
#include <pcl/sample_consensus/impl/sac_model_line.hpp>
#include <pcl/search/impl/kdtree.hpp>
#include <pcl/search/impl/search.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace pcl_haptic {
namespace contour_detail {

Normalised normalise(const Eigen::Matrix2Xd& points, const ContourFitOptions& options, Eigen::Index min_points,
                     const std::string& what) {
  if (points.cols() < min_points)
    throw ContourFitError(what + " needs at least " + std::to_string(min_points) + " points, got " +
                          std::to_string(points.cols()));
  if (!points.allFinite()) throw ContourFitError(what + ": the in-plane coordinates are not all finite");
  if (!(options.threshold > 0) || !std::isfinite(options.threshold))
    throw ContourFitError(what + ": the inlier threshold must be a positive distance");
  Normalised n;
  n.offset = points.rowwise().mean();
  const Eigen::Matrix2Xd centred = points.colwise() - n.offset;
  n.scale = std::sqrt(centred.squaredNorm() / static_cast<double>(points.cols()));
  if (!(n.scale > 0)) throw ContourFitError(what + ": all points coincide");
  n.points = centred / n.scale;
  n.threshold = options.threshold / n.scale;
  n.cloud = pcl::make_shared<Cloud>();
  n.cloud->reserve(points.cols());
  for (Eigen::Index i = 0; i < points.cols(); ++i)
    n.cloud->push_back(pcl::PointXYZ(static_cast<float>(n.points(0, i)), static_cast<float>(n.points(1, i)), 0.f));
  return n;
}

Eigen::Vector2d mean(const Eigen::Matrix2Xd& points, const pcl::Indices& indices) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto i : indices) sum += points.col(i);
  return sum / static_cast<double>(indices.size());
}

// Orthogonal regression: the line through the mean along the principal direction. Needs >= 2 distinct points.
Line2 fitLine(const Eigen::Matrix2Xd& points, const pcl::Indices& indices) {
  Line2 line;
  line.point = mean(points, indices);
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (const auto i : indices) {
    const Eigen::Vector2d q = points.col(i) - line.point;
    covariance += q * q.transpose();
  }
  line.direction = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(covariance).eigenvectors().col(1).normalized();
  return line;
}

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}


Eigen::Vector2d intersect(const Line2& a, const Line2& b, const std::string& what) {
  const double det = cross(a.direction, b.direction);
  if (std::abs(det) < 1e-6) throw ContourFitError(what + ": two neighbouring lines are parallel");
  const double t = cross(b.point - a.point, b.direction) / det;
  return a.point + t * a.direction;
}

// Fraction of equal bins of [0, 1] that hold at least one of the positions `t`: how much of a traced line (or the
// circle) has points. Bins are about a threshold wide, but at least 3 points per bin on average, so that
// sparse clouds are not penalised, and 4 to 200 of them.
double coverage(const std::vector<double>& t, double length, double threshold) {
  if (t.empty()) return 0.0;
  const double by_length = threshold > 0 ? length / threshold : 200.0;
  const int bins = static_cast<int>(std::clamp(std::min(by_length, t.size() / 3.0), 4.0, 200.0));
  std::vector<bool> filled(bins, false);
  for (const double x : t) filled[std::clamp(static_cast<int>(x * bins), 0, bins - 1)] = true;
  return static_cast<double>(std::count(filled.begin(), filled.end(), true)) / bins;
}

// Positions along the segment [a, b] (0 at a, 1 at b) of the given points.
std::vector<double> positionsAlong(const Eigen::Matrix2Xd& points, const pcl::Indices& indices, const Eigen::Vector2d& a,
                                   const Eigen::Vector2d& b) {
  std::vector<double> t;
  const Eigen::Vector2d ab = b - a;
  for (const auto i : indices) t.push_back(std::clamp((points.col(i) - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0));
  return t;
}

void checkCoverage(double value, double minimum, const std::string& what) {
  if (value < minimum)
    throw ContourFitError(what + " is only " + std::to_string(static_cast<int>(std::lround(100 * value))) +
                          " % covered by points (minimum " + std::to_string(static_cast<int>(std::lround(100 * minimum))) +
                          " %): the cloud does not look like this shape");
}

void checkIndices(const pcl::Indices& indices, Eigen::Index points) {
  if (!indices.empty() && static_cast<Eigen::Index>(indices.size()) != points)
    throw std::invalid_argument("contour fit: " + std::to_string(indices.size()) + " indices for " +
                                std::to_string(points) + " points");
}

pcl::Indices toCloudIndices(pcl::Indices columns, const pcl::Indices& indices) {
  if (indices.empty()) return columns;
  for (auto& i : columns) i = indices[i];
  return columns;
}

namespace {

// A traced line is a contiguous run of contacts. PCL's line model scores every point in a band around the line,
// so with a band comparable to a grid's pitch a diagonal that collects the crossings of all grid lines outscores a
// true line. This model scores only the longest run of band points whose gaps along the line are at most
// `max_gap`, and counts in it only the points that earlier lines have not explained; explained points still bridge
// the run, so a grid line cut by the bands of the lines crossing it stays one run.
class ContiguousLineModel : public pcl::SampleConsensusModelLine<pcl::PointXYZ> {
 public:
  using Base = pcl::SampleConsensusModelLine<pcl::PointXYZ>;
  /// Samples are drawn from `candidates` (the unexplained points); runs are measured over the whole cloud.
  ContiguousLineModel(const PointCloudConstPtr& cloud, const pcl::Indices& candidates,
                      const std::vector<bool>& explained, double max_gap)
      : Base(cloud, candidates), explained_(explained), max_gap_(max_gap) {
    model_name_ = "ContiguousLineModel";
  }

  /// The unexplained points of the longest run.
  void selectWithinDistance(const Eigen::VectorXf& coefficients, const double threshold,
                            pcl::Indices& inliers) override {
    inliers = longestRun(coefficients, threshold);
  }
  std::size_t countWithinDistance(const Eigen::VectorXf& coefficients, const double threshold) const override {
    return longestRun(coefficients, threshold).size();
  }
  /// Only lines within `max_angle` (radians) of `axis` are valid, like PCL's SampleConsensusModelParallelLine.
  void setAxis(const Eigen::Vector2d& axis, double max_angle) {
    axis_ = axis.normalized();
    min_cos_ = std::cos(max_angle);
  }

 private:
  // Thread-safe (RANSAC may call it concurrently): no member is written.
  pcl::Indices longestRun(const Eigen::VectorXf& c, double threshold) const {
    if (!isModelValid(c)) return {};
    const Eigen::Vector2d origin(c[0], c[1]);
    const Eigen::Vector2d direction = Eigen::Vector2d(c[3], c[4]).normalized();
    if (std::abs(direction.dot(axis_)) < min_cos_) return {};
    std::vector<std::pair<double, pcl::index_t>> band;
    for (std::size_t i = 0; i < input_->size(); ++i) {
      const Eigen::Vector2d q = Eigen::Vector2d((*input_)[i].x, (*input_)[i].y) - origin;
      if (std::abs(cross(direction, q)) <= threshold) band.emplace_back(direction.dot(q), static_cast<pcl::index_t>(i));
    }
    std::sort(band.begin(), band.end());
    std::size_t best_begin = 0, best_end = 0, best_count = 0, begin = 0, count = 0;
    for (std::size_t k = 0; k <= band.size(); ++k) {
      if (k == band.size() || (k > begin && band[k].first - band[k - 1].first > max_gap_)) {
        if (count > best_count) {
          best_begin = begin;
          best_end = k;
          best_count = count;
        }
        begin = k;
        count = 0;
      }
      if (k < band.size() && !explained_[band[k].second]) ++count;
    }
    pcl::Indices run;
    for (std::size_t k = best_begin; k < best_end; ++k)
      if (!explained_[band[k].second]) run.push_back(band[k].second);
    std::sort(run.begin(), run.end());
    return run;
  }

  const std::vector<bool>& explained_;
  double max_gap_;
  Eigen::Vector2d axis_ = Eigen::Vector2d::UnitX();
  double min_cos_ = 0.0;  // any direction
};

// Mean nearest-neighbour distance (PCL k-d tree): the scale of the gaps between consecutive contacts.
double meanNeighbourDistance(const Normalised& n) {
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(n.cloud);
  pcl::Indices neighbours(2);
  std::vector<float> squared(2);
  double sum = 0.0;
  for (std::size_t i = 0; i < n.cloud->size(); ++i) {
    if (tree.nearestKSearch((*n.cloud)[i], 2, neighbours, squared) == 2) sum += std::sqrt(squared[1]);
  }
  return sum / static_cast<double>(n.cloud->size());
}

}  // namespace

LineSearch::LineSearch(const Normalised& n, int max_iterations, double band)
    : n_(n), explained_(n.points.cols(), false), remaining_(n.points.cols()), band_(band),
      max_iterations_(max_iterations) {
  std::iota(remaining_.begin(), remaining_.end(), 0);
  max_gap_ = std::max(band, 6.0 * meanNeighbourDistance(n));
}

pcl::Indices LineSearch::next(Line2& line, const Eigen::Vector2d* axis, double max_angle) {
  if (remaining_.size() < 3) return {};
  auto model = pcl::make_shared<ContiguousLineModel>(n_.cloud, remaining_, explained_, max_gap_);
  if (axis) model->setAxis(*axis, max_angle);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, band_);
  ransac.setMaxIterations(max_iterations_);
  // Not finding a line is an expected outcome here (a grid hypothesis that does not fit). PCL logs it as an error;
  // the console is the application's (see pcl_haptic/common/pcl_console.h).
  if (!ransac.computeModel()) return {};
  pcl::Indices run;
  ransac.getInliers(run);
  if (run.size() < 3) return {};
  line = fitLine(n_.points, run);
  pcl::Indices members = band(line);
  for (int round = 0; round < 3 && members.size() >= 3; ++round) {
    line = fitLine(n_.points, members);
    pcl::Indices next = band(line);
    if (next == members) break;
    members.swap(next);
  }
  if (members.size() < 3) return {};
  for (const auto i : members) explained_[i] = true;
  remaining_.erase(std::remove_if(remaining_.begin(), remaining_.end(), [&](pcl::index_t i) { return explained_[i]; }),
                   remaining_.end());
  return members;
}

pcl::Indices LineSearch::band(const Line2& line) const {
  pcl::Indices out;
  for (const auto i : remaining_)
    if (std::abs(cross(line.direction, n_.points.col(i) - line.point)) <= band_) out.push_back(i);
  return out;
}

}  // namespace contour_detail

double defaultContourThreshold(const PlaneFitResult& plane) {
  const double extent = std::sqrt(plane.eigenvalues[1] + plane.eigenvalues[2]);
  return std::max(3.0 * plane.sigma, 0.01 * extent);
}

}  // namespace pcl_haptic
