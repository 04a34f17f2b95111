#include "pcl_haptic/geometry/superquadric_mesh.h"

#include "pcl_haptic/common/point_adapter.h"
#include "pcl_haptic/geometry/superquadric_sampling.h"

#include "cube_grid.h"

#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace pcl_haptic {

pcl::PolygonMesh makeSuperquadricMesh(const Superquadric& sq, const SuperquadricMeshOptions& options) {
  std::string why;
  if (!sq.isValid(&why)) throw std::invalid_argument("makeSuperquadricMesh: invalid superquadric: " + why);
  if (options.resolution < 1 || options.resolution > 1024)
    throw std::invalid_argument("makeSuperquadricMesh: resolution must be in [1, 1024], got " +
                                std::to_string(options.resolution));
  const int k = options.half ? options.resolution + options.resolution % 2 : options.resolution;
  const detail::CubeGrid grid(k);
  const auto& grid_vertices = grid.vertices();

  // Half: keep the triangles whose vertices all have y <= 0 (integer y <= k/2); renumber the vertices used.
  std::vector<int> new_index(grid_vertices.size(), options.half ? -1 : 0);
  std::vector<pcl::Vertices> polygons;
  polygons.reserve(grid.triangles().size());
  for (const auto& triangle : grid.triangles()) {
    if (options.half) {
      bool lower = true;
      for (int v : triangle) lower = lower && 2 * grid_vertices[v].y() <= k;
      if (!lower) continue;
      for (int v : triangle) new_index[v] = 0;
    }
    pcl::Vertices polygon;
    polygon.vertices.assign(triangle.begin(), triangle.end());
    polygons.push_back(std::move(polygon));
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.reserve(grid_vertices.size());
  for (std::size_t v = 0; v < grid_vertices.size(); ++v) {
    if (new_index[v] < 0) continue;
    new_index[v] = static_cast<int>(cloud.size());
    const Eigen::Vector3d p = radialSurfacePoint(sq, grid.position(static_cast<int>(v)));
    cloud.push_back(fromEigen<pcl::PointXYZ>(p));
  }
  for (pcl::Vertices& polygon : polygons) {
    for (auto& v : polygon.vertices) v = static_cast<pcl::index_t>(new_index[v]);
  }
  pcl::PolygonMesh mesh;
  pcl::toPCLPointCloud2(cloud, mesh.cloud);
  mesh.polygons = std::move(polygons);
  return mesh;
}

}  // namespace pcl_haptic
