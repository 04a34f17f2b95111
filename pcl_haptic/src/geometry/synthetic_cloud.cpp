#include "pcl_haptic/geometry/synthetic_cloud.h"

#include "pcl_haptic/geometry/superquadric_sampling.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace pcl_haptic {

namespace {

/// Bound on the surface samples drawn for one cloud (a seed region of a tiny fraction, a cut leaving almost
/// nothing): about a second and 50 MB, instead of an endless run.
constexpr std::size_t kMaxSurfaceDraws = 2'000'000;

/// Three draws in a defined order (the order of evaluating function arguments is unspecified in C++).
template <typename Distribution>
Eigen::Vector3d draw3(Distribution& d, std::mt19937& rng) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = d(rng);
  return v;
}

void checkOptions(const Superquadric& truth, const SyntheticCloudOptions& o) {
  std::string why;
  if (!truth.isValid(&why)) throw std::invalid_argument("makeSyntheticCloud: invalid superquadric: " + why);
  if (o.points == 0) throw std::invalid_argument("makeSyntheticCloud: points must be > 0");
  if (!(o.noise_sigma >= 0) || !std::isfinite(o.noise_sigma))
    throw std::invalid_argument("makeSyntheticCloud: noise_sigma must be finite and >= 0");
  if (!(o.outlier_fraction >= 0) || !std::isfinite(o.outlier_fraction))
    throw std::invalid_argument("makeSyntheticCloud: outlier_fraction must be finite and >= 0");
  if (!(o.seed_keep_fraction > 0 && o.seed_keep_fraction <= 1))
    throw std::invalid_argument("makeSyntheticCloud: seed_keep_fraction must be in (0, 1]");
  if (!(o.bottom_cut_fraction >= 0 && o.bottom_cut_fraction < 1))
    throw std::invalid_argument("makeSyntheticCloud: bottom_cut_fraction must be in [0, 1)");
  if (o.view == SyntheticCloudOptions::View::seed_region &&
      static_cast<double>(o.points) / o.seed_keep_fraction > static_cast<double>(kMaxSurfaceDraws))
    throw std::invalid_argument("makeSyntheticCloud: seed_keep_fraction too small for this many points");
}

/// The `keep` samples nearest `seed` out of `total` area-uniform samples.
std::vector<Eigen::Vector3d> seedRegion(const Superquadric& truth, std::size_t keep, double fraction,
                                        std::mt19937& rng, Eigen::Vector3d& seed) {
  const auto total = std::max<std::size_t>(keep, static_cast<std::size_t>(std::llround(keep / fraction)));
  std::vector<Eigen::Vector3d> all = sampleSurface(truth, total, rng);
  seed = sampleSurface(truth, 1, rng).front();
  std::nth_element(all.begin(), all.begin() + (keep - 1), all.end(),
                   [&](const Eigen::Vector3d& l, const Eigen::Vector3d& r) {
                     return (l - seed).squaredNorm() < (r - seed).squaredNorm();
                   });
  all.resize(keep);
  return all;
}

/// `keep` area-uniform samples with z >= cut: rejection keeps the density uniform on the remaining surface.
std::vector<Eigen::Vector3d> aboveCut(const Superquadric& truth, std::size_t keep, double cut, std::mt19937& rng) {
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(keep);
  double acceptance = 0.5;  // first guess; refined from the batches drawn so far
  std::size_t drawn = 0;
  while (kept.size() < keep) {
    if (drawn >= kMaxSurfaceDraws)
      throw std::runtime_error("makeSyntheticCloud: the bottom cut leaves too little of the surface (" +
                               std::to_string(kept.size()) + " of " + std::to_string(keep) + " points after " +
                               std::to_string(drawn) + " draws)");
    const std::size_t missing = keep - kept.size();
    const double wanted = std::ceil(1.1 * static_cast<double>(missing) / acceptance) + 8;
    const auto n = static_cast<std::size_t>(std::min(wanted, 1e6));
    for (const Eigen::Vector3d& p : sampleSurface(truth, n, rng)) {
      if (p.z() >= cut && kept.size() < keep) kept.push_back(p);
    }
    drawn += n;
    acceptance = std::max(1e-7, static_cast<double>(kept.size()) / static_cast<double>(drawn));
  }
  return kept;
}

}  // namespace

SyntheticCloud makeSyntheticCloud(const Superquadric& truth, const SyntheticCloudOptions& options, std::mt19937& rng) {
  checkOptions(truth, options);
  SyntheticCloud cloud;
  const double lowest = extremeSurfacePoint(truth, -Eigen::Vector3d::UnitZ()).z();
  cloud.support_plane = Eigen::Vector4d(0, 0, 1, -lowest + 0.0);  // + 0.0: no "-0" in the JSON

  std::vector<Eigen::Vector3d> surface;
  switch (options.view) {
    case SyntheticCloudOptions::View::full:
      surface = sampleSurface(truth, options.points, rng);
      break;
    case SyntheticCloudOptions::View::seed_region:
      surface = seedRegion(truth, options.points, options.seed_keep_fraction, rng, cloud.seed_point);
      break;
    case SyntheticCloudOptions::View::bottom_cut: {
      const double highest = extremeSurfacePoint(truth, Eigen::Vector3d::UnitZ()).z();
      cloud.cut_height = lowest + options.bottom_cut_fraction * (highest - lowest);
      surface = aboveCut(truth, options.points, cloud.cut_height, rng);
      break;
    }
  }

  if (options.noise_sigma > 0) {
    std::normal_distribution<double> noise(0.0, options.noise_sigma);
    for (Eigen::Vector3d& p : surface) {
      for (int i = 0; i < 3; ++i) p[i] += noise(rng);
    }
  }

  const auto outliers = static_cast<std::size_t>(std::llround(options.outlier_fraction * options.points));
  std::vector<Eigen::Vector3d> points = surface;
  std::vector<std::uint8_t> is_outlier(surface.size(), 0);
  if (outliers > 0) {
    Eigen::Vector3d lo = surface.front(), hi = surface.front();
    for (const Eigen::Vector3d& p : surface) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d centre = 0.5 * (lo + hi), half = 0.75 * (hi - lo);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (std::size_t i = 0; i < outliers; ++i) {
      points.push_back(centre + half.cwiseProduct(draw3(unit, rng)));
      is_outlier.push_back(1);
    }
  }

  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  cloud.points.reserve(order.size());
  cloud.is_outlier.reserve(order.size());
  for (std::size_t i : order) {
    cloud.points.push_back(points[i]);
    cloud.is_outlier.push_back(is_outlier[i]);
  }
  return cloud;
}

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  // Four independent Gaussians, normalised: a uniformly distributed unit quaternion.
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::Quaterniond q;
  do {
    q.w() = gauss(rng);
    q.vec() = draw3(gauss, rng);
  } while (q.norm() < 1e-6);
  return q.normalized().toRotationMatrix();
}

Superquadric randomSuperquadric(std::mt19937& rng, bool upright, bool with_taper) {
  std::uniform_real_distribution<double> size(0.5, 2.5), eps(kMinEpsilon, kMaxEpsilon), taper(-0.5, 0.5),
      yaw(-M_PI, M_PI);
  Superquadric sq;
  sq.a = draw3(size, rng);
  sq.epsilon[0] = eps(rng);
  sq.epsilon[1] = eps(rng);
  if (with_taper) {
    sq.taper[0] = taper(rng);
    sq.taper[1] = taper(rng);
  }
  sq.rotation = upright ? Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix()
                        : randomRotation(rng);
  return sq;
}

}  // namespace pcl_haptic
