// Internal to the contour fits (not installed): normalised coordinates, 2D lines, coverage, and the line search
// with the contiguous-run RANSAC model shared by the polygon and grid fits.
#pragma once

#include "pcl_haptic/fitting/contour_fit.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cmath>
#include <string>
#include <vector>

namespace pcl_haptic {
namespace contour_detail {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
constexpr double kRadToDeg = 180.0 / M_PI;
// Cost decreases smaller than this (normalised units) end the assignment / refit rounds.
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

/// Checks the input (count, finite, threshold > 0, not coincident) and normalises it; `what` prefixes errors.
Normalised normalise(const Eigen::Matrix2Xd& points, const ContourFitOptions& options, Eigen::Index min_points,
                     const std::string& what);

struct Line2 {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  Eigen::Vector2d normal() const { return {-direction.y(), direction.x()}; }
};

inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
Eigen::Vector2d mean(const Eigen::Matrix2Xd& points, const pcl::Indices& indices);
/// Orthogonal regression: the line through the mean along the principal direction. Needs >= 2 distinct points.
Line2 fitLine(const Eigen::Matrix2Xd& points, const pcl::Indices& indices);
double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b);
/// Throws ContourFitError (prefixed by `what`) for (nearly) parallel lines.
Eigen::Vector2d intersect(const Line2& a, const Line2& b, const std::string& what);

double coverage(const std::vector<double>& t, double length, double threshold);
std::vector<double> positionsAlong(const Eigen::Matrix2Xd& points, const pcl::Indices& indices, const Eigen::Vector2d& a,
                                   const Eigen::Vector2d& b);
void checkCoverage(double value, double minimum, const std::string& what);

/// Throws std::invalid_argument when `indices` is given (not empty) with another size than the points.
void checkIndices(const pcl::Indices& indices, Eigen::Index points);
/// Column positions -> cloud indices (`indices[column]`; the column itself when `indices` is empty).
pcl::Indices toCloudIndices(pcl::Indices columns, const pcl::Indices& indices);

/// Moves the polygon's vertices to the maximum of the likelihood of "points uniform along the perimeter + isotropic
/// Gaussian noise of `sigma`, over a background as dense as a point `truncation` sigmas off a side" (Ceres, L-BFGS).
/// Leaves the vertices unchanged when sigma is (nearly) 0, the solver fails or a vertex would move by more than
/// max_move. Points, sigma and max_move in the same (normalised) units.
void refinePolygonLikelihood(const Eigen::Matrix2Xd& points, double sigma, double truncation, double max_move,
                             std::vector<Eigen::Vector2d>& vertices);

// Lines found one after the other; each line explains the points in its band, which later searches no longer
// count (they still bridge runs, see ContiguousLineModel in contour_fit_lines.cpp).
class LineSearch {
 public:
  /// `band`: half-width of the search band (normalised units).
  LineSearch(const Normalised& n, int max_iterations, double band);

  /// The next line (within max_angle of axis, if given): RANSAC with the contiguous-run model, then orthogonal
  /// regression on every unexplained point in its band (the run may be one piece of a line that earlier lines
  /// cut into pieces). Returns its band (empty when no line with at least 3 points is found).
  pcl::Indices next(Line2& line, const Eigen::Vector2d* axis = nullptr, double max_angle = M_PI);

 private:
  pcl::Indices band(const Line2& line) const;

  const Normalised& n_;
  std::vector<bool> explained_;
  pcl::Indices remaining_;
  double band_;
  double max_gap_ = 0.0;
  int max_iterations_;
};

}  // namespace contour_detail
}  // namespace pcl_haptic
