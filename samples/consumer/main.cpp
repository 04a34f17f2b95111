// A minimal pcl_haptic application: read a contact cloud (a file or - for stdin), drop its outliers, and measure how
// far the remaining points are from a superquadric. Built against the installed package (scripts/build-consumer).
#include <pcl_haptic/filters/outlier_removal.h>
#include <pcl_haptic/geometry/superquadric.h>
#include <pcl_haptic/io/json_output.h>
#include <pcl_haptic/io/pcd_stream.h>
#include <pcl_haptic/version.h>

#include <pcl/common/io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer INPUT.pcd|-\n";
    return 2;
  }
  try {
    pcl::PCLPointCloud2 blob;
    pcl_haptic::io::readPCD(argv[1], blob);
    const std::size_t read = blob.width * blob.height;
    const std::size_t non_finite = pcl_haptic::io::removeNonFinitePoints(blob);
    const pcl_haptic::OutlierSplit split = pcl_haptic::splitStatisticalOutliers(blob, 8, 1.0);
    pcl::PCLPointCloud2 kept_blob;
    pcl::copyPointCloud(blob, split.kept, kept_blob);
    pcl::PointCloud<pcl::PointXYZ> kept;
    pcl::fromPCLPointCloud2(kept_blob, kept);
    if (kept.empty()) throw std::runtime_error(std::string(argv[1]) + ": no points left after outlier removal");

    // A box-like superquadric around the points' bounding box (to become a fitted model once fitting lands).
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
    for (const auto& p : kept) {
      lo = lo.cwiseMin(p.getVector3fMap().cast<double>());
      hi = hi.cwiseMax(p.getVector3fMap().cast<double>());
    }
    pcl_haptic::Superquadric model;
    model.center = (lo + hi) / 2;
    model.size = ((hi - lo) / 2).cwiseMax(1e-6);
    model.epsilon = Eigen::Vector2d(0.2, 0.2);
    double sum_sq = 0;
    for (const auto& p : kept) sum_sq += std::pow(model.signedRadialDistance(p.getVector3fMap().cast<double>()), 2);

    nlohmann::json result = pcl_haptic::io::makeResult("consumer", argv[1]);
    result["library_version"] = PCL_HAPTIC_VERSION_STRING;
    result["points"] = {{"read", read}, {"non_finite", non_finite},
                        {"kept", split.kept.size()},
                        {"removed", split.removed.size()}};
    result["model"] = {{"center", pcl_haptic::io::toJson(model.center)}, {"size", pcl_haptic::io::toJson(model.size)}};
    result["rms_radial_distance"] = std::sqrt(sum_sq / static_cast<double>(kept.size()));
    pcl_haptic::io::writeJson(result, std::cout);
  } catch (const std::exception& e) {
    std::cerr << "consumer: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
