// pcd_fit_plane: the paper's PCA plane and sigma, optionally robust (RANSAC), Fig. 5 colouring, in-plane contours.
#include "fit_quality_report.h"
#include "options.h"
#include "steps.h"
#include "tool.h"

#include "pcl_haptic/common/pcl_console.h"
#include "pcl_haptic/fitting/contour_fit.h"
#include "pcl_haptic/fitting/plane_fit.h"
#include "pcl_haptic/fitting/plane_fit_clouds.h"
#include "pcl_haptic/io/json_output.h"
#include "pcl_haptic/io/output_files.h"
#include "pcl_haptic/io/pcd_stream.h"

#include <pcl/point_types.h>

#include <iomanip>
#include <stdexcept>
#include <iostream>
#include <sstream>
#include <vector>

namespace {

using namespace pcl_haptic;

/// --ransac-iterations at most: 1e8 tries cost minutes, far past where RANSAC stops finding better planes.
constexpr long long kMaxRansacIterations = 100'000'000;

nlohmann::json points3d(const std::vector<Eigen::Vector2d>& uv, const PlaneFitResult& plane) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : uv) out.push_back(io::toJson(plane.fromPlane(p)));
  return out;
}

nlohmann::json points2d(const std::vector<Eigen::Vector2d>& uv) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : uv) out.push_back(io::toJson(p));
  return out;
}

std::string mm(double metres) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(2) << metres * 1000;
  return os.str();
}

