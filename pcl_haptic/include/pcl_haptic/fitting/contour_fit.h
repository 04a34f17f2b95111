/*
 * 2D contour primitives fitted to in-plane coordinates (u, v) of a contact cloud (see PlaneFitResult::toPlane),
 * robustly: PCL's sample consensus models on the (u, v, 0) points find the primitive among clutter, then a
 * least-squares refinement on the inliers gives the measured lengths and angles.
 *
 *   circle   SampleConsensusModelCircle2D + RANSAC, refined by the model's Levenberg-Marquardt (geometric) fit.
 *   polygon  K sides found one after another by RANSAC with a contiguous-run line model (a subclass of PCL's
 *            SampleConsensusModelLine that scores the longest gap-free run of band points), each refined by
 *            orthogonal regression; ordered by angle around their centre, neighbours intersected. Then each point is
 *            assigned to its nearest side (within the threshold) and the sides refitted while the truncated
 *            quadratic (MSAC) cost decreases, once more within 3 robust sigma of the residuals. Convex polygons.
 *   grid     R x C cells = R+1 and C+1 lines. Directions from the best contiguous line and the best one within 20 deg
 *            of its perpendicular; each family's offsets are the densest windows of the points' offsets along its
 *            normal. Then points are assigned to the nearest grid line segment and the families refitted (common
 *            direction, one offset per line) while the MSAC cost decreases; the pitch is the least-squares spacing.
 *            The threshold must be below half the pitch.
 *
 * Every fit must cover its shape: each side / grid line / the circle needs points along at least min_coverage of
 * its length, otherwise ContourFitError (a cloud that is not that shape is refused, not fitted wrongly).
 *
 * Coordinates are normalised internally (centred, unit RMS radius), so results are scale- and frame-invariant; the
 * threshold (inlier distance to the contour) is in the units of the points. Failures throw ContourFitError.
 */
#pragma once

#include "pcl_haptic/common/exceptions.h"

#include <pcl/types.h>

#include <Eigen/Core>

#include <array>
#include <vector>

namespace pcl_haptic {

struct PlaneFitResult;

struct ContourFitOptions {
  double threshold = 0.0;       ///< inlier distance to the contour (point units); must be > 0
  int max_iterations = 5000;    ///< RANSAC iterations per primitive (PCL stops earlier at probability 0.99)
  int refine_iterations = 50;   ///< assignment / refit rounds for polygons and grids (at most)
  /// Every traced line (polygon side, grid line) or the circle must have points along at least this fraction of its
  /// length (see `coverage` in the results); below it the fit is refused: the cloud is not that shape.
  double min_coverage = 0.5;
};

struct CircleContour {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double rms = 0.0;      ///< RMS of the inliers' radial residuals |p - c| - r
  double coverage = 0.0; ///< fraction of the circle's angle bins holding inliers
  pcl::Indices inliers;  ///< cloud indices of the points within the threshold of the circle (see fitCircle)
};

struct PolygonContour {
  std::vector<Eigen::Vector2d> vertices;     ///< counter-clockwise in (u, v)
  std::vector<double> side_lengths;          ///< side i joins vertex i and vertex i+1
  std::vector<double> interior_angles_deg;   ///< at vertex i, degrees
  double rms = 0.0;                          ///< RMS distance of the inliers to their side
  double coverage = 0.0;                     ///< smallest fraction of a side's length bins holding its points
  pcl::Indices inliers;
};

struct GridContour {
  int rows = 0, cols = 0;
  /// Family 0: the R+1 lines between rows; family 1: the C+1 lines between columns. For R == C, family 0 is the one
  /// whose lines are closer to the u axis.
  std::array<Eigen::Vector2d, 2> directions;  ///< unit direction of each family's lines
  std::array<double, 2> pitch{{0.0, 0.0}};    ///< least-squares spacing of each family's lines
  std::array<std::vector<double>, 2> offsets; ///< each line's offset along its family normal, ascending
  std::array<std::vector<double>, 2> spacings;///< consecutive differences of `offsets`
  double angle_deg = 0.0;                     ///< angle between the two families, in (0, 90]
  std::array<Eigen::Vector2d, 4> corners;     ///< intersections of the outer lines
  double rms = 0.0;                           ///< RMS distance of the inliers to their grid line
  double coverage = 0.0;                      ///< smallest fraction of a grid line's length bins holding its points
  pcl::Indices inliers;
};

/// The fits of in-plane points (columns of `points`, e.g. inPlaneCoordinates(cloud, plane.inliers, plane)).
/// `indices` are the cloud indices of the columns (the indices the coordinates were taken at, e.g. plane.inliers);
/// the results' inliers are those cloud indices, ascending like the columns. Empty `indices`: column k is index k.
CircleContour fitCircle(const Eigen::Matrix2Xd& points, const ContourFitOptions& options,
                        const pcl::Indices& indices = {});
PolygonContour fitPolygon(const Eigen::Matrix2Xd& points, int sides, const ContourFitOptions& options,
                          const pcl::Indices& indices = {});
GridContour fitGrid(const Eigen::Matrix2Xd& points, int rows, int cols, const ContourFitOptions& options,
                    const pcl::Indices& indices = {});

/// The threshold used when none is given: 3 sigma of the plane fit (contact noise is about isotropic), at least
/// 1 % of the in-plane extent sqrt(lambda1 + lambda2) so that noise-free clouds work too.
double defaultContourThreshold(const PlaneFitResult& plane);

}  // namespace pcl_haptic
