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
// Usage: bench_plane_contours [seeds=20]      (prints a markdown table; ~2 s)
//        BENCH_VERBOSE=1 also prints every triangle and grid fit on stderr.
#include "pcl_haptic/common/pcl_console.h"
#include "pcl_haptic/fitting/contour_fit.h"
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

struct Outcome {
  Stats sigma_mm, length_err_pct, angle_err_deg, normal_err_deg, ms;
  int failures = 0;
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
      out.length_err_pct.add(std::abs(circle.radius - t.radius) / t.radius * 100);
    } else if (c.shape == ContourShape::triangle) {
      const PolygonContour polygon = fitPolygon(uv, 3, options);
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
  if (seeds < 1) {
    std::fprintf(stderr, "usage: bench_plane_contours [seeds >= 1]\n");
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
      }
    }
  }
  std::printf("\nBar (in-plane noise 0.5 σ, the documented noise model): %s\n", all_pass ? "met" : "NOT met");
  return 0;
}