std::string joinMm(const std::vector<double>& values) {
  std::string out;
  for (const double v : values) out += (out.empty() ? "" : ", ") + mm(v);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  tools::Tool tool("pcd_fit_plane",
                   "Fit the PCA plane of a cloud (normal = smallest eigenvector, oriented towards the viewpoint) and "
                   "report sigma, the standard deviation of the point-to-plane distances, as JSON on stdout or "
                   "--json FILE (metres); optionally robust, coloured/projected clouds and an in-plane contour "
                   "primitive. A summary in millimetres goes to stderr.",
                   "pcd_sample_contour --shape circle --plane-noise 0.005 - | pcd_fit_plane --contour circle "
                   "--colored fig5.pcd -");
  std::string input, colored_path, projected_path, contour, encoding_name = "binary_compressed";
  double ransac = 0.0, contour_threshold = 0.0;
  int ransac_iterations = 1000, sides = 3;
  std::vector<double> viewpoint{0.0, 0.0, 0.0};
  std::vector<int> cells{3, 3};
  auto& app = tool.app();
  app.add_option("INPUT", input, "Input PCD file, or - for stdin")->required()->check(tools::kExistingFileOrStdin);
  app.add_option("--ransac", ransac,
                 "Robust mode: PCL plane RANSAC with this inlier distance (metres) first, then the PCA on its "
                 "inliers; 0 = off")
      ->check(tools::nonNegativeLength());
  app.add_option("--ransac-iterations", ransac_iterations, "RANSAC iterations at most")
      ->check(tools::countInRange(1, kMaxRansacIterations));
  tools::addVectorOption(app, "--viewpoint", viewpoint, 3,
                         "The normal points towards this point (x,y,z, metres), e.g. the camera", tools::coordinate());
  app.add_option("--colored", colored_path,
                 "Write the input with an rgb field (red below the plane, green above, brighter = farther; Fig. 5)")
      ->check(tools::kOutputFileOrStdout);
  app.add_option("--projected", projected_path, "Write the points projected into the plane, with u, v fields")
      ->check(tools::kOutputFileOrStdout);
  app.add_option("--contour", contour, "Fit an in-plane contour to the (inlier) points: circle, polygon or grid")
      ->check(CLI::IsMember({"circle", "polygon", "grid"}));
  app.add_option("--sides", sides, "polygon: number of sides")->check(tools::countInRange(3, 64));
  tools::addVectorOption(app, "--cells", cells, 2, "grid: rows,cols of cells",
                         tools::countInRange(1, tools::kMaxGridCells));
  app.add_option("--contour-threshold", contour_threshold,
                 "Inlier distance to the contour (metres); 0 = max(3 sigma, 1 % of the in-plane extent)")
      ->check(tools::nonNegativeLength());
  app.add_option("--encoding", encoding_name, "Encoding of the written clouds: ascii, binary, binary_compressed")
      ->check(CLI::IsMember({"ascii", "binary", "binary_compressed"}));
  tools::JsonResult json(app);

  return tool.run(argc, argv, [&] {
    if (io::isStdStream(colored_path) || io::isStdStream(projected_path))
      throw tools::usageError("--colored/--projected", "need a file: stdout carries the JSON result");
    // Options that would silently do nothing are refused (a forgotten --contour is not a silent plane-only run).
    const auto onlyWith = [&](const char* option, bool applies, const std::string& condition) {
      if (app.count(option) > 0 && !applies) throw tools::usageError(option, "only applies with " + condition);
    };
    onlyWith("--ransac-iterations", ransac > 0, "--ransac DISTANCE > 0");
    onlyWith("--sides", contour == "polygon", "--contour polygon");
    onlyWith("--cells", contour == "grid", "--contour grid");
    onlyWith("--contour-threshold", !contour.empty(), "--contour");
    onlyWith("--encoding", !colored_path.empty() || !projected_path.empty(), "--colored or --projected");
    io::OutputFiles outputs;
    const auto colored_out = outputs.add("--colored", colored_path);
    const auto projected_out = outputs.add("--projected", projected_path);
    json.add(outputs);
    outputs.validate();
    tools::Step read_step(tool, "read");
    pcl::PCLPointCloud2 blob;
    io::readPCD(input, blob);
    const std::string name = io::displayName(input);
    const std::size_t total = blob.width * blob.height;
    const std::size_t non_finite = io::removeNonFinitePoints(blob);
    if (non_finite > 0) tool.warn(std::to_string(non_finite) + " non-finite points dropped");
    read_step.done(name + ": " + std::to_string(total) + " points, " + std::to_string(non_finite) + " non-finite");
    // PCL 1.13's fromPCLPointCloud2 indexes element 0 of an empty cloud (UBSan): say what is wrong first.
    if (blob.width * blob.height == 0) throw std::runtime_error(name + ": a plane needs at least 3 points, got 0");
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::fromPCLPointCloud2(blob, *cloud);

    PlaneFitter<pcl::PointXYZ> fit;
    fit.setInputCloud(cloud);
    fit.setViewPoint({viewpoint[0], viewpoint[1], viewpoint[2]});
    fit.setRansacDistanceThreshold(ransac);
    fit.setRansacMaxIterations(ransac_iterations);
    PlaneFitResult plane;
    tools::Step fit_step(tool, "fit");
    try {
      fit.compute(plane);
    } catch (const PlaneFitError& e) {
      throw std::runtime_error(name + ": " + e.what());
    }
    fit_step.done((ransac > 0 ? "RANSAC " + tools::readable(ransac) + " m + PCA: " : std::string("PCA: ")) +
                  std::to_string(plane.inliers.size()) + " inliers, sigma " + mm(plane.sigma) + " mm");

    nlohmann::json j = tools::makeResult(tool, input);
    j["points"] = plane.indices.size();
    j["non_finite"] = non_finite;
    j["inliers"] = plane.inliers.size();
    j["outliers"] = plane.outliers.size();
    j["ransac_distance"] = ransac > 0 ? nlohmann::json(ransac) : nlohmann::json(nullptr);
    j["normal"] = io::toJson(plane.normal);
    j["d"] = plane.d;
    j["coefficients"] = io::toJson(plane.coefficients());
    j["centroid"] = io::toJson(plane.centroid);
    j["viewpoint"] = viewpoint;
    j["sigma"] = plane.sigma;
    j["min_distance"] = plane.min_distance;
    j["max_distance"] = plane.max_distance;
    j["eigenvalues"] = io::toJson(plane.eigenvalues);
    j["flatness"] = plane.flatness;
    j["u_axis"] = io::toJson(plane.u_axis);
    j["v_axis"] = io::toJson(plane.v_axis);
    tool.info(std::to_string(plane.indices.size()) + " points, " + std::to_string(plane.inliers.size()) +
              " inliers: sigma " + mm(plane.sigma) + " mm, distances " + mm(plane.min_distance) + " .. " +
              mm(plane.max_distance) + " mm, flatness " + std::to_string(plane.flatness));

    FitQuality quality = assessPlaneFit(plane);
    // The contour's verdict joins the plane's: one "quality" for everything the run reports.
    auto addContourQuality = [&](const FitQuality& q) {
      for (const auto& reason : q.reasons) quality.fail(reason);
    };
    if (!contour.empty()) {
      tools::Step contour_step(tool, "contour");
      ContourFitOptions options;
      options.threshold = contour_threshold > 0 ? contour_threshold : defaultContourThreshold(plane);
      const Eigen::Matrix2Xd uv = inPlaneCoordinates(*cloud, plane.inliers, plane);
      nlohmann::json c = {{"shape", contour}, {"threshold", options.threshold}, {"points", uv.cols()}};
      // The fits try hypotheses that may find no line, which PCL logs as errors; a ContourFitError says what failed.
      const ScopedPclVerbosity quiet(pcl::console::L_ALWAYS);
      try {
        if (contour == "circle") {
          const CircleContour circle = fitCircle(uv, options, plane.inliers);
          addContourQuality(assessContourFit(circle, static_cast<std::size_t>(uv.cols()), options.threshold));
          c["center"] = io::toJson(plane.fromPlane(circle.center));
          c["center_uv"] = io::toJson(circle.center);
          c["radius"] = circle.radius;
          c["rms"] = circle.rms;
          c["coverage"] = circle.coverage;
          c["inliers"] = circle.inliers.size();
          tool.info("circle: radius " + mm(circle.radius) + " mm, radial RMS " + mm(circle.rms) + " mm, " +
                    std::to_string(circle.inliers.size()) + " inliers");
        } else if (contour == "polygon") {
          const PolygonContour polygon = fitPolygon(uv, sides, options, plane.inliers);
          addContourQuality(assessContourFit(polygon, static_cast<std::size_t>(uv.cols()), options.threshold));
          c["sides"] = sides;
          c["vertices"] = points3d(polygon.vertices, plane);
          c["vertices_uv"] = points2d(polygon.vertices);
          c["side_lengths"] = polygon.side_lengths;
          c["interior_angles_deg"] = polygon.interior_angles_deg;
          c["rms"] = polygon.rms;
          c["coverage"] = polygon.coverage;
          c["inliers"] = polygon.inliers.size();
          std::ostringstream angles;
          for (const double a : polygon.interior_angles_deg) angles << (angles.tellp() > 0 ? ", " : "") << std::fixed << std::setprecision(2) << a;
          tool.info("polygon: sides " + joinMm(polygon.side_lengths) + " mm, angles " + angles.str() +
                    " deg, RMS " + mm(polygon.rms) + " mm");
        } else {
          const GridContour grid = fitGrid(uv, cells[0], cells[1], options, plane.inliers);
          addContourQuality(assessContourFit(grid, static_cast<std::size_t>(uv.cols()), options.threshold));
          const std::vector<Eigen::Vector2d> corners(grid.corners.begin(), grid.corners.end());
          const Eigen::Vector3d origin = plane.fromPlane(Eigen::Vector2d::Zero());
          c["cells"] = {grid.rows, grid.cols};
          c["pitch"] = {grid.pitch[0], grid.pitch[1]};
          c["spacings"] = {grid.spacings[0], grid.spacings[1]};
          c["angle_deg"] = grid.angle_deg;
          c["directions"] = {io::toJson(Eigen::Vector3d(plane.fromPlane(grid.directions[0]) - origin)),
                             io::toJson(Eigen::Vector3d(plane.fromPlane(grid.directions[1]) - origin))};
          c["corners"] = points3d(corners, plane);
          c["rms"] = grid.rms;
          c["coverage"] = grid.coverage;
          c["inliers"] = grid.inliers.size();
          std::ostringstream angle;
          angle << std::fixed << std::setprecision(2) << grid.angle_deg;
          tool.info("grid: pitch " + mm(grid.pitch[0]) + " x " + mm(grid.pitch[1]) + " mm, angle " + angle.str() +
                    " deg, RMS " + mm(grid.rms) + " mm");
        }
      } catch (const ContourFitError& e) {
        throw std::runtime_error(name + ": " + e.what());
      }
      contour_step.done(contour + ": " + std::to_string(c["inliers"].get<std::size_t>()) + " inliers of " +
                        std::to_string(uv.cols()) + ", threshold " + mm(options.threshold) + " mm");
      j["contour"] = c;
    }
    j["quality"] = tools::reportQuality(tool, quality);

    tools::Step write_step(tool, "write");
    const auto encoding = io::parseEncoding(encoding_name);
    outputs.write(colored_out,
                  [&](std::ostream& os) { io::writePCD(os, colorByPlaneDistance(blob, plane), encoding); });
    outputs.write(projected_out, [&](std::ostream& os) { io::writePCD(os, projectOntoPlane(blob, plane), encoding); });
    json.write(outputs, j);
    outputs.commit();
    write_step.done(json.path().empty() || io::isStdStream(json.path()) ? "JSON to <stdout>" : json.path());
  });
}
