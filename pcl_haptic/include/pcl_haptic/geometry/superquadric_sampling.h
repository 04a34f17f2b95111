/*
 * Points on a superquadric's surface, roughly uniform in AREA.
 *
 * Sampling uniformly in (eta, omega) crowds box-like shapes' points onto their edges and corners (for eps = 0.1 a
 * whole side face maps to |eta| < 1e-3). Instead the surface is parameterised by the cube [-1, 1]^3: a point s on
 * the cube's surface is pushed along the ray from the centre onto the untapered unit superquadric, scaled by a,
 * then tapered and placed (radialSurfacePoint). For a box this map is nearly the identity, for an ellipsoid it is
 * the familiar cube-sphere. sampleSurface triangulates that parameterisation finely, draws a triangle with
 * probability proportional to its area ON THE SURFACE and a uniform point inside it, then maps the point exactly
 * onto the surface: every sample has F = 1 up to rounding, and the density is uniform in area up to the variation
 * of the map inside one small triangle (measured in tests/test_superquadric_sampling.cpp).
 */
#pragma once

#include "pcl_haptic/geometry/superquadric.h"

#include <Eigen/Core>

#include <cstddef>
#include <random>
#include <vector>

namespace pcl_haptic {

/// n points on the surface, roughly uniform in AREA (not just uniform in (eta, omega)), cloud frame.
/// Deterministic for a given rng state; uses 3 draws per point plus none for the set-up.
std::vector<Eigen::Vector3d> sampleSurface(const Superquadric& sq, std::size_t n, std::mt19937& rng);

/// Same sampling (same points for the same rng state), also returning the outward unit normal of each point.
void sampleSurfaceWithNormals(const Superquadric& sq, std::size_t n, std::mt19937& rng,
                              std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>& normals);

/// The surface point in the canonical frame (tapered, before the pose) on the ray from the centre through a * s
/// (componentwise). s is any non-zero vector, typically a point on the cube [-1, 1]^3's surface.
Eigen::Vector3d radialSurfacePointCanonical(const Superquadric& sq, const Eigen::Vector3d& s);

/// radialSurfacePointCanonical placed in the cloud frame.
inline Eigen::Vector3d radialSurfacePoint(const Superquadric& sq, const Eigen::Vector3d& s) {
  return sq.fromCanonical(radialSurfacePointCanonical(sq, s));
}

/// The foot of the radial distance: the surface point on the ray from the centre through p, taken in the untapered
/// canonical frame (tapering is undone as in superquadric::untaper, then re-applied). For an untapered shape
/// |p - projectRadially(p)| equals |signedRadialDistance(p)|. A point at the centre goes to the pole +z. This is
/// what a sample consensus model's projectPoints needs.
Eigen::Vector3d projectRadially(const Superquadric& sq, const Eigen::Vector3d& p);

/// The surface point farthest along `direction` (cloud frame, need not be unit): the support point, e.g. the lowest
/// point of an object for direction -z. Grid search on the cube parameterisation refined by a pattern search;
/// accurate to ~1e-9 of the size.
Eigen::Vector3d extremeSurfacePoint(const Superquadric& sq, const Eigen::Vector3d& direction);

/// Outward unit normal of the surface at (or near) the cloud-frame point p, from the gradient of F.
Eigen::Vector3d surfaceNormal(const Superquadric& sq, const Eigen::Vector3d& p);

}  // namespace pcl_haptic
