// Private: the surface of the cube [-1, 1]^3 cut into k x k squares per face and triangulated, with every vertex
// stored once (faces share their edge and corner vertices). The parameter domain of the superquadric sampler and
// mesh: no poles, no seams, and triangles ordered counter-clockwise seen from outside the cube.
#pragma once

#include <Eigen/Core>

#include <array>
#include <vector>

namespace pcl_haptic {
namespace detail {

class CubeGrid {
 public:
  /// k >= 1 squares along each face edge: 6 k^2 + 2 vertices, 12 k^2 triangles.
  explicit CubeGrid(int k);

  int cellsPerEdge() const { return k_; }
  /// Integer coordinates of each vertex, each in [0, k].
  const std::vector<Eigen::Vector3i>& vertices() const { return vertices_; }
  /// Vertex position on the cube [-1, 1]^3.
  Eigen::Vector3d position(int vertex) const { return vertices_[vertex].cast<double>() * (2.0 / k_) - Eigen::Vector3d::Ones(); }
  /// Vertex indices, counter-clockwise seen from outside (outward normals).
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }

 private:
  int k_;
  std::vector<Eigen::Vector3i> vertices_;
  std::vector<std::array<int, 3>> triangles_;
};

/// The grid for k, built once per thread and kept (samplers call this for every draw; k <= 128 there).
const CubeGrid& cachedCubeGrid(int k);

}  // namespace detail
}  // namespace pcl_haptic
