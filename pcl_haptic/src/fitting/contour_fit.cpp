#include "pcl_haptic/fitting/contour_fit.h"

#include "pcl_haptic/fitting/plane_fit.h"

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_circle.h>
#include <pcl/sample_consensus/sac_model_line.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace pcl_haptic {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
constexpr double kRadToDeg = 180.0 / M_PI;
// Vertices moving less than this (normalised units) end the assignment / refit rounds.
constexpr double kConverged = 1e-12;

// The points centred and scaled to unit RMS radius, also as a (u, v, 0) cloud for PCL's SAC models, which work in
// float: normalising keeps their precision independent of the cloud's units and position.
struct Normalised {
  Eigen::Matrix2Xd points;
  Cloud::Ptr cloud;
  Eigen::Vector2d offset;
  double scale = 1.0;
  double threshold = 0.0;

  Eigen::Vector2d restore(const Eigen::Vector2d& p) const { return p * scale + offset; }
};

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

struct Line2 {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  Eigen::Vector2d normal() const { return {-direction.y(), direction.x()}; }
};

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

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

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

// Lines found one after the other; each line explains the points in its band, which later searches no longer
// count (they still bridge runs, see ContiguousLineModel).
class LineSearch {
 public:
  /// `band`: half-width of the search band (normalised units).
  LineSearch(const Normalised& n, int max_iterations, double band)
      : n_(n), explained_(n.points.cols(), false), remaining_(n.points.cols()), band_(band),
        max_iterations_(max_iterations) {
    std::iota(remaining_.begin(), remaining_.end(), 0);
    max_gap_ = std::max(band, 6.0 * meanNeighbourDistance(n));
  }

  /// The next line (within max_angle of axis, if given): RANSAC with the contiguous-run model, then orthogonal
  /// regression on every unexplained point in its band (the run may be one piece of a line that earlier lines
  /// cut into pieces). Returns its band (empty when no line with at least 3 points is found).
  pcl::Indices next(Line2& line, const Eigen::Vector2d* axis = nullptr, double max_angle = M_PI) {
    if (remaining_.size() < 3) return {};
    auto model = pcl::make_shared<ContiguousLineModel>(n_.cloud, remaining_, explained_, max_gap_);
    if (axis) model->setAxis(*axis, max_angle);
    pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, band_);
    ransac.setMaxIterations(max_iterations_);
    // Not finding a line is an expected outcome here (a grid hypothesis that does not fit): keep PCL quiet.
    const auto verbosity = pcl::console::getVerbosityLevel();
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    const bool found = ransac.computeModel();
    pcl::console::setVerbosityLevel(verbosity);
    if (!found) return {};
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

 private:
  pcl::Indices band(const Line2& line) const {
    pcl::Indices out;
    for (const auto i : remaining_)
      if (std::abs(cross(line.direction, n_.points.col(i) - line.point)) <= band_) out.push_back(i);
    return out;
  }

  const Normalised& n_;
  std::vector<bool> explained_;
  pcl::Indices remaining_;
  double band_;
  double max_gap_ = 0.0;
  int max_iterations_;
};

// ---- polygon ----

std::vector<Eigen::Vector2d> polygonVertices(const std::vector<Line2>& sides) {
  const std::size_t k = sides.size();
  std::vector<Eigen::Vector2d> vertices(k);
  // Vertex i starts side i: the intersection of sides i-1 and i.
  for (std::size_t i = 0; i < k; ++i) vertices[i] = intersect(sides[(i + k - 1) % k], sides[i], "polygon");
  return vertices;
}

struct SideAssignment {
  std::vector<int> side_of;  // nearest side within the threshold, -1: none
  double residual = 0.0;     // sum of the squared distances of the assigned points
  double cost = 0.0;         // truncated quadratic (MSAC): residual + threshold^2 per unassigned point
};

