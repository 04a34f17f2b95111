#include "contour_fit_detail.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace pcl_haptic {

using namespace contour_detail;

namespace {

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

GridContour fitGrid(const Eigen::Matrix2Xd& points, int rows, int cols, const ContourFitOptions& options,
                    const pcl::Indices& indices) {
  checkIndices(indices, points.cols());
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
  out.inliers = toCloudIndices(std::move(best_assignment.inliers), indices);
  return out;
}

}  // namespace pcl_haptic
