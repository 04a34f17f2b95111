#include "pcl_haptic/geometry/superquadric_sampling.h"

#include "cube_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pcl_haptic {

namespace {

/// F of the untapered unit superquadric (a = 1) at s: homogeneous of degree 2/eps1 along rays.
double unitInsideOutside(const Eigen::Vector2d& eps, const Eigen::Vector3d& s) {
  const double xy = std::pow(std::abs(s.x()), 2.0 / eps[1]) + std::pow(std::abs(s.y()), 2.0 / eps[1]);
  return std::pow(xy, eps[1] / eps[0]) + std::pow(std::abs(s.z()), 2.0 / eps[0]);
}

/// Squares per cube face edge for n samples: k = 32 already keeps the map's variation inside a triangle small
/// (uniformity measured in the tests and bench_superquadric_geometry); more for large n, about one vertex per
/// sample, bounded to keep the set-up cheap (< 1e5 vertices). The set-up costs ~4 pow() per vertex.
int gridCellsFor(std::size_t n) {
  const double k = std::ceil(std::sqrt(static_cast<double>(n) / 6.0));
  return static_cast<int>(std::clamp(k, 32.0, 128.0));
}

}  // namespace

Eigen::Vector3d radialSurfacePointCanonical(const Superquadric& sq, const Eigen::Vector3d& s) {
  const double scale = s.cwiseAbs().maxCoeff();
  if (!(scale > 0) || !std::isfinite(scale)) throw std::invalid_argument("radialSurfacePoint: s must be non-zero");
  // On the cube's surface F of the unit shape lies in [1, 2^(eps2/eps1) + 1]: no overflow for eps >= 0.1.
  const Eigen::Vector3d unit = s / scale;
  const Eigen::Vector3d on_unit = unit * std::pow(unitInsideOutside(sq.epsilon, unit), -sq.epsilon[0] / 2.0);
  Eigen::Vector3d q = sq.a.cwiseProduct(on_unit);
  q.x() *= sq.taper[0] * q.z() / sq.a[2] + 1.0;
  q.y() *= sq.taper[1] * q.z() / sq.a[2] + 1.0;
  return q;
}

Eigen::Vector3d projectRadially(const Superquadric& sq, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = sq.toCanonical(p);
  Eigen::Vector3d u;
  superquadric::untaper(sq.a.data(), sq.taper.data(), q.data(), u.data());
  Eigen::Vector3d s = u.cwiseQuotient(sq.a);
  if (!(s.cwiseAbs().maxCoeff() > 1e-300)) s = Eigen::Vector3d::UnitZ();
  return radialSurfacePoint(sq, s);
}

Eigen::Vector3d surfaceNormal(const Superquadric& sq, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = sq.toCanonical(p);
  const Eigen::Vector3d& a = sq.a;
  const double e1 = sq.epsilon[0], e2 = sq.epsilon[1];
  const double fx = sq.taper[0] * q.z() / a[2] + 1.0, fy = sq.taper[1] * q.z() / a[2] + 1.0;
  const double x = fx != 0 ? q.x() / fx : 0.0, y = fy != 0 ? q.y() / fy : 0.0;
  const double X = x / a[0], Y = y / a[1], Z = q.z() / a[2];
  // grad F of the untapered shape, without the common factor 2/eps1. G^(e2/e1 - 1) blows up at the poles where
  // its partner |X|^(2/e2 - 1) vanishes faster: treat a vanishing G as a pole (x-y gradient 0).
  const double G = std::pow(std::abs(X), 2.0 / e2) + std::pow(std::abs(Y), 2.0 / e2);
  double gx = 0, gy = 0;
  if (G > 1e-250) {
    const double common = std::pow(G, e2 / e1 - 1.0);
    gx = common * std::copysign(std::pow(std::abs(X), 2.0 / e2 - 1.0), X) / a[0];
    gy = common * std::copysign(std::pow(std::abs(Y), 2.0 / e2 - 1.0), Y) / a[1];
  }
  const double gz = std::copysign(std::pow(std::abs(Z), 2.0 / e1 - 1.0), Z) / a[2];
  // Normals map by J^-T under the tapering map (x, y, z) -> (fx x, fy y, z); scaled by fx fy to avoid dividing.
  const Eigen::Vector3d n(gx * fy, gy * fx,
                          fx * fy * gz - (x * sq.taper[0] * gx * fy + y * sq.taper[1] * gy * fx) / a[2]);
  const double norm = n.norm();
  if (!(norm > 0) || !std::isfinite(norm)) return sq.rotation.col(2) * (Z < 0 ? -1.0 : 1.0);
  return sq.rotation * (n / norm);
}

