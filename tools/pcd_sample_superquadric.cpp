// pcd_sample_superquadric: a test cloud on a known superquadric (given or random), with noise, outliers and
// partial views, plus the true parameters as JSON and the true surface as a mesh.
#include "tool.h"

#include "pcl_haptic/geometry/superquadric_mesh.h"
#include "pcl_haptic/geometry/synthetic_cloud.h"
#include "pcl_haptic/io/json_output.h"
#include "pcl_haptic/io/mesh_output.h"
#include "pcl_haptic/io/pcd_stream.h"

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <iostream>
#include <random>
#include <sstream>
#include <vector>

namespace {

using pcl_haptic::Superquadric;
using View = pcl_haptic::SyntheticCloudOptions::View;

/// The fields pcd_fit_superquadric reports for a fitted model: model.a, .epsilon, .taper, .center, .rotation
/// (3x3 row-major, columns = model axes in the cloud frame).

Eigen::Matrix3d rollPitchYaw(const std::vector<double>& degrees) {
  const double k = M_PI / 180;
  return (Eigen::AngleAxisd(degrees[2] * k, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(degrees[1] * k, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(degrees[0] * k, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pcl_haptic;
  tools::Tool tool("pcd_sample_superquadric",
                   "Sample a test cloud on a superquadric (given or random): area-uniform surface points with noise, "
                   "outliers and partial views; PCD fields x y z label (0 surface, 1 outlier). The true parameters "
                   "go to stdout as JSON when the cloud goes to a file.",
                   "pcd_sample_superquadric --random --seed 7 --noise-rel 0.02 --outliers 0.2 --truth truth.json "
                   "| pcd_fit_superquadric -");
  std::vector<double> size{0.05, 0.05, 0.05}, epsilon{1, 1}, taper{0, 0}, center{0, 0, 0}, rotation{0, 0, 0},
      quaternion;
  bool random = false, upright = false, random_taper = false, mesh_half = false;
  double random_scale = 1.0, noise = 0, noise_rel = 0, outliers = 0, keep = 0.6, cut = 0.25;
  std::size_t points = 300;
  int mesh_resolution = 64;
  std::string view_name = "full", output = "-", truth_path, mesh_path, encoding_name = "binary_compressed";
  auto& app = tool.app();
  tool.addSeedOption();
  // Shape, given explicitly.
  auto* size_opt = app.add_option("--size", size, "Semi-axes a1,a2,a3 in metres (> 0)")->delimiter(',')->expected(3);
  auto* eps_opt = app.add_option("--epsilon", epsilon, "Shape exponents e1,e2 in [0.1, 2]: e1 shapes the z profile, "
                                 "e2 the x-y section (box 0.1,0.1; cylinder 0.1,1; ellipsoid 1,1)")
                      ->delimiter(',')->expected(2);
  auto* taper_opt = app.add_option("--taper", taper, "Tapering tx,ty along the model z axis, each in [-1, 1]")
                        ->delimiter(',')->expected(2);
  app.add_option("--center", center, "Centre x,y,z in metres (with --random: added to the random shape's centre 0)")
      ->delimiter(',')->expected(3);
  auto* rot_opt = app.add_option("--rotation", rotation,
                                 "Orientation roll,pitch,yaw in degrees: R = Rz(yaw) Ry(pitch) Rx(roll); the columns of "
                                 "R are the model axes in the cloud frame")
                      ->delimiter(',')->expected(3);
  auto* quat_opt = app.add_option("--quaternion", quaternion, "Orientation as a quaternion w,x,y,z (normalised)")
                       ->delimiter(',')->expected(4)->excludes(rot_opt);
  // Shape, random.
  auto* random_opt = app.add_flag("--random", random,
                                  "Random shape of the EMS benchmark protocol: e1, e2 uniform in [0.1, 2], a uniform in "
                                  "[0.5, 2.5] (times --scale), uniformly random rotation")
                         ->excludes(size_opt)->excludes(eps_opt)->excludes(taper_opt)->excludes(rot_opt)
                         ->excludes(quat_opt);
  app.add_flag("--upright", upright, "With --random: model z along cloud +z, random yaw (an object on a table)")
      ->needs(random_opt);
  app.add_flag("--random-taper", random_taper, "With --random: tx, ty uniform in [-0.5, 0.5]")->needs(random_opt);
  app.add_option("--scale", random_scale, "With --random: scale factor of the random shape (0.05 gives 2.5-12.5 cm)")
      ->needs(random_opt)->check(CLI::PositiveNumber);
  // The cloud.
  app.add_option("-n,--points", points, "Surface points kept (after the partial-view cut), before outliers")
      ->check(CLI::PositiveNumber);
  auto* noise_opt = app.add_option("--noise", noise, "Gaussian noise sigma per coordinate, metres")
                        ->check(CLI::NonNegativeNumber);
  app.add_option("--noise-rel", noise_rel, "Gaussian noise sigma as a fraction of the mean semi-axis (EMS: 0.02)")
      ->check(CLI::NonNegativeNumber)->excludes(noise_opt);
  app.add_option("--outliers", outliers, "Add round(FRACTION * points) outliers, uniform in the surface points' "
                 "bounding box enlarged 1.5x (EMS: 0.2)")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--view", view_name, "full; seed (the --keep fraction of points nearest a random surface point); "
                 "bottom-cut (no points in the lowest --cut fraction of the height along cloud z)")
      ->check(CLI::IsMember({"full", "seed", "bottom-cut"}));
  auto* keep_opt = app.add_option("--keep", keep, "--view seed: fraction of the surface kept, in (0, 1]")
                       ->check(CLI::Range(0.0, 1.0));
  auto* cut_opt = app.add_option("--cut", cut, "--view bottom-cut: fraction of the height removed, in [0, 1)")
                      ->check(CLI::Range(0.0, 1.0));
  // Outputs.
  app.add_option("-o,--output", output, "Output PCD file, or - for stdout");
  app.add_option("--encoding", encoding_name, "Output PCD encoding: ascii, binary, binary_compressed")
      ->check(CLI::IsMember({"ascii", "binary", "binary_compressed"}));
  app.add_option("--truth", truth_path, "Write the true parameters and support plane as JSON to this file "
                 "(fields model.a, model.epsilon, model.taper, model.center, model.rotation, support_plane)");
  app.add_option("--mesh", mesh_path, "Write the true surface as a triangle mesh, FILE.vtk (pcl_viewer) or FILE.ply");
  app.add_option("--mesh-resolution", mesh_resolution, "--mesh: squares per cube-face edge, in [1, 1024]")
      ->check(CLI::Range(1, 1024));
  app.add_flag("--mesh-half", mesh_half, "--mesh: only the half omega in [-pi, 0] (model y <= 0), for display");

  return tool.run(argc, argv, [&] {
    if (*keep_opt && view_name != "seed") throw tools::usageError("--keep", "only applies to --view seed");
    if (*cut_opt && view_name != "bottom-cut") throw tools::usageError("--cut", "only applies to --view bottom-cut");
    if (!(keep > 0)) throw tools::usageError("--keep", "must be > 0");
    if (!(cut < 1)) throw tools::usageError("--cut", "must be < 1");
    if (truth_path == "-" && output == "-") throw tools::usageError("--truth", "cannot be stdout when the cloud is");
    if (!mesh_path.empty() && !io::isMeshFileName(mesh_path))
      throw tools::usageError("--mesh", "needs a .vtk or .ply file name, got '" + mesh_path + "'");

    std::mt19937 rng(tool.seed());
    Superquadric sq;
    if (random) {
      sq = randomSuperquadric(rng, upright, random_taper).scaled(random_scale);
    } else {
      sq.a = Eigen::Vector3d(size[0], size[1], size[2]);
      sq.epsilon = Eigen::Vector2d(epsilon[0], epsilon[1]);
      sq.taper = Eigen::Vector2d(taper[0], taper[1]);
      if (*quat_opt) {
        const Eigen::Quaterniond q(quaternion[0], quaternion[1], quaternion[2], quaternion[3]);
        if (!(q.norm() > 1e-9)) throw tools::usageError("--quaternion", "must not be zero");
        sq.rotation = q.normalized().toRotationMatrix();
      } else {
        sq.rotation = rollPitchYaw(rotation);
      }
    }
    sq.center += Eigen::Vector3d(center[0], center[1], center[2]);
    std::string why;
    if (!sq.isValid(&why)) throw tools::usageError("--size/--epsilon/--taper", why);

    SyntheticCloudOptions options;
    options.points = points;
    options.noise_sigma = noise_rel > 0 ? noise_rel * sq.a.mean() : noise;
    options.outlier_fraction = outliers;
    options.view = view_name == "seed" ? View::seed_region : view_name == "bottom-cut" ? View::bottom_cut : View::full;
    options.seed_keep_fraction = keep;
    options.bottom_cut_fraction = cut;
    const SyntheticCloud synthetic = makeSyntheticCloud(sq, options, rng);

    pcl::PointCloud<pcl::PointXYZL> cloud;
    cloud.reserve(synthetic.points.size());
    std::size_t outlier_count = 0;
    for (std::size_t i = 0; i < synthetic.points.size(); ++i) {
      pcl::PointXYZL p;
      p.getVector3fMap() = synthetic.points[i].cast<float>();
      p.label = synthetic.is_outlier[i];
      outlier_count += synthetic.is_outlier[i];
      cloud.push_back(p);
    }

    nlohmann::json truth = io::makeResult(tool.name(), "(generated)");
    truth["model"] = io::superquadricToJson(sq);
    truth["support_plane"] = io::toJson(synthetic.support_plane);
    truth["seed"] = tool.seed();
    truth["points"] = cloud.size();
    truth["surface_points"] = cloud.size() - outlier_count;
    truth["outliers"] = outlier_count;
    truth["noise_sigma"] = options.noise_sigma;
    truth["view"] = view_name;
    if (options.view == View::seed_region) {
      truth["keep"] = keep;
      truth["seed_point"] = io::toJson(synthetic.seed_point);
    }
    if (options.view == View::bottom_cut) {
      truth["cut"] = cut;
      truth["cut_height"] = synthetic.cut_height;
    }

    io::writePCD(output, cloud, io::parseEncoding(encoding_name));
    if (!truth_path.empty() && truth_path != "-") {
      io::writeFileAtomically(truth_path, [&](std::ostream& os) { io::writeJson(truth, os); });
    }
    if (!mesh_path.empty()) io::writeMesh(mesh_path, makeSuperquadricMesh(sq, {mesh_resolution, mesh_half}));
    if (output != "-") io::writeJson(truth, std::cout);

    std::ostringstream summary;
    summary << cloud.size() - outlier_count << " surface points + " << outlier_count << " outliers (view " << view_name
            << ", noise sigma " << options.noise_sigma << " m) on a = " << sq.a.transpose()
            << " m, epsilon = " << sq.epsilon.transpose() << " -> " << (output == "-" ? "<stdout>" : output);
    tool.info(summary.str());
  });
}