SideAssignment assignToSides(const Normalised& n, const std::vector<Eigen::Vector2d>& vertices) {
  const std::size_t k = vertices.size();
  SideAssignment a;
  std::vector<int>& side_of = a.side_of;
  side_of.assign(n.points.cols(), -1);
  for (Eigen::Index p = 0; p < n.points.cols(); ++p) {
    double best = n.threshold;
    for (std::size_t s = 0; s < k; ++s) {
      const double dist = segmentDistance(n.points.col(p), vertices[s], vertices[(s + 1) % k]);
      if (dist <= best) {
        best = dist;
        side_of[p] = static_cast<int>(s);
      }
    }
    if (side_of[p] >= 0) a.residual += best * best;
  }
  const auto unassigned = std::count(side_of.begin(), side_of.end(), -1);
  a.cost = a.residual + static_cast<double>(unassigned) * n.threshold * n.threshold;
  return a;
}

// Alternate assignment and refit while the truncated quadratic cost decreases. With sides clipped at the vertices
// the alternation can cycle; stopping at the first non-decrease keeps the lowest-cost state, which does not depend
// on where the cycle was entered (and so not on the input's frame).
SideAssignment refinePolygon(const Normalised& n, int rounds, std::vector<Eigen::Vector2d>& vertices) {
  const int sides = static_cast<int>(vertices.size());
  SideAssignment assignment = assignToSides(n, vertices);
  for (int round = 0; round < rounds; ++round) {
    std::vector<Line2> lines(sides);
    for (int s = 0; s < sides; ++s) {
      pcl::Indices on_side;
      for (Eigen::Index p = 0; p < n.points.cols(); ++p)
        if (assignment.side_of[p] == s) on_side.push_back(static_cast<pcl::index_t>(p));
      if (on_side.size() >= 2)
        lines[s] = fitLine(n.points, on_side);
      else
        lines[s] = {vertices[s], (vertices[(s + 1) % sides] - vertices[s]).normalized()};
    }
    const std::vector<Eigen::Vector2d> next = polygonVertices(lines);
    SideAssignment next_assignment = assignToSides(n, next);
    if (!(next_assignment.cost < assignment.cost - kConverged)) break;
    vertices = next;
    assignment = std::move(next_assignment);
  }
  return assignment;
}

// 1.4826 x the median distance of the assigned points to their side: the in-plane noise, robust to the clutter.
double robustSigma(const Normalised& n, const std::vector<Eigen::Vector2d>& vertices, const SideAssignment& a) {
  std::vector<double> distances;
  const std::size_t k = vertices.size();
  for (Eigen::Index p = 0; p < n.points.cols(); ++p)
    if (a.side_of[p] >= 0)
      distances.push_back(segmentDistance(n.points.col(p), vertices[a.side_of[p]], vertices[(a.side_of[p] + 1) % k]));
  if (distances.empty()) return 0.0;
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  return 1.4826 * distances[distances.size() / 2];
}

}  // namespace

CircleContour fitCircle(const Eigen::Matrix2Xd& points, const ContourFitOptions& options) {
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
  out.inliers = std::move(inliers);
  return out;
}

