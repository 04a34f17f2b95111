// pcd_sample_contour: synthetic contour-following clouds of the paper's planar shapes (circle, triangle, grid).
#include "tool.h"

#include "pcl_haptic/geometry/contour_sampler.h"
#include "pcl_haptic/io/json_output.h"
#include "pcl_haptic/io/pcd_stream.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

namespace {

using namespace pcl_haptic;

Eigen::Vector3d toVector(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

nlohmann::json truthJson(const ContourSampleOptions& o, const ContourSample& sample) {
  const ContourTruth& t = sample.truth;
  nlohmann::json j = io::makeResult("pcd_sample_contour", "");
  j.erase("input");
  j["shape"] = toString(o.shape);
  j["size"] = o.size;
  j["points"] = sample.cloud.size();
  j["outliers"] = static_cast<int>(std::lround(o.outlier_fraction * o.points));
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
  std::string output = "-", shape_name = "circle", encoding_name = "binary_compressed", truth_path;
  ContourSampleOptions o;
  std::vector<int> cells{3, 3};
  std::vector<double> center{0.0, 0.0, 0.5}, normal{0.0, 0.0, -1.0};
  double angle_deg = 0.0;
  bool random_pose = false;
  int points = 0;
  auto& app = tool.app();
  tool.addSeedOption();
  app.add_option("OUTPUT", output, "Output PCD file, or - for stdout");
  app.add_option("-o,--output", output, "Same as OUTPUT");
  app.add_option("--shape", shape_name, "circle (diameter = size), triangle (base = height = size) or grid")
      ->check(CLI::IsMember({"circle", "triangle", "grid"}));
  app.add_option("--size", o.size, "Edge of the square bounding box, metres")->check(CLI::PositiveNumber);
  app.add_option("--cells", cells, "grid: rows,cols of cells")->delimiter(',')->expected(2)->check(CLI::PositiveNumber);
  app.add_option("-n,--points", points,
                 "Number of points, outliers included; 0 = the paper's count (circle 245, triangle 259, grid 1387)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--plane-noise", o.plane_noise, "Gaussian noise along the plane normal (standard deviation, metres)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--in-plane-noise", o.in_plane_noise,
                 "Gaussian noise on each in-plane axis (standard deviation, metres)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--outliers", o.outlier_fraction,
                 "Fraction of the points replaced by outliers, uniform in 1.5 size x 1.5 size x size about the shape")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--center", center, "Centre of the bounding box, metres (x,y,z)")->delimiter(',')->expected(3);
  app.add_option("--normal", normal, "Plane normal (x,y,z, any length); default faces a camera at the origin")
      ->delimiter(',')->expected(3);
  app.add_option("--angle", angle_deg, "Rotation of the shape about the normal, degrees");
  app.add_flag("--random-pose", random_pose,
               "Random rotation and a centre in [-0.3,0.3]^2 x [0.3,0.8] m (from --seed); overrides the pose options");
  app.add_option("--truth", truth_path, "Also write the true shape as JSON to this file");
  app.add_option("--encoding", encoding_name, "Output PCD encoding: ascii, binary, binary_compressed")
      ->check(CLI::IsMember({"ascii", "binary", "binary_compressed"}));

  return tool.run(argc, argv, [&] {
    o.shape = parseContourShape(shape_name);
    o.rows = cells[0];
    o.cols = cells[1];
    o.seed = tool.seed();
    o.points = points > 0 ? points : paperPointCount(o.shape);
    if (toVector(normal).norm() == 0) throw tools::usageError("--normal", "must not be zero");
    o.pose = random_pose ? randomContourPose(tool.seed() ^ 0x9e3779b9u)
                         : contourPose(toVector(center), toVector(normal), angle_deg * M_PI / 180.0);
    const ContourSample sample = sampleContour(o);
    io::writePCD(output, sample.cloud, io::parseEncoding(encoding_name));
    const nlohmann::json truth = truthJson(o, sample);
    if (!truth_path.empty())
      io::writeFileAtomically(truth_path, [&](std::ostream& os) { io::writeJson(truth, os); });
    if (!io::isStdStream(output)) io::writeJson(truth, std::cout);
    std::ostringstream summary;
    summary << sample.cloud.size() << " points of a " << o.size * 1000 << " mm " << shape_name << " ("
            << truth["outliers"].get<int>() << " outliers, noise " << o.plane_noise * 1000 << " mm normal / "
            << o.in_plane_noise * 1000 << " mm in plane)";
    tool.info(summary.str());
  });
}
