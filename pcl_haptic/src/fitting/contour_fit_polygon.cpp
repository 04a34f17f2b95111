#include "contour_fit_detail.h"
#include "robust_statistics.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace pcl_haptic {

using namespace contour_detail;

namespace {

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
  return detail::robustSigma(distances);
}

}  // namespace

PolygonContour fitPolygon(const Eigen::Matrix2Xd& points, int sides, const ContourFitOptions& options,
                          const pcl::Indices& indices) {
  checkIndices(indices, points.cols());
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
  // The nearest-side assignment is biased near the vertices (a side claims the neighbour's points that noise moved
  // towards it and loses its own): the legs of the paper's triangle came out 0.4 mm long at 3 mm of noise. The
  // likelihood of the whole outline has no assignment, so polish the vertices with it, at the noise found above.
  refinePolygonLikelihood(n.points, robustSigma(n, vertices, assignment), 3.0, n.threshold, vertices);
  assignment = assignToSides(tight, vertices);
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
  out.inliers = toCloudIndices(std::move(out.inliers), indices);
  return out;
}

}  // namespace pcl_haptic