PolygonContour fitPolygon(const Eigen::Matrix2Xd& points, int sides, const ContourFitOptions& options) {
  if (sides < 3) throw ContourFitError("polygon: needs at least 3 sides, got " + std::to_string(sides));
  const Normalised n = normalise(points, options, 3 * sides, "polygon");
  std::vector<Line2> lines;
  std::vector<pcl::Indices> members;
  LineSearch search(n, options.max_iterations, n.threshold);
  for (int k = 0; k < sides; ++k) {
    Line2 line;
    members.push_back(search.next(line));
    if (members.back().empty())
      throw ContourFitError("polygon: found only " + std::to_string(k) + " of the " + std::to_string(sides) +
                            " sides (is the threshold too small or the shape different?)");
    lines.push_back(line);
  }

  // Order the sides by the angle of their inliers' centre around the polygon's centre (convex polygons).
  std::vector<Eigen::Vector2d> centres;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& m : members) {
    centres.push_back(mean(n.points, m));
    centre += centres.back() / static_cast<double>(sides);
  }
  std::vector<int> order(sides);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const Eigen::Vector2d da = centres[a] - centre, db = centres[b] - centre;
    return std::atan2(da.y(), da.x()) < std::atan2(db.y(), db.x());
  });
  std::vector<Line2> ordered;
  for (const int i : order) ordered.push_back(lines[i]);

  std::vector<Eigen::Vector2d> vertices = polygonVertices(ordered);
  SideAssignment assignment = refinePolygon(n, options.refine_iterations, vertices);
  // The default threshold comes from the plane's sigma and admits clutter near the sides, which pulls them. Once the
  // sides are found, the in-plane noise is known from their residuals: refine again within 3 robust sigmas of it.
  Normalised tight = n;
  tight.threshold = std::clamp(3.0 * robustSigma(n, vertices, assignment), n.threshold / 4, n.threshold);
  if (tight.threshold < n.threshold) {
    std::vector<Eigen::Vector2d> tight_vertices = vertices;
    SideAssignment tight_assignment = refinePolygon(tight, options.refine_iterations, tight_vertices);
    if (std::count(tight_assignment.side_of.begin(), tight_assignment.side_of.end(), -1) < n.points.cols()) {
      vertices = tight_vertices;
      assignment = std::move(tight_assignment);
    }
  }
  const std::vector<int>& side_of = assignment.side_of;
  const double residual = assignment.residual;

  PolygonContour out;
  out.coverage = 1.0;
  for (int s = 0; s < sides; ++s) {
    pcl::Indices on_side;
    for (Eigen::Index p = 0; p < n.points.cols(); ++p)
      if (side_of[p] == s) on_side.push_back(static_cast<pcl::index_t>(p));
    const Eigen::Vector2d& a = vertices[s];
    const Eigen::Vector2d& b = vertices[(s + 1) % sides];
    out.coverage = std::min(out.coverage, coverage(positionsAlong(n.points, on_side, a, b), (b - a).norm(), n.threshold));
  }
  checkCoverage(out.coverage, options.min_coverage, "polygon: a side");
  double area2 = 0.0;
  for (int s = 0; s < sides; ++s) area2 += cross(vertices[s], vertices[(s + 1) % sides]);
  if (area2 < 0) std::reverse(vertices.begin(), vertices.end());
  for (int s = 0; s < sides; ++s) {
    const Eigen::Vector2d& prev = vertices[(s + sides - 1) % sides];
    const Eigen::Vector2d& here = vertices[s];
    const Eigen::Vector2d& next = vertices[(s + 1) % sides];
    out.vertices.push_back(n.restore(here));
    out.side_lengths.push_back((next - here).norm() * n.scale);
    const Eigen::Vector2d a = prev - here, b = next - here;
    out.interior_angles_deg.push_back(std::atan2(std::abs(cross(a, b)), a.dot(b)) * kRadToDeg);
  }
  for (Eigen::Index p = 0; p < n.points.cols(); ++p)
    if (side_of[p] >= 0) out.inliers.push_back(static_cast<pcl::index_t>(p));
  if (out.inliers.empty()) throw ContourFitError("polygon: no point lies within the threshold of the polygon");
  out.rms = std::sqrt(residual / static_cast<double>(out.inliers.size())) * n.scale;
  return out;
}

