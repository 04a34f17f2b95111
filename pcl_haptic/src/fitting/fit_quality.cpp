#include "pcl_haptic/fitting/fit_quality.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace pcl_haptic {
namespace {

using namespace fit_quality;

/// A length or ratio with 3 significant digits, for the reasons.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string percent(double fraction) { return num(100.0 * fraction) + " %"; }

double ratio(std::size_t part, std::size_t whole) {
  return whole == 0 ? 0.0 : static_cast<double>(part) / static_cast<double>(whole);
}

void checkInlierFraction(double fraction, double min_fraction, FitQuality& q) {
  if (fraction < min_fraction)
    q.fail("only " + percent(fraction) + " of the points are inliers (at least " + percent(min_fraction) +
           " expected)");
}

/// Signed height of p above the plane (any normal length).
double height(const Eigen::Vector4d& plane, const Eigen::Vector3d& p) {
  return (plane.head<3>().dot(p) + plane[3]) / plane.head<3>().norm();
}

/// Direction of the gradient of the inside-outside function at p (central differences): the outward normal of the
/// level surface through p.
Eigen::Vector3d outwardNormal(const Superquadric& model, const Eigen::Vector3d& p) {
  const double h = 1e-4 * model.largestSemiAxis();
  Eigen::Vector3d g;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(k);
    g[k] = model.insideOutside(p + e) - model.insideOutside(p - e);
  }
  return g;
}

}  // namespace

void FitQuality::fail(std::string reason) {
  ok = false;
  reasons.push_back(std::move(reason));
}

// ---- superquadric ----

SuperquadricFitMeasures measureSuperquadricFit(const std::vector<Eigen::Vector3d>& points, const SuperquadricFitResult& fit,
                                               const std::optional<Eigen::Vector4d>& support_plane,
                                               const std::optional<Eigen::Vector3d>& sensor) {
  SuperquadricFitMeasures m;
  m.inlier_fraction = ratio(fit.inliers.size(), fit.inliers.size() + fit.outliers.size());
  m.size = fit.model.a.mean();
  m.relative_rms = fit.rms / m.size;
  m.relative_threshold = std::isfinite(fit.threshold) ? fit.threshold / m.size : 0.0;
  m.model_half_extent = fit.model.a.maxCoeff() * (1.0 + fit.model.taper.cwiseAbs().maxCoeff());
  if (fit.inliers.empty()) return m;

  // Where each inlier lies on the ray from the centre: |q| / (distance of the surface along that ray), 1 on the
  // surface, < 1 inside; and how far the inliers reach along the model axes.
  std::size_t inside = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const pcl::index_t i : fit.inliers) {
    const Eigen::Vector3d c = fit.model.toCanonical(points[i]);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
    const double radius = c.norm();
    const double surface = radius - fit.model.signedRadialDistance(points[i]);
    inside += surface > 0 && radius < kInsideRatio * surface;
  }
  m.inside_fraction = ratio(inside, fit.inliers.size());
  m.data_half_extent = 0.5 * (hi - lo).maxCoeff();

  if (support_plane) {
    m.has_support_plane = true;
    double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
    std::size_t below = 0;
    for (const pcl::index_t i : fit.inliers) {
      const double h = height(*support_plane, points[i]);
      lowest = std::min(lowest, h);
      highest = std::max(highest, h);
      below += h < -fit.threshold;
    }
    m.support_gap = lowest;
    m.support_span = highest - lowest;
    m.below_plane_fraction = ratio(below, fit.inliers.size());
  }
  if (sensor) {
    m.has_sensor = true;
    std::size_t back = 0;
    for (const pcl::index_t i : fit.inliers) back += outwardNormal(fit.model, points[i]).dot(*sensor - points[i]) < 0;
    m.back_facing_fraction = ratio(back, fit.inliers.size());
  }
  return m;
}

std::string toString(const SuperquadricFitMeasures& m) {
  std::string out = "inlier fraction " + num(m.inlier_fraction) + ", rms / size " + num(m.relative_rms) +
                    ", threshold / size " + num(m.relative_threshold) + ", inside " + num(m.inside_fraction) +
                    ", model / data extent " + num(m.model_half_extent / m.data_half_extent);
  if (m.has_support_plane)
    out += ", support gap / height " + num(m.support_gap / m.support_span) + ", below the plane " +
           num(m.below_plane_fraction);
  if (m.has_sensor) out += ", back-facing " + num(m.back_facing_fraction);
  return out;
}

