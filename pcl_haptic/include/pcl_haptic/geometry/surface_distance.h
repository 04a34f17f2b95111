/*
 * How far apart two superquadric surfaces are: the score of the superquadric benchmark (EMS protocol).
 *
 * Both surfaces are sampled densely and uniformly in area (sampleSurface, the same seed for both, so that
 * identical surfaces give exactly 0). For each sample of one surface the nearest sample of the other is found with
 * a k-d tree (pcl::KdTreeFLANN), and the distance is taken to the tangent plane of the other surface at that
 * neighbour (|n . (p - q)|). Plain point-to-point distances carry a floor of about 0.5 sqrt(area / samples) even for
 * identical surfaces sampled at different places (e.g. a fit equal to the truth up to one of the superquadric
 * symmetries): for a 2.5^3 box and 4000 samples that is 0.04 of the largest semi-axis, close to the 0.05 success
 * threshold. The tangent plane removes that floor to second order in the sample spacing.
 */
#pragma once

#include "pcl_haptic/geometry/superquadric.h"

#include <cstddef>

namespace pcl_haptic {

/// Symmetric Chamfer distance between dense samplings of the two surfaces (mean of both directed mean
/// nearest-neighbour distances, measured to the neighbour's tangent plane), in cloud units.
/// Throws std::invalid_argument for an invalid superquadric or samples == 0.
double chamferDistance(const Superquadric& a, const Superquadric& b, std::size_t samples = 4000, unsigned seed = 1);

/// Symmetric Chamfer distance between dense samplings of the two surfaces (mean of both directed mean
/// nearest-neighbour distances), divided by truth.largestSemiAxis(). Success in the benchmark = score < 0.05.
double chamferScore(const Superquadric& fitted, const Superquadric& truth, std::size_t samples = 4000,
                    unsigned seed = 1);

}  // namespace pcl_haptic
