/*
 * Synthetic contour-following clouds: the paper's printed planar shapes (circle, isosceles triangle, R x C grid,
 * each in a square bounding box, 160 mm by default) traced by a fingertip.
 *
 * Shape frame: the bounding box is [-size/2, size/2]^2 in the x-y plane, z is the plane normal; `pose` maps it into
 * the cloud frame. Circle: radius size/2 about the origin. Triangle: base from (-s/2, -s/2) to (s/2, -s/2), apex
 * (0, s/2) (base angles atan(2) = 63.43 deg). Grid: rows+1 lines y = const and cols+1 lines x = const.
 *
 * Noise model: contour points are drawn uniformly by arc length (sorted along the path, like a trajectory), then
 * get N(0, in_plane_noise^2) on each in-plane axis and N(0, plane_noise^2) along the normal. Outliers replace
 * round(outlier_fraction * points) of the points at random positions in the sequence: uniform in the box
 * [-0.75 s, 0.75 s]^2 x [-0.5 s, 0.5 s] of the shape frame (label 1; contour points have label 0).
 */
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_haptic {

enum class ContourShape { circle, triangle, grid };

/// "circle", "triangle" or "grid"; throws std::invalid_argument otherwise.
ContourShape parseContourShape(const std::string& name);
std::string toString(ContourShape shape);

/// The number of contacts of each shape in the paper's experiment (Bierbaum et al. 2007, Sec. IV-A).
constexpr int paperPointCount(ContourShape shape) {
  return shape == ContourShape::circle ? 245 : shape == ContourShape::triangle ? 259 : 1387;
}

struct ContourSampleOptions {
  ContourShape shape = ContourShape::circle;
  double size = 0.160;          ///< edge of the square bounding box (m)
  int rows = 3, cols = 3;       ///< grid cells
  int points = paperPointCount(ContourShape::circle);  ///< total, outliers included
  double plane_noise = 0.0;     ///< standard deviation along the normal (m)
  double in_plane_noise = 0.0;  ///< standard deviation per in-plane axis (m)
  double outlier_fraction = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< shape frame -> cloud frame
  std::uint32_t seed = 1;
};

/// The exact shape the cloud was drawn from, in the cloud frame.
struct ContourTruth {
  ContourShape shape = ContourShape::circle;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< pose's z axis
  double d = 0.0;                                     ///< normal . p + d = 0
  Eigen::Vector3d center = Eigen::Vector3d::Zero();   ///< bounding-box centre
  double radius = 0.0;                                ///< circle
  std::vector<Eigen::Vector3d> vertices;              ///< triangle, counter-clockwise about the normal
  std::vector<double> side_lengths;                   ///< side i joins vertex i and i+1
  std::vector<double> interior_angles_deg;            ///< at vertex i
  int rows = 0, cols = 0;
  double row_pitch = 0.0, col_pitch = 0.0;            ///< grid: size / rows, size / cols
};

struct ContourSample {
  pcl::PointCloud<pcl::PointXYZL> cloud;  ///< label 0: contour point, 1: outlier
  ContourTruth truth;
};

/// Draws the cloud. Throws std::invalid_argument for non-positive size or points, negative noise, a fraction
/// outside [0, 1], or grid cells < 1.
ContourSample sampleContour(const ContourSampleOptions& options);

/// A random pose: uniform rotation, centre uniform in [-0.3, 0.3] x [-0.3, 0.3] x [0.3, 0.8] m (in front of a camera).
Eigen::Isometry3d randomContourPose(std::uint32_t seed);

/// The pose whose z axis is `normal` (any non-zero vector), rotated by `angle_rad` about it, centred at `center`.
Eigen::Isometry3d contourPose(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double angle_rad);

}  // namespace pcl_haptic
