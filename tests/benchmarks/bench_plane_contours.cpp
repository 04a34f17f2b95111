// Reproduces the paper's planar contour experiment (Bierbaum et al. 2007, Sec. IV-A) on synthetic clouds and
// measures what the paper only inspected by eye: are lengths and angles preserved in the fitted plane?
//
// For each shape (160 mm bounding box, the paper's point counts) and several seeds with random plane poses:
// PCA plane (sigma next to the paper's), then the in-plane contour fit; recovered radius / side lengths / angles /
// grid pitch against the truth, as mean and worst absolute error over the seeds. Conditions:
//   clean     the paper's setting: no outliers, plain PCA (the paper's method)
//   outliers  10 % outliers (uniform in 1.5 x 1.5 x 1 bounding boxes), --ransac 3 sigma
// Noise model: out-of-plane sigma = the paper's sigma (the PCA sigma then matches it); in-plane noise per axis =
// half of it by default (the paper reports depth noise of its stereo tracking well above x/y noise), and a stress
// run with in-plane noise = out-of-plane noise.
//
// Usage: bench_plane_contours [seeds=20] [--quality]      (prints a markdown table; ~2 s)
//        --quality adds the fit-quality verdict (assessPlaneFit + assessContourFit) on these good fits (false
//        alarms, worst measure of each criterion) and on wrong-shape fits of the same clouds (detections).
//        BENCH_VERBOSE=1 also prints every triangle and grid fit on stderr.
#include "pcl_haptic/common/pcl_console.h"
#include "pcl_haptic/fitting/contour_fit.h"
#include "pcl_haptic/fitting/fit_quality.h"
#include "pcl_haptic/fitting/plane_fit.h"
#include "pcl_haptic/fitting/plane_fit_clouds.h"
#include "pcl_haptic/geometry/contour_sampler.h"

#include <pcl/common/io.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using namespace pcl_haptic;

struct Case {
  ContourShape shape;
  int points;
  double paper_sigma;  // m
};

struct Stats {
  std::vector<double> values;
  void add(double v) { values.push_back(v); }
  double mean() const {
    double s = 0;
    for (double v : values) s += v;
    return values.empty() ? NAN : s / values.size();
  }
  double worst() const { return values.empty() ? NAN : *std::max_element(values.begin(), values.end()); }
};

/// The quality verdict over a row of fits: false alarms and the worst value of each criterion.
struct QualityTally {
  int fits = 0, alarms = 0;
  double max_sigma_ratio = 0, min_flatness = 1, min_plane_inliers = 1, max_rms_ratio = 0, min_coverage = 1,
         min_contour_inliers = 1, max_rms_to_threshold = 0;
  void add(const PlaneFitResult& plane, const ContourFitMeasures& c) {
    const PlaneFitMeasures p = measurePlaneFit(plane);
    FitQuality q = assessPlaneFit(plane);
    for (const auto& r : assessContourFit(c).reasons) q.fail(r);
    ++fits;
    alarms += !q.ok;
    for (const auto& r : q.reasons) std::fprintf(stderr, "false alarm: %s\n", r.c_str());
    max_sigma_ratio = std::max(max_sigma_ratio, p.sigma_ratio);
    min_flatness = std::min(min_flatness, p.flatness);
    min_plane_inliers = std::min(min_plane_inliers, p.inlier_fraction);
    max_rms_ratio = std::max(max_rms_ratio, c.rms_ratio);
    min_coverage = std::min(min_coverage, c.coverage);
    min_contour_inliers = std::min(min_contour_inliers, c.inlier_fraction);
    max_rms_to_threshold = std::max(max_rms_to_threshold, c.rms_to_threshold);
  }
};

struct Outcome {
  Stats sigma_mm, length_err_pct, angle_err_deg, normal_err_deg, ms;
  int failures = 0;
  QualityTally quality;
};

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / M_PI;
}

