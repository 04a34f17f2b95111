// pcd_remove_outliers: drop isolated contact points with PCL's statistical or radius outlier filter.
#include "options.h"
#include "steps.h"
#include "tool.h"

#include "pcl_haptic/io/output_files.h"
#include "pcl_haptic/io/pcd_stream.h"

#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>

#include <pcl/point_types.h>

#include <algorithm>
#include <sstream>

namespace {

// PCL's own outlier filters, instantiated for the x, y, z of the cloud: the tool keeps every other field by copying
// the points at the kept and removed indices. This target is compiled with PCL_NO_PRECOMPILE (tools/CMakeLists.txt):
// PCL's filter, search and k-d tree templates are compiled in here instead of being called in libpcl_filters, whose
// load (it and the four PCL libraries it needs are bound symbol by symbol at start-up) made the tool start 1.6x
// slower than PCL's own tools (bench_startup). The PCLPointCloud2 specialisations live only in that library.
struct Split {
  pcl::Indices kept, removed;  // ascending cloud indices
};

Split split(pcl::FilterIndices<pcl::PointXYZ>& filter, const pcl::PCLPointCloud2& cloud) {
  Split out;
  // PCL 1.13's fromPCLPointCloud2 takes &points[0] even of an empty cloud: undefined behaviour (UBSan aborts on it).
  if (std::size_t{cloud.width} * cloud.height == 0) return out;
  auto xyz = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::fromPCLPointCloud2(cloud, *xyz);
  filter.setInputCloud(xyz);
  filter.filter(out.kept);
  out.removed = *filter.getRemovedIndices();
  std::sort(out.kept.begin(), out.kept.end());
  std::sort(out.removed.begin(), out.removed.end());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pcl_haptic;
  tools::Tool tool("pcd_remove_outliers",
                   "Remove outlier points from a PCD cloud (PCL statistical or radius filter); all fields kept. "
                   "When the cloud goes to a file, a JSON summary goes to stdout (or to --json FILE): points, "
                   "non_finite, kept, removed, method.",
                   "pcd_sample_contour --shape circle --outliers 0.1 - | pcd_remove_outliers - clean.pcd");
  std::string input, output = "-", removed_path, method = "statistical", encoding_name = "binary_compressed";
  int k = 8, min_neighbors = 2;
  double stddev_mult = 1.0, radius = 0.0;
  auto& app = tool.app();
  app.add_option("INPUT", input, "Input PCD file, or - for stdin")->required()->check(tools::kExistingFileOrStdin);
  auto* output_arg = app.add_option("OUTPUT", output, "Write the kept points to this PCD file, or - for stdout")
                         ->check(tools::kOutputFileOrStdout);
  app.add_option("-o,--output", output, "Write the kept points to this PCD file, or - for stdout (same as OUTPUT)")
      ->check(tools::kOutputFileOrStdout)
      ->excludes(output_arg);
  app.add_option("--method", method, "statistical (mean k-NN distance) or radius (neighbour count)")
      ->check(CLI::IsMember({"statistical", "radius"}));
  app.add_option("-k,--mean-k", k, "statistical: number of neighbours to average over")
      ->check(tools::countInRange(1, tools::kMaxNeighbours));
  app.add_option("-s,--stddev", stddev_mult,
                 "statistical: remove points whose mean distance exceeds mean + s * stddev")
      ->check(tools::nonNegative());
  // No default shown: there is none, --method radius needs a radius.
  app.add_option("-r,--radius", radius, "radius: search radius in cloud units (metres); required for radius")
      ->check(tools::positiveLength())
      ->default_str("");
  app.add_option("-n,--min-neighbors", min_neighbors, "radius: keep points with at least n neighbours in radius")
      ->check(tools::countInRange(0, tools::kMaxNeighbours));
  app.add_option("--removed", removed_path, "Write the removed points to this PCD file (or -)")
      ->check(tools::kOutputFileOrStdout);
  tools::JsonResult json(app);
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
    json.add(outputs);
    outputs.validate();
    const std::string name = io::displayName(input);
    tools::Step read_step(tool, "read");
    pcl::PCLPointCloud2 cloud;
    io::readPCD(input, cloud);
    const std::size_t total = cloud.width * cloud.height;
    const std::size_t non_finite = io::removeNonFinitePoints(cloud);
    if (non_finite > 0) tool.warn(std::to_string(non_finite) + " non-finite points dropped");
    read_step.done(name + ": " + std::to_string(total) + " points, " + std::to_string(non_finite) + " non-finite");

    tools::Step filter_step(tool, "filter");
    Split parts;
    if (method == "statistical") {
      pcl::StatisticalOutlierRemoval<pcl::PointXYZ> filter(/*extract_removed_indices=*/true);
      filter.setMeanK(k);
      filter.setStddevMulThresh(stddev_mult);
      parts = split(filter, cloud);
    } else {
      pcl::RadiusOutlierRemoval<pcl::PointXYZ> filter(/*extract_removed_indices=*/true);
      filter.setRadiusSearch(radius);
      filter.setMinNeighborsInRadius(min_neighbors);
      parts = split(filter, cloud);
    }
    filter_step.done(method + ": " + std::to_string(parts.kept.size()) + " kept, " +
                     std::to_string(parts.removed.size()) + " removed");
    nlohmann::json result = tools::makeResult(tool, input);
    result["points"] = cloud.width * cloud.height;
    result["non_finite"] = non_finite;
    result["kept"] = parts.kept.size();
    result["removed"] = parts.removed.size();
    result["method"] = method;
    tools::Step write_step(tool, "write");
    const auto encoding = io::parseEncoding(encoding_name);
    const auto writeSubset = [&](const pcl::Indices& indices) {
      return [&](std::ostream& os) { io::writePCD(os, cloud, indices, encoding); };
    };
    json.write(outputs, result);
    outputs.write(removed_out, writeSubset(parts.removed));
    outputs.write(kept_out, writeSubset(parts.kept));
    outputs.commit();
    write_step.done((io::isStdStream(output) ? std::string("<stdout>") : output) +
                    (removed_path.empty() ? "" : ", " + removed_path) +
                    (json.path().empty() ? "" : ", " + json.path()));
    std::ostringstream summary;
    summary << total << " points read, " << parts.kept.size() << " kept, " << parts.removed.size()
            << " removed as outliers (" << method << "), " << non_finite << " non-finite dropped";
    tool.info(summary.str());
  });
}
