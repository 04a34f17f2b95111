#include "cube_grid.h"

#include <map>
#include <memory>
#include <stdexcept>
#include <unordered_map>

namespace pcl_haptic {
namespace detail {

CubeGrid::CubeGrid(int k) : k_(k) {
  if (k < 1) throw std::invalid_argument("CubeGrid: k must be >= 1");
  const long long side = k + 1;
  std::unordered_map<long long, int> index;  // integer coordinates -> vertex, so shared edges get one vertex
  index.reserve(static_cast<std::size_t>(6 * k * k + 2));
  auto vertex = [&](const Eigen::Vector3i& c) {
    const long long key = (c.x() * side + c.y()) * side + c.z();
    const auto [it, inserted] = index.emplace(key, static_cast<int>(vertices_.size()));
    if (inserted) vertices_.push_back(c);
    return it->second;
  };
  triangles_.reserve(static_cast<std::size_t>(12 * k * k));
  for (int axis = 0; axis < 3; ++axis) {
    // (u, v, axis) is a right-handed frame, so counter-clockwise in (u, v) faces +axis.
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int positive = 0; positive < 2; ++positive) {
      for (int i = 0; i < k; ++i) {
        for (int j = 0; j < k; ++j) {
          auto corner = [&](int di, int dj) {
            Eigen::Vector3i c;
            c[axis] = positive ? k : 0;
            c[u] = i + di;
            c[v] = j + dj;
            return vertex(c);
          };
          const int c00 = corner(0, 0), c10 = corner(1, 0), c11 = corner(1, 1), c01 = corner(0, 1);
          if (positive) {
            triangles_.push_back({c00, c10, c11});
            triangles_.push_back({c00, c11, c01});
          } else {
            triangles_.push_back({c00, c11, c10});
            triangles_.push_back({c00, c01, c11});
          }
        }
      }
    }
  }
}

const CubeGrid& cachedCubeGrid(int k) {
  thread_local std::map<int, std::unique_ptr<const CubeGrid>> cache;  // per thread: no locking in OpenMP loops
  auto& grid = cache[k];
  if (!grid) grid = std::make_unique<const CubeGrid>(k);
  return *grid;
}

}  // namespace detail
}  // namespace pcl_haptic
