/*
 * The one bridge between PCL points and Eigen (double precision): the algorithms work on Eigen vectors, clouds hold
 * PCL points. Modelled on small_gicp's pcl_point_traits: a traits class, specialisable for a point type whose
 * coordinates are not the members x, y, z, and gather functions built on it.
 *
 *   const std::vector<Eigen::Vector3d> points = gatherPoints(*cloud, indices);  // std::vector<Eigen::Vector3d>
 *   const Eigen::Matrix3Xd columns = gatherMatrix(*cloud, indices);             // 3 x N
 *   const Eigen::Vector3d p = toEigen((*cloud)[i]);
 *
 * Every point type of PCL_XYZ_POINT_TYPES works unchanged. Floats widen to double exactly.
 */
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <Eigen/Core>

#include <vector>

namespace pcl_haptic {

/// Coordinates of a point type: get and set x, y, z as double. Specialise for a type without members x, y, z.
template <typename PointT>
struct PointTraits {
  static Eigen::Vector3d position(const PointT& p) { return Eigen::Vector3d(p.x, p.y, p.z); }
  static void setPosition(PointT& p, const Eigen::Vector3d& v) {
    p.x = static_cast<float>(v.x());
    p.y = static_cast<float>(v.y());
    p.z = static_cast<float>(v.z());
  }
};

template <typename PointT>
Eigen::Vector3d toEigen(const PointT& p) {
  return PointTraits<PointT>::position(p);
}

/// A point of type PointT (default-constructed otherwise: other fields as PCL's constructor sets them) at v.
template <typename PointT>
PointT fromEigen(const Eigen::Vector3d& v) {
  PointT p;
  PointTraits<PointT>::setPosition(p, v);
  return p;
}

/// The coordinates of cloud[indices[k]], in the order of `indices`.
template <typename PointT>
std::vector<Eigen::Vector3d> gatherPoints(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(indices.size());
  for (const auto i : indices) out.push_back(toEigen(cloud[i]));
  return out;
}

/// The same as the columns of a 3 x N matrix.
template <typename PointT>
Eigen::Matrix3Xd gatherMatrix(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices) {
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(indices.size()));
  for (std::size_t k = 0; k < indices.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = toEigen(cloud[indices[k]]);
  return out;
}

/// A cloud of PointT holding `points` (an unorganised cloud, width = size, height = 1).
template <typename PointT>
pcl::PointCloud<PointT> cloudFromEigen(const std::vector<Eigen::Vector3d>& points) {
  pcl::PointCloud<PointT> cloud;
  cloud.reserve(points.size());
  for (const auto& p : points) cloud.push_back(fromEigen<PointT>(p));
  return cloud;
}

}  // namespace pcl_haptic