namespace {

// ---- grid ----

struct Family {
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  std::vector<double> offsets;  // along the family normal, ascending
  Eigen::Vector2d normal() const { return {-direction.y(), direction.x()}; }
  Line2 line(std::size_t j) const { return {offsets[j] * normal(), direction}; }
};

// A family of parallel lines from the points of each line: common direction from the pooled within-line
// covariance, then each line's mean offset.
void fitFamily(const Eigen::Matrix2Xd& points, const std::vector<pcl::Indices>& per_line, Family& family) {
  Eigen::Matrix2d pooled = Eigen::Matrix2d::Zero();
  std::vector<Eigen::Vector2d> means(per_line.size(), Eigen::Vector2d::Zero());
  for (std::size_t j = 0; j < per_line.size(); ++j) {
    if (per_line[j].size() < 2) continue;
    means[j] = mean(points, per_line[j]);
    for (const auto i : per_line[j]) {
      const Eigen::Vector2d q = points.col(i) - means[j];
      pooled += q * q.transpose();
    }
  }
  Eigen::Vector2d direction = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(pooled).eigenvectors().col(1);
  if (direction.dot(family.direction) < 0) direction = -direction;  // keep the sign, so offsets stay ordered
  family.direction = direction.normalized();
  const Eigen::Vector2d normal = family.normal();
  for (std::size_t j = 0; j < per_line.size(); ++j)
    if (per_line[j].size() >= 2) family.offsets[j] = normal.dot(means[j]);
}

struct GridAssignment {
  std::array<std::vector<pcl::Indices>, 2> per_line;
  double residual = 0.0;  // sum of the squared distances of the assigned points
  double cost = 0.0;      // truncated quadratic (MSAC): residual + threshold^2 per unassigned point
  pcl::Indices inliers;
};

// Each point to the nearest grid line segment (lines clipped to the outer lines of the other family, plus the
// threshold).
GridAssignment assignToGrid(const Normalised& n, const std::array<Family, 2>& families) {
  GridAssignment a;
  std::array<std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>, 2> segments;
  for (int f = 0; f < 2; ++f) {
    const Family& other = families[1 - f];
    a.per_line[f].resize(families[f].offsets.size());
    for (std::size_t j = 0; j < families[f].offsets.size(); ++j) {
      const Line2 line = families[f].line(j);
      // Extended by the threshold: points that noise pushed past a line's end belong to that line, not to the
      // outer line of the other family (which they would pull outwards, biasing the pitch up).
      const Eigen::Vector2d a = intersect(line, other.line(0), "grid");
      const Eigen::Vector2d b = intersect(line, other.line(other.offsets.size() - 1), "grid");
      const Eigen::Vector2d along = (b - a).normalized() * n.threshold;
      segments[f].emplace_back(a - along, b + along);
    }
  }
  for (Eigen::Index p = 0; p < n.points.cols(); ++p) {
    double best = n.threshold;
    int best_f = -1;
    std::size_t best_j = 0;
    for (int f = 0; f < 2; ++f)
      for (std::size_t j = 0; j < segments[f].size(); ++j) {
        const double dist = segmentDistance(n.points.col(p), segments[f][j].first, segments[f][j].second);
        if (dist <= best) {
          best = dist;
          best_f = f;
          best_j = j;
        }
      }
    if (best_f < 0) continue;
    a.per_line[best_f][best_j].push_back(static_cast<pcl::index_t>(p));
    a.inliers.push_back(static_cast<pcl::index_t>(p));
    a.residual += best * best;
  }
  a.cost = a.residual + static_cast<double>(n.points.cols() - a.inliers.size()) * n.threshold * n.threshold;
  return a;
}

void sortOffsets(Family& family, std::vector<pcl::Indices>& per_line) {
  std::vector<std::size_t> order(family.offsets.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return family.offsets[a] < family.offsets[b]; });
  std::vector<double> offsets;
  std::vector<pcl::Indices> lines;
  for (const auto j : order) {
    offsets.push_back(family.offsets[j]);
    lines.push_back(std::move(per_line[j]));
  }
  family.offsets = std::move(offsets);
  per_line = std::move(lines);
}

// Least-squares spacing of equally spaced lines: slope of offset against line number.
double leastSquaresPitch(const std::vector<double>& offsets) {
  const double m = static_cast<double>(offsets.size());
  const double mean_j = (m - 1) / 2, mean_o = std::accumulate(offsets.begin(), offsets.end(), 0.0) / m;
  double num = 0.0, den = 0.0;
  for (std::size_t j = 0; j < offsets.size(); ++j) {
    num += (j - mean_j) * (offsets[j] - mean_o);
    den += (j - mean_j) * (j - mean_j);
  }
  return num / den;
}

