// pcd_remove_outliers: drop isolated contact points with PCL's statistical or radius outlier filter.
#include "tool.h"

#include "pcl_haptic/io/pcd_stream.h"

#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>

#include <limits>
#include <sstream>

namespace {

// PCL's filters on pcl::PCLPointCloud2 decide on x, y, z and keep every other field. Three facts of PCL 1.13 shape
// this code (pinned by tests/test_outlier_removal.cpp):
//  - their neighbour counts include the query point itself: mean k = k + 1 averages over k neighbours and
//    min neighbours = n + 1 requires n others, the meaning of -k and -n (and of the PointXYZ filters);
//  - filter(Indices&) of the statistical one writes its removed indices out of bounds: use filter(cloud), then
//    getRemovedIndices() (ascending cloud indices when no indices are set);
//  - the statistical one refuses a multiplier of 0 as "not set"; the smallest positive double gives the same
//    threshold, mean + 0 * stddev, exactly.
struct Split {
  pcl::Indices kept, removed;
};

Split split(pcl::FilterIndices<pcl::PCLPointCloud2>& filter, const pcl::PCLPointCloud2& cloud) {
  Split out;
  const std::size_t n = std::size_t{cloud.width} * cloud.height;
  // PCL 1.13's fromPCLPointCloud2 takes &points[0] even of an empty cloud: undefined behaviour (UBSan aborts on it).
  if (n == 0) return out;
  filter.setInputCloud(pcl::make_shared<pcl::PCLPointCloud2>(cloud));
  pcl::PCLPointCloud2 filtered;
  filter.filter(filtered);
  out.removed = *filter.getRemovedIndices();
  std::vector<bool> is_removed(n, false);
  for (const auto i : out.removed) is_removed[i] = true;
  for (std::size_t i = 0; i < n; ++i)
    if (!is_removed[i]) out.kept.push_back(static_cast<pcl::index_t>(i));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pcl_haptic;
  tools::Tool tool("pcd_remove_outliers",
                   "Remove outlier points from a PCD cloud (PCL statistical or radius filter); all fields kept.",
                   "pcd_sample_contour --shape circle --outliers 0.1 - | pcd_remove_outliers - clean.pcd");
  std::string input, output = "-", removed_path, method = "statistical", encoding_name = "binary_compressed";
  int k = 8, min_neighbors = 2;
  double stddev_mult = 1.0, radius = 0.0;
  auto& app = tool.app();
  app.add_option("INPUT", input, "Input PCD file, or - for stdin")->required()->check(tools::kExistingFileOrStdin);
  app.add_option("OUTPUT", output, "Output PCD file, or - for stdout");
  app.add_option("-o,--output", output, "Same as OUTPUT");
  app.add_option("--method", method, "statistical (mean k-NN distance) or radius (neighbour count)")
      ->check(CLI::IsMember({"statistical", "radius"}));
  app.add_option("-k,--mean-k", k, "statistical: number of neighbours to average over")->check(CLI::PositiveNumber);
  app.add_option("-s,--stddev", stddev_mult,
                 "statistical: remove points whose mean distance exceeds mean + s * stddev")
      ->check(CLI::NonNegativeNumber);
  app.add_option("-r,--radius", radius, "radius: search radius in cloud units (metres); required for radius")
      ->check(CLI::PositiveNumber);
  app.add_option("-n,--min-neighbors", min_neighbors, "radius: keep points with at least n neighbours in radius")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--removed", removed_path, "Also write the removed points to this PCD file (or -)");
  app.add_option("--encoding", encoding_name, "Output PCD encoding: ascii, binary, binary_compressed")
      ->check(CLI::IsMember({"ascii", "binary", "binary_compressed"}));

  return tool.run(argc, argv, [&] {
    if (method == "radius" && !(radius > 0)) throw tools::usageError("--radius", "is required for --method radius");
    if (output == "-" && removed_path == "-") throw tools::usageError("--removed", "cannot be stdout when OUTPUT is stdout");
    pcl::PCLPointCloud2 cloud;
    io::readPCD(input, cloud);
    const std::size_t total = cloud.width * cloud.height;
    const std::size_t non_finite = io::removeNonFinitePoints(cloud);
    if (non_finite > 0) tool.warn(std::to_string(non_finite) + " non-finite points dropped");

    Split result;
    if (method == "statistical") {
      pcl::StatisticalOutlierRemoval<pcl::PCLPointCloud2> filter(/*extract_removed_indices=*/true);
      filter.setMeanK(k + 1);
      filter.setStddevMulThresh(stddev_mult > 0 ? stddev_mult : std::numeric_limits<double>::denorm_min());
      result = split(filter, cloud);
    } else {
      pcl::RadiusOutlierRemoval<pcl::PCLPointCloud2> filter(/*extract_removed_indices=*/true);
      filter.setRadiusSearch(radius);
      filter.setMinNeighborsInRadius(min_neighbors + 1);
      result = split(filter, cloud);
    }
    const auto encoding = io::parseEncoding(encoding_name);
    io::writePCD(output, cloud, result.kept, encoding);
    if (!removed_path.empty()) io::writePCD(removed_path, cloud, result.removed, encoding);
    std::ostringstream summary;
    summary << total << " points read, " << result.kept.size() << " kept, " << result.removed.size()
            << " removed as outliers (" << method << "), " << non_finite << " non-finite dropped";
    tool.info(summary.str());
  });
}