void runOne(const Case& c, bool outliers, double in_plane_ratio, std::uint32_t seed, Outcome& out) {
  ContourSampleOptions o;
  o.shape = c.shape;
  o.points = c.points;
  o.plane_noise = c.paper_sigma;
  o.in_plane_noise = in_plane_ratio * c.paper_sigma;
  o.outlier_fraction = outliers ? 0.10 : 0.0;
  o.pose = randomContourPose(seed * 7919u + 17u);
  o.seed = seed;
  const ContourSample sample = sampleContour(o);
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::copyPointCloud(sample.cloud, *cloud);

  const auto start = std::chrono::steady_clock::now();
  PlaneFitter<pcl::PointXYZ> fit;
  fit.setInputCloud(cloud);
  if (outliers) fit.setRansacDistanceThreshold(3.0 * c.paper_sigma);
  PlaneFitResult plane;
  fit.compute(plane);
  ContourFitOptions options;
  options.threshold = defaultContourThreshold(plane);
  const Eigen::Matrix2Xd uv = inPlaneCoordinates(*cloud, plane.inliers, plane);
  const ContourTruth& t = sample.truth;
  try {
    if (c.shape == ContourShape::circle) {
      const CircleContour circle = fitCircle(uv, options);
      out.quality.add(plane, measureContourFit(circle, static_cast<std::size_t>(uv.cols()), options.threshold));
      out.length_err_pct.add(std::abs(circle.radius - t.radius) / t.radius * 100);
    } else if (c.shape == ContourShape::triangle) {
      const PolygonContour polygon = fitPolygon(uv, 3, options);
      out.quality.add(plane, measureContourFit(polygon, static_cast<std::size_t>(uv.cols()), options.threshold));
      // Match each fitted vertex to the nearest true vertex, then compare the sides and angles they define.
      std::vector<int> match;
      for (const auto& v : polygon.vertices) {
        const Eigen::Vector3d p = plane.fromPlane(v);
        int best = 0;
        for (int k = 1; k < 3; ++k)
          if ((t.vertices[k] - p).norm() < (t.vertices[best] - p).norm()) best = k;
        match.push_back(best);
      }
      double worst_len = 0, worst_angle = 0;
      for (int i = 0; i < 3; ++i) {
        const double true_len = (t.vertices[match[i]] - t.vertices[match[(i + 1) % 3]]).norm();
        worst_len = std::max(worst_len, std::abs(polygon.side_lengths[i] - true_len) / true_len * 100);
        worst_angle = std::max(worst_angle, std::abs(polygon.interior_angles_deg[i] - t.interior_angles_deg[match[i]]));
      }
      out.length_err_pct.add(worst_len);
      if (std::getenv("BENCH_VERBOSE"))
        std::fprintf(stderr, "triangle seed %u: %.5f %.5f %.5f angles %.2f %.2f %.2f\n", seed, polygon.side_lengths[0],
                     polygon.side_lengths[1], polygon.side_lengths[2], polygon.interior_angles_deg[0],
                     polygon.interior_angles_deg[1], polygon.interior_angles_deg[2]);
      out.angle_err_deg.add(worst_angle);
    } else {
      const GridContour grid = fitGrid(uv, t.rows, t.cols, options);
      out.quality.add(plane, measureContourFit(grid, static_cast<std::size_t>(uv.cols()), options.threshold));
      out.length_err_pct.add(std::max(std::abs(grid.pitch[0] - t.row_pitch) / t.row_pitch,
                                      std::abs(grid.pitch[1] - t.col_pitch) / t.col_pitch) * 100);
      out.angle_err_deg.add(std::abs(grid.angle_deg - 90.0));
      if (std::getenv("BENCH_VERBOSE"))
        std::fprintf(stderr, "grid seed %u: pitch %.4f %.4f angle %.2f rms %.4f inliers %zu/%ld thr %.4f\n", seed,
                     grid.pitch[0], grid.pitch[1], grid.angle_deg, grid.rms, grid.inliers.size(), uv.cols(), options.threshold);
    }
  } catch (const ContourFitError& e) {
    ++out.failures;
    std::fprintf(stderr, "seed %u: %s\n", seed, e.what());
  }
  out.ms.add(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  out.sigma_mm.add(plane.sigma * 1000);
  out.normal_err_deg.add(angleBetween(plane.normal, t.normal));
}

/// A fit that should not be trusted: the cloud of `c` (paper noise, 10 % outliers, RANSAC) fitted as `wrong`.
/// Returns 1 if the verdict flags it, 0 if not, -1 if the fitter refused it.
struct WrongFit {
  const char* name;
  ContourShape cloud;
  int points;
  const char* fit;  // "circle", "square", "triangle", "grid2"
};

int detectWrongFit(const WrongFit& w, std::uint32_t seed, double& rms_to_threshold) {
  ContourSampleOptions o;
  o.shape = w.cloud;
  o.points = w.points;
  o.plane_noise = 0.006;
  o.in_plane_noise = 0.003;
  o.outlier_fraction = 0.10;
  o.pose = randomContourPose(seed * 7919u + 17u);
  o.seed = seed;
  const ContourSample sample = sampleContour(o);
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::copyPointCloud(sample.cloud, *cloud);
  PlaneFitter<pcl::PointXYZ> fit;
  fit.setInputCloud(cloud);
  fit.setRansacDistanceThreshold(0.018);
  PlaneFitResult plane;
  fit.compute(plane);
  ContourFitOptions options;
  options.threshold = defaultContourThreshold(plane);
  const Eigen::Matrix2Xd uv = inPlaneCoordinates(*cloud, plane.inliers, plane);
  const std::size_t n = static_cast<std::size_t>(uv.cols());
  FitQuality q = assessPlaneFit(plane);
  try {
    FitQuality c;
    const std::string f = w.fit;
    ContourFitMeasures m;
    if (f == "circle") m = measureContourFit(fitCircle(uv, options), n, options.threshold);
    else if (f == "square") m = measureContourFit(fitPolygon(uv, 4, options), n, options.threshold);
    else if (f == "triangle") m = measureContourFit(fitPolygon(uv, 3, options), n, options.threshold);
    else m = measureContourFit(fitGrid(uv, 2, 2, options), n, options.threshold);
    rms_to_threshold = m.rms_to_threshold;
    for (const auto& r : assessContourFit(m).reasons) q.fail(r);
  } catch (const ContourFitError&) {
    return -1;
  }
  if (std::getenv("BENCH_VERBOSE"))
    for (const auto& r : q.reasons) std::fprintf(stderr, "%s seed %u: %s\n", w.name, seed, r.c_str());
  return q.ok ? 0 : 1;
}

std::string fmt(double v, int digits = 2) {
  if (std::isnan(v)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 20;
  // The grid fits try line hypotheses that may not exist; PCL logs each miss as an error.
  const ScopedPclVerbosity quiet(pcl::console::L_ALWAYS);
  const bool quality = argc > 2 && std::string(argv[2]) == "--quality";
  if (seeds < 1 || argc > 3 || (argc > 2 && !quality)) {
    std::fprintf(stderr, "usage: bench_plane_contours [seeds >= 1] [--quality]\n");
    return 2;
  }
  const std::vector<Case> cases{{ContourShape::circle, paperPointCount(ContourShape::circle), 0.00537},
                                {ContourShape::triangle, paperPointCount(ContourShape::triangle), 0.00602},
                                {ContourShape::grid, paperPointCount(ContourShape::grid), 0.00586}};
  const char* measured[] = {"radius 80 mm", "sides 160/178.9/178.9 mm, angles 53.1/63.4/63.4°",
                            "pitch 53.3 x 53.3 mm, angle 90°"};
  std::printf("Planar contours, 160 mm bounding box, %d seeds (random plane poses) per row; errors are |fit - truth|,"
              " mean / worst over the seeds (triangle: worst side and angle of each fit).\n\n", seeds);
  std::printf("| shape | pts | in-plane noise | condition | σ paper (mm) | σ ours (mm, mean) | normal err (°, worst) |"
              " truth | length err %% (mean / worst) | angle err ° (mean / worst) | failed | ms/fit | ≤ 2 %% & ≤ 2° |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  bool all_pass = true;
  std::vector<std::string> quality_rows;
  for (const double ratio : {0.5, 1.0}) {
    for (std::size_t i = 0; i < cases.size(); ++i) {
      for (const bool outliers : {false, true}) {
        Outcome out;
        for (int s = 1; s <= seeds; ++s) runOne(cases[i], outliers, ratio, static_cast<std::uint32_t>(s), out);
        const bool has_angle = cases[i].shape != ContourShape::circle;
        const bool pass = out.failures == 0 && out.length_err_pct.worst() <= 2.0 &&
                          (!has_angle || out.angle_err_deg.worst() <= 2.0);
        if (ratio == 0.5) all_pass = all_pass && pass;
        std::printf("| %s | %d | %s σ | %s | %s | %s | %s | %s | %s / %s | %s | %d | %s | %s |\n",
                    toString(cases[i].shape).c_str(), cases[i].points, ratio == 0.5 ? "0.5" : "1.0",
                    outliers ? "10 % outliers, RANSAC 3σ" : "clean, PCA", fmt(cases[i].paper_sigma * 1000).c_str(),
                    fmt(out.sigma_mm.mean()).c_str(), fmt(out.normal_err_deg.worst()).c_str(), measured[i],
                    fmt(out.length_err_pct.mean()).c_str(), fmt(out.length_err_pct.worst()).c_str(),
                    has_angle ? (fmt(out.angle_err_deg.mean()) + " / " + fmt(out.angle_err_deg.worst())).c_str() : "–",
                    out.failures, fmt(out.ms.mean(), 1).c_str(), pass ? "yes" : "**no**");
        const QualityTally& q = out.quality;
        char line[400];
        std::snprintf(line, sizeof line, "| %s | %s σ | %s | %d / %d | %.3f | %.3f | %.2f | %.3f | %.3f | %.2f | %.2f |\n",
                      toString(cases[i].shape).c_str(), ratio == 0.5 ? "0.5" : "1.0",
                      outliers ? "10 % outliers, RANSAC 3σ" : "clean, PCA", q.alarms, q.fits, q.max_sigma_ratio,
                      q.min_flatness, q.min_plane_inliers, q.max_rms_ratio, q.max_rms_to_threshold, q.min_coverage,
                      q.min_contour_inliers);
        quality_rows.push_back(line);
      }
    }
  }
  std::printf("\nBar (in-plane noise 0.5 σ, the documented noise model): %s\n", all_pass ? "met" : "NOT met");
  if (quality) {
    std::printf("\nFit quality verdict on the fits above (false alarms; worst value of each criterion):\n\n"
                "| shape | in-plane noise | condition | false alarms / fits | max σ / extent | min flatness | min plane "
                "inliers | max rms / size | max rms / threshold | min coverage | min contour inliers |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& line : quality_rows) std::printf("%s", line.c_str());
    const WrongFit wrong[] = {{"triangle fitted as a circle", ContourShape::triangle, 259, "circle"},
                              {"circle fitted as a triangle", ContourShape::circle, 245, "triangle"},
                              {"triangle fitted as a square", ContourShape::triangle, 259, "square"},
                              {"circle fitted as a square", ContourShape::circle, 245, "square"},
                              {"3 x 3 grid fitted as 2 x 2", ContourShape::grid, 1387, "grid2"}};
    std::printf("\nWrong-shape fits of the same clouds (paper noise, in-plane 0.5 σ, 10 %% outliers, RANSAC 18 mm), "
                "%d seeds:\n\n| fit | flagged | not flagged | refused by the fitter | min rms / threshold of the fits |\n"
                "|---|---|---|---|---|\n", seeds);
    for (const WrongFit& w : wrong) {
      int flagged = 0, missed = 0, refused = 0;
      double min_rms_to_threshold = 1e9;
      for (int s = 1; s <= seeds; ++s) {
        double rt = 1e9;
        const int r = detectWrongFit(w, static_cast<std::uint32_t>(s), rt);
        min_rms_to_threshold = std::min(min_rms_to_threshold, rt);
        flagged += r == 1;
        missed += r == 0;
        refused += r == -1;
      }
      std::printf("| %s | %d | %d | %d | %s |\n", w.name, flagged, missed, refused,
                  refused == seeds ? "–" : fmt(min_rms_to_threshold, 3).c_str());
    }
  }
  return 0;
}