// The second family may deviate this much from the perpendicular of the first: grids skewed by less than 20 degrees.
constexpr double kCrossFamilyAngle = 20.0 * M_PI / 180.0;

// Offsets of the `count` strongest lines along `direction`: peaks of the points' offsets along its normal. Each peak
// is the densest window of one threshold's width (the other family spreads evenly across it), recentred on its
// points' mean; windows within one threshold of an earlier peak are skipped (the threshold is below half the pitch).
bool familyOffsets(const Normalised& n, const Eigen::Vector2d& direction, int count, std::vector<double>& offsets) {
  const Eigen::Vector2d normal(-direction.y(), direction.x());
  std::vector<double> x(n.points.cols());
  for (Eigen::Index i = 0; i < n.points.cols(); ++i) x[i] = normal.dot(n.points.col(i));
  std::sort(x.begin(), x.end());
  const double half = n.threshold / 2;
  auto window = [&](double centre) {
    return std::make_pair(std::lower_bound(x.begin(), x.end(), centre - half),
                          std::upper_bound(x.begin(), x.end(), centre + half));
  };
  offsets.clear();
  for (int k = 0; k < count; ++k) {
    std::ptrdiff_t best = 0;
    double best_centre = 0.0;
    for (const double centre : x) {
      const bool taken = std::any_of(offsets.begin(), offsets.end(),
                                     [&](double o) { return std::abs(o - centre) < n.threshold; });
      if (taken) continue;
      const auto [begin, end] = window(centre);
      if (end - begin > best) {
        best = end - begin;
        best_centre = centre;
      }
    }
    if (best < 3) return false;
    for (int round = 0; round < 2; ++round) {
      const auto [begin, end] = window(best_centre);
      best_centre = std::accumulate(begin, end, 0.0) / static_cast<double>(end - begin);
    }
    offsets.push_back(best_centre);
  }
  std::sort(offsets.begin(), offsets.end());
  return true;
}

// Directions from the best line and the best line about perpendicular to it (ContiguousLineModel, so diagonals
// lose), then counts[0] and counts[1] line offsets for the two families.
bool findGridLines(const Normalised& n, const std::array<int, 2>& counts, int max_iterations,
                   std::array<Family, 2>& families) {
  // The search band is half the inlier threshold: at a third of the pitch, a full-threshold band lets the
  // diagonals' pieces join up (the threshold covers ~3 sigma of the noise, half of it still ~1.5 sigma or more).
  const double band = n.threshold / 2;
  Line2 first, second;
  if (LineSearch(n, max_iterations, band).next(first).empty()) return false;
  const Eigen::Vector2d across(-first.direction.y(), first.direction.x());
  if (LineSearch(n, max_iterations, band).next(second, &across, kCrossFamilyAngle).empty()) return false;
  families[0].direction = first.direction;
  families[1].direction = second.direction;
  return familyOffsets(n, families[0].direction, counts[0], families[0].offsets) &&
         familyOffsets(n, families[1].direction, counts[1], families[1].offsets);
}

// Alternately assigns every point to its nearest grid line segment and refits both families, while the truncated
// quadratic cost decreases (see fitPolygon: the first non-decrease ends it, so cycles cannot make it frame-dependent).
GridAssignment refineGrid(const Normalised& n, int rounds, std::array<Family, 2>& families) {
  GridAssignment assignment = assignToGrid(n, families);
  for (int round = 0; round < rounds; ++round) {
    std::array<Family, 2> next = families;
    for (int f = 0; f < 2; ++f) {
      fitFamily(n.points, assignment.per_line[f], next[f]);
      std::vector<pcl::Indices> per_line = assignment.per_line[f];
      sortOffsets(next[f], per_line);
    }
    GridAssignment next_assignment = assignToGrid(n, next);
    if (!(next_assignment.cost < assignment.cost - kConverged)) break;
    families = next;
    assignment = std::move(next_assignment);
  }
  return assignment;
}

}  // namespace

