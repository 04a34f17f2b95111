// The fit-quality measures of one cloud's superquadric fit, for calibrating the limits in fit_quality.h on clouds
// made by the tools (pcd_sample_superquadric, tests/e2e/quality_clouds.sh).
// Usage: measure_fit_quality CLOUD.pcd [a,b,c,d (support plane)] [threshold]
#include "pcl_haptic/fitting/fit_quality.h"
#include "pcl_haptic/fitting/superquadric_fitter.h"
#include "pcl_haptic/io/pcd_stream.h"

#include <pcl/point_types.h>

#include <cstdio>
#include <cstdlib>
#include <string>

using namespace pcl_haptic;

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: %s CLOUD.pcd [a,b,c,d] [threshold]\n", argv[0]);
    return 2;
  }
  pcl::PCLPointCloud2 blob;
  io::readPCD(argv[1], blob);
  // An organised cloud is a range image in its sensor's frame (as pcd_fit_superquadric assumes).
  const std::optional<Eigen::Vector3d> sensor =
      blob.height > 1 ? std::optional<Eigen::Vector3d>(Eigen::Vector3d::Zero()) : std::nullopt;
  io::removeNonFinitePoints(blob);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  std::vector<Eigen::Vector3d> points;
  for (const auto& p : cloud) points.emplace_back(p.x, p.y, p.z);
  SuperquadricFitOptions options;
  if (argc > 2 && std::string(argv[2]) != "-") {
    Eigen::Vector4d plane;
    if (std::sscanf(argv[2], "%lf,%lf,%lf,%lf", &plane[0], &plane[1], &plane[2], &plane[3]) != 4) return 2;
    options.support_plane = plane;
  }
  if (argc > 3) options.threshold = std::atof(argv[3]);
  const SuperquadricFitResult fit = fitSuperquadric(points, options);
  std::printf("%s: %s, a = %.3g %.3g %.3g, %zu / %zu inliers\n  %s\n", argv[1], toString(fit.shape).c_str(),
              fit.model.a[0], fit.model.a[1], fit.model.a[2], fit.inliers.size(), points.size(),
              toString(measureSuperquadricFit(points, fit, options.support_plane, sensor)).c_str());
  for (const auto& r : assessSuperquadricFit(points, fit, options.support_plane, sensor).reasons)
    std::printf("  - %s\n", r.c_str());
  return 0;
}
