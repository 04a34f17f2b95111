// A minimal pcl_haptic application: read a contact cloud (a file or - for stdin), drop its stray contacts, and fit a
// superquadric standing on the table z = 0. Built against the installed package (scripts/build-consumer).
#include <pcl_haptic/fitting/superquadric_fitter.h>
#include <pcl_haptic/io/json_output.h>
#include <pcl_haptic/io/pcd_stream.h>
#include <pcl_haptic/version.h>

#include <pcl/common/io.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_types.h>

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
    pcl_haptic::io::removeNonFinitePoints(blob);
    // PCL's own filter on the blob (its mean k counts the query point: 8 + 1 averages over 8 neighbours).
    pcl::StatisticalOutlierRemoval<pcl::PCLPointCloud2> filter(/*extract_removed_indices=*/true);
    filter.setInputCloud(pcl::make_shared<pcl::PCLPointCloud2>(blob));
    filter.setMeanK(8 + 1);
    filter.setStddevMulThresh(1.0);
    pcl::PCLPointCloud2 kept;
    filter.filter(kept);
    const std::size_t removed = filter.getRemovedIndices()->size();
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::fromPCLPointCloud2(kept, *cloud);

    pcl_haptic::SuperquadricFitter<pcl::PointXYZ> fitter;
    fitter.setInputCloud(cloud);
    fitter.setSupportPlane(Eigen::Vector4d(0, 0, 1, 0));  // the table, normal up
    pcl_haptic::SuperquadricFitResult fit;
    fitter.compute(fit);

    nlohmann::json result = pcl_haptic::io::makeResult("consumer", argv[1]);
    result["library_version"] = PCL_HAPTIC_VERSION_STRING;
    result["points"] = {{"read", read}, {"kept", cloud->size()}, {"removed", removed}};
    result["model"] = {{"a", pcl_haptic::io::toJson(fit.model.a)},
                       {"epsilon", pcl_haptic::io::toJson(fit.model.epsilon)},
                       {"center", pcl_haptic::io::toJson(fit.model.center)},
                       {"class", pcl_haptic::toString(fit.shape)}};
    result["inliers"] = fit.inliers.size();
    result["rms"] = fit.rms;
    pcl_haptic::io::writeJson(result, std::cout);
  } catch (const std::exception& e) {
    std::cerr << "consumer: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
