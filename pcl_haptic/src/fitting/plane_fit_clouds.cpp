#include "pcl_haptic/fitting/plane_fit_clouds.h"

#include "pcl_haptic/common/point_adapter.h"

#include <pcl/common/io.h>
#include <pcl/conversions.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace pcl_haptic {
namespace {

void checkMatches(const pcl::PCLPointCloud2& cloud, const PlaneFitResult& plane) {
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (plane.distances.size() != n)
    throw std::invalid_argument("the plane was fitted to " + std::to_string(plane.distances.size()) +
                                " points, the cloud has " + std::to_string(n));
}

int fieldIndex(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  for (std::size_t i = 0; i < cloud.fields.size(); ++i)
    if (cloud.fields[i].name == name) return static_cast<int>(i);
  return -1;
}

// Writes v into a float32 or float64 field of point i.
void setCoordinate(pcl::PCLPointCloud2& cloud, const pcl::PCLPointField& field, std::size_t i, double v) {
  std::uint8_t* at = cloud.data.data() + i * cloud.point_step + field.offset;
  if (field.datatype == pcl::PCLPointField::FLOAT64) {
    std::memcpy(at, &v, sizeof v);
  } else {
    const float f = static_cast<float>(v);
    std::memcpy(at, &f, sizeof f);
  }
}

}  // namespace

std::uint32_t planeDistanceColor(double distance, double scale) {
  const double relative = scale > 0 ? std::min(1.0, std::abs(distance) / scale) : 0.0;
  const auto level = static_cast<std::uint32_t>(std::lround(64 + 191 * relative));
  return distance < 0 ? level << 16 : level << 8;
}

pcl::PCLPointCloud2 colorByPlaneDistance(const pcl::PCLPointCloud2& cloud, const PlaneFitResult& plane) {
  checkMatches(cloud, plane);
  const double scale = std::max(std::abs(plane.min_distance), std::abs(plane.max_distance));
  int existing = fieldIndex(cloud, "rgb");
  if (existing < 0) existing = fieldIndex(cloud, "rgba");
  if (existing >= 0 && cloud.fields[existing].count == 1 &&
      pcl::getFieldSize(cloud.fields[existing].datatype) == 4) {
    pcl::PCLPointCloud2 out = cloud;
    const std::uint32_t alpha = cloud.fields[existing].name == "rgba" ? 0xff000000u : 0u;
    for (std::size_t i = 0; i < plane.distances.size(); ++i) {
      const std::uint32_t rgb = planeDistanceColor(plane.distances[i], scale) | alpha;
      std::memcpy(out.data.data() + i * out.point_step + out.fields[existing].offset, &rgb, sizeof rgb);
    }
    return out;
  }
  if (existing >= 0) throw std::invalid_argument("the cloud's colour field is not a packed 4-byte rgb");
  // A one-field cloud "rgb" (float32 holding the packed colour, PCL's convention) joined to the input's fields.
  pcl::PCLPointCloud2 rgb_only, out;
  pcl::PCLPointField field;
  field.name = "rgb";
  field.offset = 0;
  field.datatype = pcl::PCLPointField::FLOAT32;
  field.count = 1;
  rgb_only.fields = {field};
  rgb_only.width = cloud.width;
  rgb_only.height = cloud.height;
  rgb_only.point_step = 4;
  rgb_only.row_step = 4 * cloud.width;
  rgb_only.is_dense = cloud.is_dense;
  rgb_only.data.resize(4 * plane.distances.size());
  for (std::size_t i = 0; i < plane.distances.size(); ++i) {
    const std::uint32_t rgb = planeDistanceColor(plane.distances[i], scale);
    std::memcpy(rgb_only.data.data() + 4 * i, &rgb, sizeof rgb);
  }
  // PCL lists the second cloud's fields first: this order gives x y z ... rgb.
  if (!pcl::concatenateFields(rgb_only, cloud, out)) throw std::runtime_error("cannot add the rgb field");
  return out;
}

pcl::PCLPointCloud2 projectOntoPlane(const pcl::PCLPointCloud2& cloud, const PlaneFitResult& plane) {
  checkMatches(cloud, plane);
  if (fieldIndex(cloud, "u") >= 0 || fieldIndex(cloud, "v") >= 0)
    throw std::invalid_argument("the cloud already has a u or v field");
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::fromPCLPointCloud2(cloud, xyz);
  pcl::PCLPointCloud2 projected = cloud;
  const int fx = fieldIndex(cloud, "x"), fy = fieldIndex(cloud, "y"), fz = fieldIndex(cloud, "z");
  pcl::PointCloud<pcl::PointUV> uv;
  uv.resize(xyz.size());
  uv.width = cloud.width;
  uv.height = cloud.height;
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    const Eigen::Vector3d p = plane.project(toEigen(xyz[i]));
    setCoordinate(projected, cloud.fields[fx], i, p.x());
    setCoordinate(projected, cloud.fields[fy], i, p.y());
    setCoordinate(projected, cloud.fields[fz], i, p.z());
    const Eigen::Vector2d q = plane.toPlane(p);
    uv[i].u = static_cast<float>(q.x());
    uv[i].v = static_cast<float>(q.y());
  }
  pcl::PCLPointCloud2 uv_blob, out;
  pcl::toPCLPointCloud2(uv, uv_blob);
  if (!pcl::concatenateFields(uv_blob, projected, out)) throw std::runtime_error("cannot add the u, v fields");
  return out;
}

Eigen::Matrix2Xd inPlaneCoordinates(const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::Indices& indices,
                                    const PlaneFitResult& plane) {
  Eigen::Matrix2Xd uv(2, indices.size());
  for (std::size_t i = 0; i < indices.size(); ++i)
    uv.col(i) = plane.toPlane(toEigen(cloud[indices[i]]));
  return uv;
}

}  // namespace pcl_haptic
