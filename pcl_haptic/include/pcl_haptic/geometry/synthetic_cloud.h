/*
 * Synthetic contact clouds on a known superquadric, for tests, benchmarks and pcd_sample_superquadric: the EMS
 * benchmark protocol (Liu et al., CVPR 2022) of random shapes, Gaussian noise, uniform outliers and partial views,
 * plus the haptic case of an object standing on a table whose bottom was never touched.
 *
 * Order of operations: area-uniform surface samples (sampleSurface) -> partial-view selection on the exact surface
 * points -> Gaussian noise -> outliers in the noisy points' box -> one random shuffle of surface points and outliers
 * (so that no consumer can rely on the order). Everything draws from the caller's rng: the same rng state gives
 * the same cloud.
 */
#pragma once

#include "pcl_haptic/geometry/superquadric.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace pcl_haptic {

struct SyntheticCloudOptions {
  std::size_t points = 300;        ///< surface points kept (after the partial-view cut), before outliers
  double noise_sigma = 0.0;        ///< Gaussian noise per coordinate, cloud units
  double outlier_fraction = 0.0;   ///< outliers added = round(fraction * points), uniform in the surface points'
                                   ///< axis-aligned bounding box scaled 1.5x about its centre
  enum class View { full, seed_region, bottom_cut } view = View::full;
  double seed_keep_fraction = 0.6;   ///< seed_region: keep this fraction of points nearest a random surface point
  double bottom_cut_fraction = 0.25; ///< bottom_cut: remove points in the lowest fraction of the height (cloud z)
};

struct SyntheticCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::uint8_t> is_outlier;    ///< 1 for added outliers, same order as points
  Eigen::Vector4d support_plane;           ///< plane a,b,c,d (ax+by+cz+d=0, unit normal pointing to the object)
                                           ///< through the lowest point of the true surface, normal +z
  Eigen::Vector3d seed_point = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
                                           ///< seed_region: the surface point the view is centred on (else NaN)
  double cut_height = std::numeric_limits<double>::quiet_NaN();
                                           ///< bottom_cut: cloud z below which surface points were removed (else NaN)
};

/// Throws std::invalid_argument for an invalid truth (Superquadric::isValid), points == 0, a negative or
/// non-finite noise or outlier fraction, seed_keep_fraction outside (0, 1] (or so small that points / fraction
/// exceeds 2e6 draws) or bottom_cut_fraction outside [0, 1); std::runtime_error when 2e6 draws leave fewer than
/// `points` above the bottom cut (a cut at the tip of a pointed shape).
SyntheticCloud makeSyntheticCloud(const Superquadric& truth, const SyntheticCloudOptions& options, std::mt19937& rng);

/// Random superquadric of the EMS benchmark protocol: eps1, eps2 uniform in [0.1, 2], a uniform in [0.5, 2.5],
/// uniformly random rotation (or, upright = true, model z along cloud +z with a random yaw), centre 0, no taper
/// unless with_taper (then tx, ty uniform in [-0.5, 0.5]).
Superquadric randomSuperquadric(std::mt19937& rng, bool upright = false, bool with_taper = false);

/// A rotation uniformly distributed on SO(3), drawn from rng (Eigen's UnitRandom uses std::rand: not seedable here).
Eigen::Matrix3d randomRotation(std::mt19937& rng);

}  // namespace pcl_haptic
