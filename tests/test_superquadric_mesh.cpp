// The superquadric mesh: closed and consistently oriented (every directed edge once, its reverse once), vertices
// unique and on the surface, enclosed volume = the analytic superellipsoid volume; the half mesh; file round trips.
#include "pcl_haptic/geometry/superquadric_mesh.h"
#include "pcl_haptic/geometry/synthetic_cloud.h"
#include "pcl_haptic/io/mesh_output.h"
#include "pcl_haptic/io/pcd_stream.h"

#include <gtest/gtest.h>
#include <pcl/conversions.h>
#include <pcl/io/ply_io.h>
#include <pcl/io/vtk_lib_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

using namespace pcl_haptic;

namespace {

std::vector<Eigen::Vector3d> vertices(const pcl::PolygonMesh& mesh) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(mesh.cloud, cloud);
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : cloud) out.emplace_back(p.x, p.y, p.z);
  return out;
}

/// Volume enclosed by a closed, outward-oriented triangle mesh (divergence theorem), relative to `origin`.
double enclosedVolume(const pcl::PolygonMesh& mesh, const Eigen::Vector3d& origin) {
  const auto v = vertices(mesh);
  double volume = 0;
  for (const auto& t : mesh.polygons) {
    const Eigen::Vector3d a = v[t.vertices[0]] - origin, b = v[t.vertices[1]] - origin, c = v[t.vertices[2]] - origin;
    volume += a.dot(b.cross(c)) / 6;
  }
  return volume;
}

/// 2 a1 a2 a3 eps1 eps2 B(eps1/2 + 1, eps1) B(eps2/2, eps2/2) (Jaklic, Leonardis, Solina 2000).
double analyticVolume(const Superquadric& sq) {
  const double e1 = sq.epsilon[0], e2 = sq.epsilon[1];
  return 2 * sq.a.prod() * e1 * e2 * std::beta(e1 / 2 + 1, e1) * std::beta(e2 / 2, e2 / 2);
}

/// Directed edge -> how often it occurs.
std::map<std::pair<int, int>, int> directedEdges(const pcl::PolygonMesh& mesh) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : mesh.polygons) {
    for (int i = 0; i < 3; ++i) ++edges[{int(t.vertices[i]), int(t.vertices[(i + 1) % 3])}];
  }
  return edges;
}

Superquadric shape(Eigen::Vector3d size, Eigen::Vector2d eps) {
  Superquadric sq;
  sq.a = size;
  sq.epsilon = eps;
  return sq;
}

}  // namespace

TEST(SuperquadricMesh, ClosedConsistentlyOrientedWithUniqueVertices) {
  std::mt19937 rng(1);
  for (int r : {1, 2, 5, 16}) {
    Superquadric sq = randomSuperquadric(rng, false, true);
    sq.center = {1, 2, 3};
    const pcl::PolygonMesh mesh = makeSuperquadricMesh(sq, {r, false});
    ASSERT_EQ(mesh.cloud.width * mesh.cloud.height, std::size_t(6 * r * r + 2));
    ASSERT_EQ(mesh.polygons.size(), std::size_t(12 * r * r));
    const auto edges = directedEdges(mesh);
    for (const auto& [edge, count] : edges) {
      ASSERT_EQ(count, 1) << "directed edge used twice: inconsistent orientation";
      const auto reverse = edges.count({edge.second, edge.first});
      ASSERT_EQ(reverse, 1u) << "edge without a partner: not closed";
    }
    // No two vertices at one place (e.g. duplicated seams).
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::fromPCLPointCloud2(mesh.cloud, *cloud);
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(cloud);
    pcl::Indices index(2);
    std::vector<float> sq_dist(2);
    for (const auto& p : cloud->points) {
      tree.nearestKSearch(p, 2, index, sq_dist);
      ASSERT_GT(sq_dist[1], 1e-10f);
    }
    EXPECT_GT(enclosedVolume(mesh, sq.center), 0) << "outward orientation";
  }
}

TEST(SuperquadricMesh, TrianglesFaceOutwards) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 10; ++trial) {
    const Superquadric sq = randomSuperquadric(rng);
    const pcl::PolygonMesh mesh = makeSuperquadricMesh(sq, {12, false});
    const auto v = vertices(mesh);
    for (const auto& t : mesh.polygons) {
      const Eigen::Vector3d a = v[t.vertices[0]], b = v[t.vertices[1]], c = v[t.vertices[2]];
      ASSERT_GT((b - a).cross(c - a).dot((a + b + c) / 3 - sq.center), 0) << "trial " << trial;
    }
  }
}

TEST(SuperquadricMesh, VerticesLieOnTheSurface) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> t(-0.8, 0.8);
  for (int trial = 0; trial < 20; ++trial) {
    Superquadric sq = randomSuperquadric(rng);
    if (trial % 4 == 0) sq.epsilon = {0.1, 0.1};
    if (trial % 4 == 1) sq.epsilon = {2.0, 0.1};
    sq.taper = {t(rng), t(rng)};
    sq.center = {0.1, 0.2, -0.3};
    for (const auto& p : vertices(makeSuperquadricMesh(sq, {20, trial % 2 == 1}))) {
      ASSERT_NEAR(sq.insideOutside(p), 1.0, 1e-4) << "trial " << trial;  // float vertices: F is ~2/eps steep
    }
  }
}

