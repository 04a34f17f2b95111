/*
 * Fit quality: whether a fit that succeeded can be trusted. A robust fitter returns *some* model for almost any
 * cloud -- a volume of random points, an object 1 m above the table it was told it stands on, a whole room scan --
 * and its own numbers (rms over the inliers, the inlier count) look fine because the automatic threshold grew with
 * the garbage. These checks compare the fit with the data on scale-free criteria and say, in words, what is wrong.
 *
 *   const pcl_haptic::FitQuality q = pcl_haptic::assessSuperquadricFit(points, fit, options.support_plane);
 *   if (!q.ok) for (const auto& why : q.reasons) std::cerr << "warning: " << why << '\n';
 *
 * Every limit below is a named constant with the measurement behind it (docs/superquadric_fitting.md and
 * docs/plane.md, "Fit quality"): on the benchmarks' good fits none of them trips, so a reason is a real warning.
 * The assessment never changes a fit; it only reads it.
 */
#pragma once

#include "pcl_haptic/fitting/contour_fit.h"
#include "pcl_haptic/fitting/plane_fit.h"
#include "pcl_haptic/fitting/superquadric_fit.h"

#include <pcl/point_cloud.h>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace pcl_haptic {

/// The verdict on one fit: ok, or the reasons (one sentence each, lengths in cloud units) why not.
struct FitQuality {
  bool ok = true;
  std::vector<std::string> reasons;

  /// Records a reason and clears ok.
  void fail(std::string reason);
};

namespace fit_quality {

// ---- superquadric (ratios are scale free; "size" = the model's mean semi-axis, the benchmark's noise unit) ----
/// Fewest inliers / points: the model must explain most of the cloud. The benchmark's clouds carry 20 % added
/// outliers; its successful fits keep at least 0.825 of the points.
constexpr double kMinInlierFraction = 0.5;
/// Largest rms / size. The benchmark's successful fits (2 % noise): at most 0.090; points uniform in a box: 0.31.
constexpr double kMaxRelativeRms = 0.15;
/// Largest inlier threshold / size. The automatic threshold (3 robust sigma) of the benchmark's successful fits:
/// at most 0.335; points uniform in a box: 1.03.
constexpr double kMaxRelativeThreshold = 0.5;
/// An inlier is "inside" when it lies at less than this fraction of the way from the centre to the surface (along
/// the ray through it): a point on the surface has 1.
constexpr double kInsideRatio = 0.7;
/// Largest fraction of the inliers inside the model. The benchmark's successful robust fits: at most 0.003 (the
/// baseline, which keeps every outlier as an inlier: 0.067); points uniform in a box: 0.096.
constexpr double kMaxInsideFraction = 0.05;
/// Largest gap between the support plane and the nearest inlier, relative to the inliers' height above it. The
/// benchmark's bottom-cut views (25 % of the height never touched) have at most 0.42; a 5 cm object 1 m above its
/// table 20.
constexpr double kMaxSupportGapRatio = 1.0;
/// Largest fraction of the inliers below the support plane (farther than the threshold): a plane on the wrong side
/// or through the object. Good fits: 0.
constexpr double kMaxBelowPlaneFraction = 0.1;
/// Largest model half-extent / data half-extent (along the model axes, the largest of the three): a model much
/// larger than the points it explains extrapolates. The benchmark's successful fits, partial views included: at
/// most 3.09; the 1 m wedge under a 5 cm object: 38.
constexpr double kMaxModelToDataRatio = 5.0;
/// With a range sensor (an organised scan): largest fraction of the inliers on faces of the model turned away from
/// the sensor. A sensor cannot see an object's far side through it; a scan of the surroundings fitted by one model
/// (a room: floor and walls seen from inside) lies on its inner faces.
constexpr double kMaxBackFacingFraction = 0.25;

// ---- plane ----
/// Largest sigma / in-plane extent sqrt(lambda1 + lambda2). The paper's shapes (bench_plane_contours): at most
/// 0.097; points uniform in a cube: about 0.7.
constexpr double kMaxPlaneSigmaRatio = 0.25;
/// Smallest flatness 1 - lambda0 / lambda1 (the normal is meaningless when the spread across the plane is
/// comparable to the smaller in-plane spread). The paper's shapes: at least 0.977; a cube: about 0.
constexpr double kMinFlatness = 0.8;
/// With RANSAC: fewest inliers / points. The benchmark's 10 % outliers leave at least 0.90.
constexpr double kMinPlaneInlierFraction = 0.5;

// ---- contours (circle, polygon, grid) ----
/// Largest contour rms / the primitive's size (radius, shortest side, smallest pitch): a gross check. The paper's
/// shapes (bench_plane_contours): at most 0.059 at its noise, 0.102 with in-plane noise as large as the plane's.
constexpr double kMaxContourRmsRatio = 0.15;
/// Largest contour rms / inlier threshold: Gaussian noise inside a 3 sigma band gives about 1/3, residuals that fill
/// the band evenly (the wrong shape: a circle through a triangle) 0.58. The paper's shapes: at most 0.196 at its
/// noise, 0.369 with in-plane noise as large as the plane's; wrong shapes (triangle as circle, circle as triangle):
/// at least 0.415.
constexpr double kMaxContourRmsToThreshold = 0.4;
/// Smallest coverage (the fitter refuses below ContourFitOptions::min_coverage = 0.5). The paper's shapes: >= 0.97.
constexpr double kMinContourCoverage = 0.75;
/// Fewest contour inliers / in-plane points. The paper's shapes: at least 0.95 (10 % outliers, most removed by
/// RANSAC); a 3 x 3 grid fitted as 2 x 2 (one line of each family unexplained): at most 0.8.
constexpr double kMinContourInlierFraction = 0.85;

}  // namespace fit_quality

