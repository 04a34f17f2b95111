// pcd_sample_superquadric: a test cloud on a known superquadric (given or random), with noise, outliers and
// partial views, plus the true parameters as JSON and the true surface as a mesh.
#include "options.h"
#include "steps.h"
#include "tool.h"

#include "pcl_haptic/geometry/superquadric_mesh.h"
#include "pcl_haptic/geometry/synthetic_cloud.h"
#include "pcl_haptic/io/json_output.h"
#include "pcl_haptic/io/mesh_output.h"
#include "pcl_haptic/io/output_files.h"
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

/// --scale at most: the random semi-axes reach 2.5 x scale, which must stay within tools::kMaxLength.
constexpr double kMaxScale = pcl_haptic::tools::kMaxLength / 2.5;
/// --noise-rel at most: a sigma of 1000 mean semi-axes leaves no trace of the shape; beyond it is a typo.
constexpr double kMaxRelativeNoise = 1000;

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
                   "go to stdout as JSON when the cloud goes to a file (or to --json FILE).",
                   "pcd_sample_superquadric --random --seed 7 --noise-rel 0.02 --outliers 0.2 --json truth.json "
                   "- | pcd_fit_superquadric -");
  std::vector<double> size{0.05, 0.05, 0.05}, epsilon{1, 1}, taper{0, 0}, center{0, 0, 0}, rotation{0, 0, 0},
      quaternion;
  bool random = false, upright = false, random_taper = false, mesh_half = false;
  double random_scale = 1.0, noise = 0, noise_rel = 0, outliers = 0, keep = 0.6, cut = 0.25;
  std::size_t points = 300;
  int mesh_resolution = 64;
  std::string view_name = "full", output = "-", mesh_path, encoding_name = "binary_compressed";
  auto& app = tool.app();
  tool.addSeedOption();
  // Shape, given explicitly.
  auto* size_opt = tools::addVectorOption(app, "--size", size, 3, "Semi-axes a1,a2,a3 in metres",
                                          tools::positiveLength());
  auto* eps_opt = tools::addVectorOption(app, "--epsilon", epsilon, 2,
                                         "Shape exponents e1,e2: e1 shapes the z profile, e2 the x-y section (box "
                                         "0.1,0.1; cylinder 0.1,1; ellipsoid 1,1)",
                                         tools::inInterval(0.1, tools::Bound::closed, 2, tools::Bound::closed));
  auto* taper_opt = tools::addVectorOption(app, "--taper", taper, 2, "Tapering tx,ty along the model z axis",
                                           tools::inInterval(-1, tools::Bound::closed, 1, tools::Bound::closed));
  tools::addVectorOption(app, "--center", center, 3,
                         "Centre x,y,z in metres (with --random: added to the random shape's centre 0)",
                         tools::coordinate());
  auto* rot_opt = tools::addVectorOption(app, "--rotation", rotation, 3,
                                         "Orientation roll,pitch,yaw in degrees: R = Rz(yaw) Ry(pitch) Rx(roll); the "
                                         "columns of R are the model axes in the cloud frame");
  auto* quat_opt = tools::addVectorOption(app, "--quaternion", quaternion, 4,
                                          "Orientation as a quaternion w,x,y,z (normalised)", tools::coordinate())
                       ->excludes(rot_opt);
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
      ->needs(random_opt)->check(tools::inInterval(0, tools::Bound::open, kMaxScale, tools::Bound::closed));
  // The cloud.
  app.add_option("-n,--points", points, "Surface points kept (after the partial-view cut), outliers not included")
      ->check(tools::countInRange(1, tools::kMaxGeneratedPoints));
  auto* noise_opt = app.add_option("--noise", noise, "Gaussian noise sigma per coordinate, metres")
                        ->check(tools::nonNegativeLength());
  app.add_option("--noise-rel", noise_rel, "Gaussian noise sigma as a fraction of the mean semi-axis (EMS: 0.02)")
      ->check(tools::inInterval(0, tools::Bound::closed, kMaxRelativeNoise, tools::Bound::closed))
      ->excludes(noise_opt);
  app.add_option("--outliers", outliers, "Outliers added to the -n surface points: round(FRACTION * n) more points, "
                 "uniform in the surface points' bounding box enlarged 1.5x (EMS: 0.2)")
      ->check(tools::fraction());
  app.add_option("--view", view_name, "full; seed (the --keep fraction of points nearest a random surface point); "
                 "bottom-cut (no points in the lowest --cut fraction of the height along cloud z)")
      ->check(CLI::IsMember({"full", "seed", "bottom-cut"}));
  auto* keep_opt = app.add_option("--keep", keep, "--view seed: fraction of the surface kept")
                       ->check(tools::inInterval(0, tools::Bound::open, 1, tools::Bound::closed));
  auto* cut_opt = app.add_option("--cut", cut, "--view bottom-cut: fraction of the height removed")
                      ->check(tools::inInterval(0, tools::Bound::closed, 1, tools::Bound::open));
  // Outputs.
  auto* output_arg = app.add_option("OUTPUT", output, "Write the cloud to this PCD file, or - for stdout")
                         ->check(tools::kOutputFileOrStdout);
  app.add_option("-o,--output", output, "Write the cloud to this PCD file, or - for stdout (same as OUTPUT)")
      ->check(tools::kOutputFileOrStdout)
      ->excludes(output_arg);
  app.add_option("--encoding", encoding_name, "Output PCD encoding: ascii, binary, binary_compressed")
      ->check(CLI::IsMember({"ascii", "binary", "binary_compressed"}));
  // --truth: the name this result had before every tool got --json.
  tools::JsonResult json(app, "--json,--truth");
  app.add_option("--mesh", mesh_path, "Write the true surface as a triangle mesh, FILE.vtk (pcl_viewer) or FILE.ply")
      ->check(tools::kOutputFileOrStdout);
  app.add_option("--mesh-resolution", mesh_resolution, "--mesh: squares per cube-face edge")
      ->check(tools::countInRange(1, 1024));
  app.add_flag("--mesh-half", mesh_half, "--mesh: only the half omega in [-pi, 0] (model y <= 0), for display");

  return tool.run(argc, argv, [&] {
    if (*keep_opt && view_name != "seed") throw tools::usageError("--keep", "only applies to --view seed");
    if (*cut_opt && view_name != "bottom-cut") throw tools::usageError("--cut", "only applies to --view bottom-cut");
    if (!mesh_path.empty() && !io::isMeshFileName(mesh_path))
      throw tools::usageError("--mesh", "needs a .vtk or .ply file name, got '" + mesh_path + "'");
    for (const char* option : {"--mesh-resolution", "--mesh-half"})
      if (app.count(option) > 0 && mesh_path.empty()) throw tools::usageError(option, "only applies with --mesh");
    io::OutputFiles outputs;
    const auto cloud_out = outputs.add("OUTPUT", output);
    const auto mesh_out = outputs.add("--mesh", mesh_path);
    json.add(outputs);
    outputs.validate();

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
    if (!(options.noise_sigma <= tools::kMaxLength))
      throw tools::usageError("--noise-rel", "gives a noise sigma of " + tools::readable(options.noise_sigma) +
                                                 " m, more than " + tools::readable(tools::kMaxLength) + " m");
    tools::Step sample_step(tool, "sample");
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

    sample_step.done(std::to_string(cloud.size() - outlier_count) + " surface points + " +
                     std::to_string(outlier_count) + " outliers");

    nlohmann::json truth = tools::makeGeneratedResult(tool);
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

    tools::Step write_step(tool, "write");
    const auto encoding = io::parseEncoding(encoding_name);
    json.write(outputs, truth);
    outputs.write(mesh_out, [&](std::ostream& os) {
      io::writeMesh(os, makeSuperquadricMesh(sq, {mesh_resolution, mesh_half}), io::meshFormat(mesh_path));
    });
    outputs.write(cloud_out, [&](std::ostream& os) { io::writePCD(os, cloud, encoding); });
    outputs.commit();
    write_step.done((io::isStdStream(output) ? std::string("<stdout>") : output) +
                    (mesh_path.empty() ? "" : ", " + mesh_path) + (json.path().empty() ? "" : ", " + json.path()));

    std::ostringstream summary;
    summary << cloud.size() - outlier_count << " surface points + " << outlier_count << " outliers (view " << view_name
            << ", noise sigma " << options.noise_sigma << " m) on a = " << sq.a.transpose()
            << " m, epsilon = " << sq.epsilon.transpose() << " -> " << (output == "-" ? "<stdout>" : output);
    tool.info(summary.str());
  });
}