TEST(SuperquadricMesh, EnclosedVolumeIsTheSuperellipsoidVolume) {
  EXPECT_NEAR(analyticVolume(shape({1, 1, 1}, {1, 1})), 4 * M_PI / 3, 1e-12);  // the formula itself
  std::mt19937 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    Superquadric sq = randomSuperquadric(rng);
    if (trial == 0) sq.epsilon = {0.1, 0.1};
    if (trial == 1) sq.epsilon = {2.0, 2.0};
    if (trial == 2) sq.epsilon = {0.1, 2.0};
    sq.center = {5, -5, 5};
    const double exact = analyticVolume(sq);
    const double coarse = enclosedVolume(makeSuperquadricMesh(sq, {16, false}), sq.center);
    const double fine = enclosedVolume(makeSuperquadricMesh(sq, {64, false}), sq.center);
    EXPECT_NEAR(fine / exact, 1.0, 1e-3) << "trial " << trial << " eps " << sq.epsilon.transpose();
    EXPECT_LE(std::abs(fine - exact), std::abs(coarse - exact) + 1e-9) << "refining converges";
    // Tapering along one axis only keeps the volume: (1 + tx z / a3) integrates to 1 over the symmetric shape.
    Superquadric tapered = sq;
    tapered.taper = {0.7, 0};
    EXPECT_NEAR(enclosedVolume(makeSuperquadricMesh(tapered, {64, false}), sq.center) / exact, 1.0, 1e-3);
  }
}

TEST(SuperquadricMesh, HalfMeshIsTheLowerHalfInY) {
  std::mt19937 rng(5);
  for (int r : {7, 16}) {
    Superquadric sq = randomSuperquadric(rng, false, true);
    sq.center = {-1, 0.5, 2};
    const pcl::PolygonMesh half = makeSuperquadricMesh(sq, {r, true});
    const int k = r + r % 2;
    EXPECT_EQ(half.polygons.size(), std::size_t(6 * k * k));
    const auto v = vertices(half);
    for (const auto& p : v) ASSERT_LE(sq.toCanonical(p).y(), 1e-5 * sq.largestSemiAxis());
    // Boundary edges (no reverse partner) are exactly the cut at y = 0, which closes the half through the centre.
    const auto edges = directedEdges(half);
    int boundary = 0;
    for (const auto& [edge, count] : edges) {
      ASSERT_EQ(count, 1);
      if (edges.count({edge.second, edge.first})) continue;
      ++boundary;
      ASSERT_NEAR(sq.toCanonical(v[edge.first]).y(), 0, 1e-5 * sq.largestSemiAxis());
      ASSERT_NEAR(sq.toCanonical(v[edge.second]).y(), 0, 1e-5 * sq.largestSemiAxis());
    }
    EXPECT_EQ(boundary, 4 * k);
    if (sq.taper.isZero()) continue;
    Superquadric untapered = sq;
    untapered.taper.setZero();
    EXPECT_NEAR(enclosedVolume(makeSuperquadricMesh(untapered, {64, true}), sq.center) / analyticVolume(sq), 0.5,
                5e-3);
  }
}

TEST(SuperquadricMesh, RejectsBadInput) {
  Superquadric sq;
  EXPECT_THROW(makeSuperquadricMesh(sq, {0, false}), std::invalid_argument);
  EXPECT_THROW(makeSuperquadricMesh(sq, {2000, false}), std::invalid_argument);
  sq.epsilon = {0, 1};
  EXPECT_THROW(makeSuperquadricMesh(sq), std::invalid_argument);
}

class MeshFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("pcl_haptic_mesh_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

TEST_F(MeshFiles, PlyAndVtkRoundTrip) {
  Superquadric sq = shape({0.075, 0.05, 0.12}, {0.3, 0.8});  // a 15 cm object in metres
  sq.center = {0.4, -0.2, 0.8};
  const pcl::PolygonMesh mesh = makeSuperquadricMesh(sq, {10, false});
  const auto original = vertices(mesh);
  for (const std::string name : {"m.ply", "m.vtk", "UPPER.VTK"}) {
    io::writeMesh(path(name), mesh);
    pcl::PolygonMesh back;
    // loadPolygonFile picks the reader by lower-case extension only.
    const int read_ok = name == "UPPER.VTK" ? pcl::io::loadPolygonFileVTK(path(name), back)
                                             : pcl::io::loadPolygonFile(path(name), back);
    ASSERT_GT(read_ok, 0) << name;
    ASSERT_EQ(back.polygons.size(), mesh.polygons.size()) << name;
    const auto read = vertices(back);
    ASSERT_EQ(read.size(), original.size()) << name;
    for (std::size_t i = 0; i < read.size(); ++i) {
      ASSERT_NEAR((read[i] - original[i]).norm(), 0, 1e-7) << name << ": precision lost (VTK default is 5 digits)";
    }
    for (std::size_t t = 0; t < mesh.polygons.size(); ++t) ASSERT_EQ(back.polygons[t].vertices, mesh.polygons[t].vertices);
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir_))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "temporary file left: " << entry.path();
}

TEST_F(MeshFiles, ClearErrorsAndNothingWritten) {
  const pcl::PolygonMesh mesh = makeSuperquadricMesh(Superquadric(), {4, false});
  try {
    io::writeMesh(path("m.obj"), mesh);
    FAIL() << "no error for .obj";
  } catch (const io::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.obj"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(".vtk or .ply"), std::string::npos);
  }
  EXPECT_TRUE(io::isMeshFileName("a/b.PLY"));
  EXPECT_FALSE(io::isMeshFileName("a.vtk/b"));
  EXPECT_FALSE(io::isMeshFileName("-"));
  EXPECT_THROW(io::writeMesh(path("no/such/dir/m.vtk"), mesh), io::OutputError);
  EXPECT_THROW(io::writeMesh(path("no/such/dir/m.ply"), mesh), io::OutputError);
  EXPECT_THROW(io::writeMesh(path("empty.vtk"), pcl::PolygonMesh()), io::OutputError);
  EXPECT_TRUE(std::filesystem::is_empty(dir_));
}