/// The measured criteria of a superquadric fit (the assessment compares them with the limits above).
struct SuperquadricFitMeasures {
  double inlier_fraction = 0;     ///< inliers / points
  double size = 0;                ///< the model's mean semi-axis
  double relative_rms = 0;        ///< rms / size
  double relative_threshold = 0;  ///< threshold / size (0 when the threshold is infinite: the baseline)
  double inside_fraction = 0;     ///< inliers at less than kInsideRatio of the way to the surface / inliers
  double model_half_extent = 0;   ///< largest semi-axis x (1 + largest |taper|)
  double data_half_extent = 0;    ///< half the inliers' largest extent along the model axes
  bool has_support_plane = false; ///< the next three are measured only with a support plane
  double support_gap = 0;         ///< height of the lowest inlier above the plane
  double support_span = 0;        ///< highest - lowest inlier height above the plane
  double below_plane_fraction = 0;///< inliers farther than the threshold below the plane / inliers
  bool has_sensor = false;        ///< back_facing_fraction is measured only with a sensor position
  double back_facing_fraction = 0;///< inliers whose model normal points away from the sensor / inliers
};

/// Measures the fit of `points` (the points that were fitted; fit.inliers / fit.outliers index them). With the
/// support plane the fit was given (ax + by + cz + d = 0, normal towards the object), the plane criteria too; with
/// the position of the range sensor that scanned the points (the origin of an organised cloud), the sensor one.
SuperquadricFitMeasures measureSuperquadricFit(const std::vector<Eigen::Vector3d>& points, const SuperquadricFitResult& fit,
                                               const std::optional<Eigen::Vector4d>& support_plane = std::nullopt,
                                               const std::optional<Eigen::Vector3d>& sensor = std::nullopt);

/// The measures on one line ("inlier fraction 0.83, rms / size 0.018, ..."), for --verbose output.
std::string toString(const SuperquadricFitMeasures& measures);

/// The verdict on those measures; a fit without inliers is never ok.
FitQuality assessSuperquadricFit(const std::vector<Eigen::Vector3d>& points, const SuperquadricFitResult& fit,
                                 const std::optional<Eigen::Vector4d>& support_plane = std::nullopt,
                                 const std::optional<Eigen::Vector3d>& sensor = std::nullopt);

/// The same for a PCL cloud (the input of SuperquadricFitter, whose inlier indices refer to it).
template <typename PointT>
FitQuality assessSuperquadricFit(const pcl::PointCloud<PointT>& cloud, const SuperquadricFitResult& fit,
                                 const std::optional<Eigen::Vector4d>& support_plane = std::nullopt,
                                 const std::optional<Eigen::Vector3d>& sensor = std::nullopt) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(cloud.size());
  for (const auto& p : cloud) points.emplace_back(p.x, p.y, p.z);
  return assessSuperquadricFit(points, fit, support_plane, sensor);
}

/// The measured criteria of a plane or contour fit: what the limits above are compared with.
struct PlaneFitMeasures {
  double inlier_fraction = 0;  ///< inliers / points considered
  double extent = 0;           ///< in-plane extent sqrt(lambda1 + lambda2)
  double sigma_ratio = 0;      ///< sigma / extent
  double flatness = 0;
};
PlaneFitMeasures measurePlaneFit(const PlaneFitResult& plane);
FitQuality assessPlaneFit(const PlaneFitResult& plane);

struct ContourFitMeasures {
  const char* size_name = "";  ///< "radius", "shortest side", "smallest pitch"
  double size = 0;             ///< that length
  double rms = 0;
  double rms_ratio = 0;        ///< rms / size
  double threshold = 0;        ///< the inlier threshold of the fit
  double rms_to_threshold = 0; ///< rms / threshold: ~1/3 for Gaussian noise within a 3 sigma band, 0.58 for
                               ///< residuals that fill the band evenly (a shape that is not the traced one)
  double coverage = 0;
  double inlier_fraction = 0;  ///< inliers / in-plane points
};
/// `points` = the number of in-plane points the contour was fitted to, `threshold` its inlier threshold
/// (ContourFitOptions::threshold).
ContourFitMeasures measureContourFit(const CircleContour& circle, std::size_t points, double threshold);
ContourFitMeasures measureContourFit(const PolygonContour& polygon, std::size_t points, double threshold);
ContourFitMeasures measureContourFit(const GridContour& grid, std::size_t points, double threshold);
FitQuality assessContourFit(const ContourFitMeasures& measures);
template <typename Contour>
FitQuality assessContourFit(const Contour& contour, std::size_t points, double threshold) {
  return assessContourFit(measureContourFit(contour, points, threshold));
}

}  // namespace pcl_haptic
