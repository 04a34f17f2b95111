// Superquadric geometry costs and sampling uniformity, as markdown tables (docs/superquadric.md, ## Geometry).
// Run: build/tests/benchmarks/bench_superquadric_geometry
#include "pcl_haptic/geometry/superquadric_mesh.h"
#include "pcl_haptic/geometry/superquadric_sampling.h"
#include "pcl_haptic/geometry/surface_distance.h"
#include "pcl_haptic/geometry/synthetic_cloud.h"

#include <pcl/conversions.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

using namespace pcl_haptic;

namespace {

double medianMs(int reps, const std::function<void()>& f) {
  std::vector<double> ms;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

/// Mean nearest-neighbour distance over 0.5 sqrt(area / n), its value for a uniform (Poisson) density.
double nnRatio(const std::vector<Eigen::Vector3d>& points, double area) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  pcl::Indices index(2);
  std::vector<float> d(2);
  double sum = 0;
  for (const auto& p : cloud->points) {
    tree.nearestKSearch(p, 2, index, d);
    sum += std::sqrt(d[1]);
  }
  return sum / points.size() / (0.5 * std::sqrt(area / points.size()));
}

/// Surface area from a fine mesh (second-order accurate, see the volume table in the docs).
double meshArea(const Superquadric& sq) {
  const pcl::PolygonMesh mesh = makeSuperquadricMesh(sq, {256, false});
  pcl::PointCloud<pcl::PointXYZ> v;
  pcl::fromPCLPointCloud2(mesh.cloud, v);
  double area = 0;
  for (const auto& t : mesh.polygons) {
    const Eigen::Vector3d a = v[t.vertices[0]].getVector3fMap().cast<double>(),
                          b = v[t.vertices[1]].getVector3fMap().cast<double>(),
                          c = v[t.vertices[2]].getVector3fMap().cast<double>();
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

}  // namespace

int main() {
  std::mt19937 rng(1);
  const Superquadric shape = randomSuperquadric(rng, false, true);
  std::printf("## Superquadric geometry timings (median of 21 runs, one thread)\n\n");
  std::printf("| operation | size | ms |\n|---|---|---|\n");
  for (std::size_t n : {300, 4000, 100000})
    std::printf("| sampleSurface | %zu points | %.3f |\n", n, medianMs(21, [&] { sampleSurface(shape, n, rng); }));
  for (std::size_t n : {1000, 4000})
    std::printf("| chamferScore | %zu samples | %.3f |\n", n, medianMs(21, [&] { chamferScore(shape, shape, n); }));
  for (int r : {16, 64})
    std::printf("| makeSuperquadricMesh | resolution %d | %.3f |\n", r,
                medianMs(21, [&] { makeSuperquadricMesh(shape, {r, false}); }));
  const char* views[] = {"full", "seed_region", "bottom_cut"};
  for (int v = 0; v < 3; ++v) {
    SyntheticCloudOptions o;
    o.noise_sigma = 0.02;
    o.outlier_fraction = 0.2;
    o.view = static_cast<SyntheticCloudOptions::View>(v);
    std::printf("| makeSyntheticCloud %s | 300 points + 20 %% outliers | %.3f |\n", views[v],
                medianMs(21, [&] { makeSyntheticCloud(shape, o, rng); }));
  }

  std::printf("\n## Sampling uniformity: mean nearest-neighbour distance / 0.5 sqrt(area / n), n = 5000 (1 = uniform)\n\n");
  std::printf("| shape a | eps | sampleSurface | (eta, omega) uniform |\n|---|---|---|---|\n");
  const std::pair<Eigen::Vector3d, Eigen::Vector2d> shapes[] = {
      {{1, 1, 1}, {1, 1}}, {{0.6, 1, 2}, {0.1, 0.1}}, {{0.6, 1, 2}, {0.1, 1}}, {{0.6, 1, 2}, {2, 2}},
      {{0.5, 2.5, 1}, {1.5, 0.3}}};
  for (const auto& [a, eps] : shapes) {
    Superquadric sq;
    sq.a = a;
    sq.epsilon = eps;
    const double area = meshArea(sq);
    std::uniform_real_distribution<double> eta(-M_PI / 2, M_PI / 2), omega(-M_PI, M_PI);
    std::vector<Eigen::Vector3d> naive;
    for (int i = 0; i < 5000; ++i) {
      const double e = eta(rng);
      naive.push_back(sq.surfacePoint(e, omega(rng)));
    }
    std::printf("| %g, %g, %g | %g, %g | %.3f | %.3f |\n", a[0], a[1], a[2], eps[0], eps[1],
                nnRatio(sampleSurface(sq, 5000, rng), area), nnRatio(naive, area));
  }
  return 0;
}
