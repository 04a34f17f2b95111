#include "pcl_haptic/geometry/surface_distance.h"

#include "pcl_haptic/common/point_adapter.h"
#include "pcl_haptic/geometry/superquadric_sampling.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <random>
#include <stdexcept>
#include <vector>

namespace pcl_haptic {

namespace {

struct SampledSurface {
  std::vector<Eigen::Vector3d> points, normals;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
};

/// Samples relative to `origin`, so that float k-d tree coordinates keep their precision far from the origin.
void sample(const Superquadric& sq, std::size_t n, unsigned seed, const Eigen::Vector3d& origin, SampledSurface& s) {
  std::mt19937 rng(seed);
  sampleSurfaceWithNormals(sq, n, rng, s.points, s.normals);
  s.cloud->reserve(n);
  for (Eigen::Vector3d& p : s.points) {
    p -= origin;
    s.cloud->push_back(fromEigen<pcl::PointXYZ>(p));
  }
  s.tree.setInputCloud(s.cloud);
}

/// Mean distance from the points of `from` to the tangent plane of `to` at their nearest sample.
double directedMeanDistance(const SampledSurface& from, const SampledSurface& to) {
  pcl::Indices index(1);
  std::vector<float> sq_dist(1);
  double sum = 0;
  for (std::size_t i = 0; i < from.points.size(); ++i) {
    to.tree.nearestKSearch((*from.cloud)[i], 1, index, sq_dist);
    const auto j = static_cast<std::size_t>(index[0]);
    sum += std::abs(to.normals[j].dot(from.points[i] - to.points[j]));
  }
  return sum / static_cast<double>(from.points.size());
}

}  // namespace

double chamferDistance(const Superquadric& a, const Superquadric& b, std::size_t samples, unsigned seed) {
  if (samples == 0) throw std::invalid_argument("chamferDistance: samples must be > 0");
  std::string why;
  if (!a.isValid(&why) || !b.isValid(&why)) throw std::invalid_argument("chamferDistance: invalid superquadric: " + why);
  SampledSurface sa, sb;
  sample(a, samples, seed, b.center, sa);
  sample(b, samples, seed, b.center, sb);
  return 0.5 * (directedMeanDistance(sa, sb) + directedMeanDistance(sb, sa));
}

double chamferScore(const Superquadric& fitted, const Superquadric& truth, std::size_t samples, unsigned seed) {
  return chamferDistance(fitted, truth, samples, seed) / truth.largestSemiAxis();
}

}  // namespace pcl_haptic