FitQuality assessSuperquadricFit(const std::vector<Eigen::Vector3d>& points, const SuperquadricFitResult& fit,
                                 const std::optional<Eigen::Vector4d>& support_plane,
                                 const std::optional<Eigen::Vector3d>& sensor) {
  FitQuality q;
  if (fit.inliers.empty()) {
    q.fail("no inliers");
    return q;
  }
  const SuperquadricFitMeasures m = measureSuperquadricFit(points, fit, support_plane, sensor);
  checkInlierFraction(m.inlier_fraction, kMinInlierFraction, q);
  if (m.relative_rms > kMaxRelativeRms)
    q.fail("rms " + num(fit.rms) + " m is " + percent(m.relative_rms) + " of the model's mean semi-axis " +
           num(m.size) + " m (at most " + percent(kMaxRelativeRms) + ")");
  if (m.relative_threshold > kMaxRelativeThreshold)
    q.fail("inlier threshold " + num(fit.threshold) + " m is " + percent(m.relative_threshold) +
           " of the model's mean semi-axis " + num(m.size) + " m (at most " + percent(kMaxRelativeThreshold) + ")");
  if (m.inside_fraction > kMaxInsideFraction)
    q.fail(percent(m.inside_fraction) + " of the inliers lie inside the model, not on its surface (at most " +
           percent(kMaxInsideFraction) + "): does the cloud fill a volume?");
  if (m.model_half_extent > kMaxModelToDataRatio * m.data_half_extent)
    q.fail("the model (half-extent " + num(m.model_half_extent) + " m) is " +
           num(m.model_half_extent / m.data_half_extent) + " times the half-extent of its inliers (" +
           num(m.data_half_extent) + " m, at most " + num(kMaxModelToDataRatio) + " times)");
  if (m.has_support_plane) {
    if (m.support_gap > kMaxSupportGapRatio * m.support_span)
      q.fail("support plane " + num(m.support_gap) + " m from the nearest point, more than the points' height " +
             "above it (" + num(m.support_span) + " m)");
    if (m.below_plane_fraction > kMaxBelowPlaneFraction)
      q.fail(percent(m.below_plane_fraction) +
             " of the inliers are below the support plane: does its normal point towards the object?");
  }
  if (m.has_sensor && m.back_facing_fraction > kMaxBackFacingFraction)
    q.fail(percent(m.back_facing_fraction) + " of the inliers lie on faces of the model turned away from the " +
           "sensor (at most " + percent(kMaxBackFacingFraction) + "): a scan of the surroundings, not of one object?");
  return q;
}

// ---- plane ----

PlaneFitMeasures measurePlaneFit(const PlaneFitResult& plane) {
  PlaneFitMeasures m;
  m.inlier_fraction = ratio(plane.inliers.size(), plane.indices.size());
  m.extent = std::sqrt(plane.eigenvalues[1] + plane.eigenvalues[2]);
  m.sigma_ratio = m.extent > 0 ? plane.sigma / m.extent : 0.0;
  m.flatness = plane.flatness;
  return m;
}

FitQuality assessPlaneFit(const PlaneFitResult& plane) {
  FitQuality q;
  const PlaneFitMeasures m = measurePlaneFit(plane);
  checkInlierFraction(m.inlier_fraction, kMinPlaneInlierFraction, q);
  if (m.sigma_ratio > kMaxPlaneSigmaRatio)
    q.fail("sigma " + num(plane.sigma) + " m is " + percent(m.sigma_ratio) + " of the in-plane extent " +
           num(m.extent) + " m (at most " + percent(kMaxPlaneSigmaRatio) + "): the points are not planar");
  if (m.flatness < kMinFlatness)
    q.fail("flatness " + num(m.flatness) + " (at least " + num(kMinFlatness) +
           "): the spread across the plane is close to the smaller spread within it, the normal is ill-defined");
  return q;
}

// ---- contours ----

namespace {

ContourFitMeasures contourMeasures(const char* size_name, double size, double rms, double coverage,
                                   std::size_t inliers, std::size_t points, double threshold) {
  ContourFitMeasures m;
  m.size_name = size_name;
  m.size = size;
  m.rms = rms;
  m.rms_ratio = size > 0 ? rms / size : std::numeric_limits<double>::infinity();
  m.coverage = coverage;
  m.inlier_fraction = ratio(inliers, points);
  m.threshold = threshold;
  m.rms_to_threshold = threshold > 0 ? rms / threshold : 0.0;
  return m;
}

}  // namespace

ContourFitMeasures measureContourFit(const CircleContour& circle, std::size_t points, double threshold) {
  return contourMeasures("radius", circle.radius, circle.rms, circle.coverage, circle.inliers.size(), points,
                         threshold);
}

ContourFitMeasures measureContourFit(const PolygonContour& polygon, std::size_t points, double threshold) {
  const double shortest = polygon.side_lengths.empty()
                              ? 0.0
                              : *std::min_element(polygon.side_lengths.begin(), polygon.side_lengths.end());
  return contourMeasures("shortest side", shortest, polygon.rms, polygon.coverage, polygon.inliers.size(), points,
                         threshold);
}

ContourFitMeasures measureContourFit(const GridContour& grid, std::size_t points, double threshold) {
  return contourMeasures("smallest pitch", std::min(grid.pitch[0], grid.pitch[1]), grid.rms, grid.coverage,
                         grid.inliers.size(), points, threshold);
}

FitQuality assessContourFit(const ContourFitMeasures& m) {
  FitQuality q;
  checkInlierFraction(m.inlier_fraction, kMinContourInlierFraction, q);
  if (m.rms_ratio > kMaxContourRmsRatio)
    q.fail("contour rms " + num(m.rms) + " m is " + percent(m.rms_ratio) + " of the " + m.size_name + " " +
           num(m.size) + " m (at most " + percent(kMaxContourRmsRatio) + ")");
  if (m.rms_to_threshold > kMaxContourRmsToThreshold)
    q.fail("contour rms " + num(m.rms) + " m is " + num(m.rms_to_threshold) + " of the inlier threshold " +
           num(m.threshold) + " m (at most " + num(kMaxContourRmsToThreshold) +
           "): the residuals fill the band instead of clustering on the contour, is it the traced shape?");
  if (m.coverage < kMinContourCoverage)
    q.fail("contour coverage " + num(m.coverage) + " (at least " + num(kMinContourCoverage) +
           "): parts of the shape have no points");
  return q;
}

}  // namespace pcl_haptic
