// pcd_remove_outliers: drop isolated contact points with PCL's statistical or radius outlier filter.
#include "tool.h"

#include "pcl_haptic/filters/outlier_removal.h"
#include "pcl_haptic/io/output_files.h"
#include "pcl_haptic/io/pcd_stream.h"

#include <sstream>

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
  auto* output_arg = app.add_option("OUTPUT", output, "Output PCD file, or - for stdout")
                         ->check(tools::kOutputFileOrStdout);
  app.add_option("-o,--output", output, "Same as OUTPUT")->check(tools::kOutputFileOrStdout)->excludes(output_arg);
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
  app.add_option("--removed", removed_path, "Also write the removed points to this PCD file (or -)")
      ->check(tools::kOutputFileOrStdout);
  app.add_option("--encoding", encoding_name, "Output PCD encoding: ascii, binary, binary_compressed")
      ->check(CLI::IsMember({"ascii", "binary", "binary_compressed"}));

  return tool.run(argc, argv, [&] {
    if (method == "radius" && !(radius > 0)) throw tools::usageError("--radius", "is required for --method radius");
    // Options that would silently do nothing are refused, so that a typo in --method is not a different filter.
    for (const char* option : {"--radius", "--min-neighbors"})
      if (app.count(option) > 0 && method != "radius")
        throw tools::usageError(option, "only applies to --method radius");
    for (const char* option : {"--mean-k", "--stddev"})
      if (app.count(option) > 0 && method != "statistical")
        throw tools::usageError(option, "only applies to --method statistical");
    io::OutputFiles outputs;
    const auto kept_out = outputs.add("OUTPUT", output);
    const auto removed_out = outputs.add("--removed", removed_path);
    outputs.validate();
    pcl::PCLPointCloud2 cloud;
    io::readPCD(input, cloud);
    const std::size_t total = cloud.width * cloud.height;
    const std::size_t non_finite = io::removeNonFinitePoints(cloud);
    if (non_finite > 0) tool.warn(std::to_string(non_finite) + " non-finite points dropped");

    const OutlierSplit split = method == "statistical" ? splitStatisticalOutliers(cloud, k, stddev_mult)
                                                       : splitRadiusOutliers(cloud, radius, min_neighbors);
    const auto encoding = io::parseEncoding(encoding_name);
    const auto writeSubset = [&](const pcl::Indices& indices) {
      return [&](std::ostream& os) { io::writePCD(os, cloud, indices, encoding); };
    };
    outputs.write(removed_out, writeSubset(split.removed));
    outputs.write(kept_out, writeSubset(split.kept));
    outputs.commit();
    std::ostringstream summary;
    summary << total << " points read, " << split.kept.size() << " kept, " << split.removed.size()
            << " removed as outliers (" << method << "), " << non_finite << " non-finite dropped";
    tool.info(summary.str());
  });
}