void sampleSurfaceWithNormals(const Superquadric& sq, std::size_t n, std::mt19937& rng,
                              std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>& normals) {
  points = sampleSurface(sq, n, rng);
  normals.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) normals[i] = surfaceNormal(sq, points[i]);
}

std::vector<Eigen::Vector3d> sampleSurface(const Superquadric& sq, std::size_t n, std::mt19937& rng) {
  std::string why;
  if (!sq.isValid(&why)) throw std::invalid_argument("sampleSurface: invalid superquadric: " + why);
  std::vector<Eigen::Vector3d> out;
  if (n == 0) return out;
  const detail::CubeGrid& grid = detail::cachedCubeGrid(gridCellsFor(n));
  std::vector<Eigen::Vector3d> surface(grid.vertices().size());
  for (std::size_t v = 0; v < surface.size(); ++v)
    surface[v] = radialSurfacePointCanonical(sq, grid.position(static_cast<int>(v)));
  // Cumulative surface area of the triangles: drawing by it makes the density uniform in area.
  const auto& triangles = grid.triangles();
  std::vector<double> cumulative(triangles.size());
  double total = 0;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto& [i, j, k] = triangles[t];
    total += 0.5 * (surface[j] - surface[i]).cross(surface[k] - surface[i]).norm();
    cumulative[t] = total;
  }
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  out.reserve(n);
  for (std::size_t sample = 0; sample < n; ++sample) {
    const double pick = uniform(rng) * total;
    const std::size_t t = std::min<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(), triangles.size() - 1);
    double r1 = uniform(rng), r2 = uniform(rng);
    if (r1 + r2 > 1) {  // fold the unit square onto the triangle: uniform barycentric coordinates
      r1 = 1 - r1;
      r2 = 1 - r2;
    }
    const auto& [i, j, k] = triangles[t];
    const Eigen::Vector3d p0 = grid.position(i);
    const Eigen::Vector3d s = p0 + r1 * (grid.position(j) - p0) + r2 * (grid.position(k) - p0);
    out.push_back(radialSurfacePoint(sq, s));
  }
  return out;
}

Eigen::Vector3d extremeSurfacePoint(const Superquadric& sq, const Eigen::Vector3d& direction) {
  // Coarse start, then local refinement: a linear function has no local maxima on a convex surface (untapered
  // superquadrics are convex for eps <= 2; moderate tapering keeps the best vertex in the global maximum's basin).
  const int k = 32;
  const detail::CubeGrid& grid = detail::cachedCubeGrid(k);
  auto height = [&](const Eigen::Vector3d& s) { return direction.dot(radialSurfacePoint(sq, s)); };
  Eigen::Vector3d best = grid.position(0);
  double best_height = height(best);
  for (std::size_t v = 1; v < grid.vertices().size(); ++v) {
    const Eigen::Vector3d s = grid.position(static_cast<int>(v));
    const double h = height(s);
    if (h > best_height) {
      best_height = h;
      best = s;
    }
  }
  // The height along rays is smooth and unimodal near the grid's best vertex: a compass search converges.
  for (double step = 2.0 / k; step > 1e-10; step *= 0.5) {
    bool improved = true;
    while (improved) {
      improved = false;
      for (int axis = 0; axis < 3; ++axis) {
        for (double sign : {-1.0, 1.0}) {
          Eigen::Vector3d s = best;
          s[axis] += sign * step;
          if (s.cwiseAbs().maxCoeff() <= 0) continue;
          s /= s.cwiseAbs().maxCoeff();  // stay on the cube: the ray is all that matters
          const double h = height(s);
          if (h > best_height) {
            best_height = h;
            best = s;
            improved = true;
          }
        }
      }
    }
  }
  return radialSurfacePoint(sq, best);
}

}  // namespace pcl_haptic
