// pcd_sample_contour: synthetic contour-following clouds of the paper's planar shapes (circle, triangle, grid).
#include "options.h"
#include "steps.h"
#include "tool.h"

#include "pcl_haptic/geometry/contour_sampler.h"
#include "pcl_haptic/io/json_output.h"
#include "pcl_haptic/io/output_files.h"
#include "pcl_haptic/io/pcd_stream.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

namespace {

using namespace pcl_haptic;

Eigen::Vector3d toVector(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

nlohmann::json truthJson(const tools::Tool& tool, const ContourSampleOptions& o, const ContourSample& sample,
                         int outliers) {
  const ContourTruth& t = sample.truth;
  nlohmann::json j = tools::makeGeneratedResult(tool);
  j["shape"] = toString(o.shape);
  j["size"] = o.size;
  j["points"] = sample.cloud.size();
  j["outliers"] = outliers;
  j["plane_noise"] = o.plane_noise;
  j["in_plane_noise"] = o.in_plane_noise;
  j["seed"] = o.seed;
  j["pose"] = {{"center", io::toJson(o.pose.translation())}, {"rotation", io::toJson(o.pose.linear())}};
  j["normal"] = io::toJson(t.normal);
  j["d"] = t.d;
  j["center"] = io::toJson(t.center);
  if (o.shape == ContourShape::circle) j["radius"] = t.radius;
  if (o.shape == ContourShape::triangle) {
    nlohmann::json vertices = nlohmann::json::array();
    for (const auto& v : t.vertices) vertices.push_back(io::toJson(v));
    j["vertices"] = vertices;
    j["side_lengths"] = t.side_lengths;
    j["interior_angles_deg"] = t.interior_angles_deg;
  }
  if (o.shape == ContourShape::grid) {
    j["cells"] = {t.rows, t.cols};
    j["pitch"] = {t.row_pitch, t.col_pitch};
  }
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  tools::Tool tool("pcd_sample_contour",
                   "Sample a contour-following cloud of a planar shape (circle, isosceles triangle, R x C grid) in a "
                   "square bounding box, with Gaussian noise, outliers and any plane pose. Writes x y z label "
                   "(0 contour, 1 outlier).",
                   "pcd_sample_contour --shape triangle --plane-noise 0.006 --outliers 0.1 - | pcd_fit_plane "
                   "--ransac 0.02 --contour polygon --sides 3 -");
  std::string output = "-", shape_name = "circle", encoding_name = "binary_compressed";
  ContourSampleOptions o;
  std::vector<int> cells{3, 3};
  std::vector<double> center{0.0, 0.0, 0.5}, normal{0.0, 0.0, -1.0};
  double angle_deg = 0.0, outlier_fraction = 0.0;
  bool random_pose = false;
  int points = 0;
  auto& app = tool.app();
  tool.addSeedOption();
  auto* output_arg = app.add_option("OUTPUT", output, "Write the cloud to this PCD file, or - for stdout")
                         ->check(tools::kOutputFileOrStdout);
  app.add_option("-o,--output", output, "Write the cloud to this PCD file, or - for stdout (same as OUTPUT)")
      ->check(tools::kOutputFileOrStdout)
      ->excludes(output_arg);
  app.add_option("--shape", shape_name, "circle (diameter = size), triangle (base = height = size) or grid")
      ->check(CLI::IsMember({"circle", "triangle", "grid"}));
  app.add_option("--size", o.size, "Edge of the square bounding box, metres")->check(tools::positiveLength());
  tools::addVectorOption(app, "--cells", cells, 2, "grid: rows,cols of cells",
                         tools::countInRange(1, tools::kMaxGridCells));
  app.add_option("-n,--points", points,
                 "Contour points, outliers not included; 0 = the paper's count (circle 245, triangle 259, grid 1387)")
      ->check(tools::countInRange(0, tools::kMaxGeneratedPoints));
  app.add_option("--plane-noise", o.plane_noise, "Gaussian noise along the plane normal (standard deviation, metres)")
      ->check(tools::nonNegativeLength());
  app.add_option("--in-plane-noise", o.in_plane_noise,
                 "Gaussian noise on each in-plane axis (standard deviation, metres)")
      ->check(tools::nonNegativeLength());
  app.add_option("--outliers", outlier_fraction,
                 "Outliers added to the -n contour points: round(FRACTION * n) more points, uniform in 1.5 size x "
                 "1.5 size x size about the shape")
      ->check(tools::fraction());
  tools::addVectorOption(app, "--center", center, 3, "Centre of the bounding box, metres (x,y,z)",
                         tools::coordinate());
  tools::addVectorOption(app, "--normal", normal, 3,
                         "Plane normal (x,y,z, any length); default faces a camera at the origin",
                         tools::coordinate());
  app.add_option("--angle", angle_deg, "Rotation of the shape about the normal, degrees")
      ->check(tools::finiteNumber());
  app.add_flag("--random-pose", random_pose,
               "Random rotation and a centre in [-0.3,0.3]^2 x [0.3,0.8] m (from --seed), instead of "
               "--center/--normal/--angle");
  // --truth: the name this result had before every tool got --json.
  tools::JsonResult json(app, "--json,--truth");
  app.add_option("--encoding", encoding_name, "Output PCD encoding: ascii, binary, binary_compressed")
      ->check(CLI::IsMember({"ascii", "binary", "binary_compressed"}));

  return tool.run(argc, argv, [&] {
    o.shape = parseContourShape(shape_name);
    if (app.count("--cells") > 0 && o.shape != ContourShape::grid)
      throw tools::usageError("--cells", "only applies to --shape grid");
    if (random_pose)
      for (const char* option : {"--center", "--normal", "--angle"})
        if (app.count(option) > 0) throw tools::usageError(option, "has no effect with --random-pose");
    io::OutputFiles outputs;
    const auto cloud_out = outputs.add("OUTPUT", output);
    json.add(outputs);
    outputs.validate();
    o.rows = cells[0];
    o.cols = cells[1];
    o.seed = tool.seed();
    // --outliers adds to the -n contour points (as in pcd_sample_superquadric); the sampler replaces a fraction of
    // its total, so it gets the total and the exact fraction that reproduces the outlier count.
    const int contour_points = points > 0 ? points : paperPointCount(o.shape);
    const int outliers = static_cast<int>(std::lround(outlier_fraction * contour_points));
    o.points = contour_points + outliers;
    o.outlier_fraction = static_cast<double>(outliers) / o.points;
    if (toVector(normal).norm() == 0) throw tools::usageError("--normal", "must not be zero");
    o.pose = random_pose ? randomContourPose(tool.seed() ^ 0x9e3779b9u)
                         : contourPose(toVector(center), toVector(normal), angle_deg * M_PI / 180.0);
    tools::Step sample_step(tool, "sample");
    const ContourSample sample = sampleContour(o);
    sample_step.done(std::to_string(contour_points) + " " + shape_name + " points + " + std::to_string(outliers) +
                     " outliers");
    tools::Step write_step(tool, "write");
    const nlohmann::json truth = truthJson(tool, o, sample, outliers);
    const auto encoding = io::parseEncoding(encoding_name);
    json.write(outputs, truth);
    outputs.write(cloud_out, [&](std::ostream& os) { io::writePCD(os, sample.cloud, encoding); });
    outputs.commit();
    write_step.done((io::isStdStream(output) ? std::string("<stdout>") : output) +
                    (json.path().empty() ? "" : ", " + json.path()));
    std::ostringstream summary;
    summary << sample.cloud.size() << " points of a " << o.size * 1000 << " mm " << shape_name << " ("
            << outliers << " outliers, noise " << o.plane_noise * 1000 << " mm normal / "
            << o.in_plane_noise * 1000 << " mm in plane)";
    tool.info(summary.str());
  });
}