GridContour fitGrid(const Eigen::Matrix2Xd& points, int rows, int cols, const ContourFitOptions& options) {
  if (rows < 1 || cols < 1) throw ContourFitError("grid: needs at least 1 x 1 cells");
  const Normalised n = normalise(points, options, 3 * (rows + cols + 2), "grid");

  // Which family the best line belongs to is unknown when rows != cols: try both, keep the grid of lower cost.
  std::vector<std::array<int, 2>> hypotheses{{rows + 1, cols + 1}};
  if (rows != cols) hypotheses.push_back({cols + 1, rows + 1});
  bool found = false;
  std::array<Family, 2> best;
  GridAssignment best_assignment;
  for (const auto& counts : hypotheses) {
    std::array<Family, 2> families;
    if (!findGridLines(n, counts, options.max_iterations, families)) continue;
    // Family 0 holds the R+1 row lines; for a square grid, the family closer to the u axis.
    const bool swap_families = rows != cols ? counts[0] != rows + 1
                                            : std::abs(families[1].direction.x()) > std::abs(families[0].direction.x());
    if (swap_families) std::swap(families[0], families[1]);
    const GridAssignment assignment = refineGrid(n, options.refine_iterations, families);
    if (!found || assignment.cost < best_assignment.cost) {
      found = true;
      best = families;
      best_assignment = assignment;
    }
  }
  if (!found)
    throw ContourFitError("grid: could not find " + std::to_string(rows + 1) + " and " + std::to_string(cols + 1) +
                          " parallel lines (is the threshold too small, or above half the pitch?)");
  if (best_assignment.inliers.empty()) throw ContourFitError("grid: no point lies within the threshold of the grid");

  GridContour out;
  out.rows = rows;
  out.cols = cols;
  for (int f = 0; f < 2; ++f) {
    // Offsets are relative to the normalised origin: restore them about the input's origin.
    const Eigen::Vector2d normal = best[f].normal();
    out.directions[f] = best[f].direction;
    for (const double o : best[f].offsets) out.offsets[f].push_back(o * n.scale + normal.dot(n.offset));
    for (std::size_t j = 1; j < out.offsets[f].size(); ++j)
      out.spacings[f].push_back(out.offsets[f][j] - out.offsets[f][j - 1]);
    out.pitch[f] = leastSquaresPitch(best[f].offsets) * n.scale;
  }
  out.angle_deg = std::acos(std::min(1.0, std::abs(best[0].direction.dot(best[1].direction)))) * kRadToDeg;
  const std::size_t last0 = best[0].offsets.size() - 1, last1 = best[1].offsets.size() - 1;
  out.corners = {n.restore(intersect(best[0].line(0), best[1].line(0), "grid")),
                 n.restore(intersect(best[0].line(0), best[1].line(last1), "grid")),
                 n.restore(intersect(best[0].line(last0), best[1].line(last1), "grid")),
                 n.restore(intersect(best[0].line(last0), best[1].line(0), "grid"))};
  out.rms = std::sqrt(best_assignment.residual / static_cast<double>(best_assignment.inliers.size())) * n.scale;
  out.coverage = 1.0;
  for (int f = 0; f < 2; ++f) {
    const Family& other = best[1 - f];
    for (std::size_t j = 0; j < best[f].offsets.size(); ++j) {
      const Eigen::Vector2d a = intersect(best[f].line(j), other.line(0), "grid");
      const Eigen::Vector2d b = intersect(best[f].line(j), other.line(other.offsets.size() - 1), "grid");
      out.coverage = std::min(out.coverage, coverage(positionsAlong(n.points, best_assignment.per_line[f][j], a, b),
                                                     (b - a).norm(), n.threshold));
    }
  }
  checkCoverage(out.coverage, options.min_coverage, "grid: a grid line");
  out.inliers = std::move(best_assignment.inliers);
  return out;
}

double defaultContourThreshold(const PlaneFitResult& plane) {
  const double extent = std::sqrt(plane.eigenvalues[1] + plane.eigenvalues[2]);
  return std::max(3.0 * plane.sigma, 0.01 * extent);
}

}  // namespace pcl_haptic
