/*
 * Clouds derived from a plane fit, on clouds of any layout (all input fields are kept):
 *   colorByPlaneDistance  the paper's Fig. 5: an `rgb` field, red below the plane, green above (on or above: green),
 *                         brightness growing with |distance| (64 on the plane .. 255 at the largest inlier distance
 *                         and beyond), so that pcl_viewer shows it as is.
 *   projectOntoPlane      x, y, z replaced by the orthogonal projection into the plane, plus float fields u, v:
 *                         the in-plane coordinates along PlaneFitResult::u_axis / v_axis from the centroid.
 * Both expect `plane` computed on exactly this cloud (every point, in order: PlaneFitResult::indices = 0..N-1).
 */
#pragma once

#include "pcl_haptic/fitting/plane_fit.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>

namespace pcl_haptic {

/// The packed rgb (0x00RRGGBB) of a point at `distance` from the plane; `scale` is the distance of full brightness.
std::uint32_t planeDistanceColor(double distance, double scale);

/// `cloud` plus an rgb field (overwritten in place if the cloud already has rgb or rgba).
pcl::PCLPointCloud2 colorByPlaneDistance(const pcl::PCLPointCloud2& cloud, const PlaneFitResult& plane);

/// `cloud` with its points projected into the plane and u, v fields added.
pcl::PCLPointCloud2 projectOntoPlane(const pcl::PCLPointCloud2& cloud, const PlaneFitResult& plane);

/// In-plane coordinates (u, v) of the given points (columns in the order of `indices`).
Eigen::Matrix2Xd inPlaneCoordinates(const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::Indices& indices,
                                    const PlaneFitResult& plane);

}  // namespace pcl_haptic
