#include "pcl_haptic/fitting/contour_fit.h"
#include "pcl_haptic/fitting/plane_fit.h"
#include "pcl_haptic/fitting/plane_fit_clouds.h"
#include "pcl_haptic/geometry/contour_sampler.h"

#include <gtest/gtest.h>
#include <pcl/common/io.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

using namespace pcl_haptic;

// Points along the closed polygon through `vertices`, evenly by arc length.
Eigen::Matrix2Xd polygonPoints(const std::vector<Eigen::Vector2d>& vertices, int n) {
  double perimeter = 0;
  for (std::size_t i = 0; i < vertices.size(); ++i) perimeter += (vertices[(i + 1) % vertices.size()] - vertices[i]).norm();
  Eigen::Matrix2Xd points(2, n);
  for (int k = 0; k < n; ++k) {
    double t = perimeter * (k + 0.5) / n;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const Eigen::Vector2d a = vertices[i], b = vertices[(i + 1) % vertices.size()];
      if (t <= (b - a).norm() || i + 1 == vertices.size()) {
        points.col(k) = a + (b - a).normalized() * t;
        break;
      }
      t -= (b - a).norm();
    }
  }
  return points;
}

// The lines of a grid with `rows` x `cols` cells of the given pitches; the column lines are at `angle_deg` to the
// row lines.
Eigen::Matrix2Xd gridPoints(int rows, int cols, double row_pitch, double col_pitch, double angle_deg, int per_line) {
  const Eigen::Vector2d a(1, 0), b(std::cos(angle_deg * M_PI / 180), std::sin(angle_deg * M_PI / 180));
  std::vector<Eigen::Vector2d> points;
  // Row lines run along a, spaced along the normal of a by row_pitch; the grid is a parallelogram.
  const double h = rows * row_pitch / b.y(), w = cols * col_pitch;
  for (int r = 0; r <= rows; ++r)
    for (int k = 0; k < per_line; ++k) points.push_back(b * (r * row_pitch / b.y()) + a * (w * (k + 0.5) / per_line));
  for (int c = 0; c <= cols; ++c)
    for (int k = 0; k < per_line; ++k) points.push_back(a * (c * col_pitch / b.y()) + b * (h * (k + 0.5) / per_line));
  Eigen::Matrix2Xd out(2, points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out.col(i) = points[i];
  return out;
}

Eigen::Matrix2Xd transform2d(const Eigen::Matrix2Xd& p, double angle, const Eigen::Vector2d& shift, double scale) {
  return ((scale * Eigen::Rotation2Dd(angle).toRotationMatrix() * p).colwise() + shift).eval();
}

ContourFitOptions withThreshold(double t) {
  ContourFitOptions o;
  o.threshold = t;
  return o;
}

}  // namespace

TEST(ContourFit, CircleNoiseFreeIsExactAtAnyScaleAndPlace) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int trial = 0; trial < 10; ++trial) {
    const double radius = std::exp(u(rng));  // e^-5 .. e^5
    const Eigen::Vector2d centre(u(rng) * radius, u(rng) * radius);
    Eigen::Matrix2Xd p(2, 100);
    for (int i = 0; i < 100; ++i) p.col(i) = centre + radius * Eigen::Vector2d(std::cos(0.0628 * i), std::sin(0.0628 * i));
    const CircleContour c = fitCircle(p, withThreshold(0.01 * radius));
    EXPECT_NEAR(c.radius, radius, 1e-5 * radius);
    EXPECT_LT((c.center - centre).norm(), 1e-5 * radius);
    EXPECT_LT(c.rms, 1e-5 * radius);
    EXPECT_EQ(c.inliers.size(), 100u);
  }
}

TEST(ContourFit, CircleIgnoresClutter) {
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0, 0.002);
  std::uniform_real_distribution<double> box(-0.12, 0.12);
  Eigen::Matrix2Xd p(2, 300);
  for (int i = 0; i < 240; ++i)
    p.col(i) = 0.08 * Eigen::Vector2d(std::cos(0.026 * i), std::sin(0.026 * i)) + Eigen::Vector2d(noise(rng), noise(rng));
  for (int i = 240; i < 300; ++i) p.col(i) << box(rng), box(rng);
  const CircleContour c = fitCircle(p, withThreshold(0.006));
  EXPECT_NEAR(c.radius, 0.08, 0.0008);
  EXPECT_LT(c.center.norm(), 0.001);
  EXPECT_NEAR(c.rms, 0.002, 0.0008);
  EXPECT_LT(c.inliers.size(), 280u);
}

TEST(ContourFit, PolygonsNoiseFreeAreExactUnderRigidMotionAndScale) {
  const std::vector<std::vector<Eigen::Vector2d>> shapes{
      {{-0.08, -0.08}, {0.08, -0.08}, {0, 0.08}},                      // the paper's isosceles triangle
      {{0, 0}, {0.1, 0}, {0.13, 0.07}, {-0.02, 0.09}},                 // a convex quadrilateral
      {{1, 0}, {0.309, 0.951}, {-0.809, 0.588}, {-0.809, -0.588}, {0.309, -0.951}}};  // a regular pentagon
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const auto& vertices : shapes) {
    const int k = static_cast<int>(vertices.size());
    std::vector<double> lengths, angles;
    for (int i = 0; i < k; ++i) {
      const Eigen::Vector2d prev = vertices[(i + k - 1) % k], here = vertices[i], next = vertices[(i + 1) % k];
      lengths.push_back((next - here).norm());
      angles.push_back(std::acos((prev - here).normalized().dot((next - here).normalized())) * 180 / M_PI);
    }
    for (int trial = 0; trial < 5; ++trial) {
      const double scale = std::exp(3 * u(rng));
      const Eigen::Matrix2Xd p = transform2d(polygonPoints(vertices, 60 * k), M_PI * u(rng), {u(rng), u(rng)}, scale);
      const PolygonContour poly = fitPolygon(p, k, withThreshold(0.005 * scale));
      ASSERT_EQ(poly.side_lengths.size(), static_cast<std::size_t>(k));
      // The fitted order is counter-clockwise from some vertex: compare as sorted multisets, then the sum.
      std::vector<double> got_l = poly.side_lengths, got_a = poly.interior_angles_deg, want_l = lengths, want_a = angles;
      for (auto* v : {&got_l, &got_a, &want_l, &want_a}) std::sort(v->begin(), v->end());
      for (int i = 0; i < k; ++i) {
        EXPECT_NEAR(got_l[i], scale * want_l[i], 1e-5 * scale) << "k=" << k;
        EXPECT_NEAR(got_a[i], want_a[i], 1e-3) << "k=" << k;
      }
      double sum = 0;
      for (const double a : poly.interior_angles_deg) sum += a;
      EXPECT_NEAR(sum, 180.0 * (k - 2), 1e-3);
      EXPECT_LT(poly.rms, 1e-5 * scale);
      // Counter-clockwise, consecutive vertices joined by the reported sides.
      double area2 = 0;
      for (int i = 0; i < k; ++i) {
        area2 += poly.vertices[i].x() * poly.vertices[(i + 1) % k].y() - poly.vertices[(i + 1) % k].x() * poly.vertices[i].y();
        EXPECT_NEAR((poly.vertices[(i + 1) % k] - poly.vertices[i]).norm(), poly.side_lengths[i], 1e-9 * scale);
      }
      EXPECT_GT(area2, 0);
    }
  }
}

TEST(ContourFit, GridNoiseFreeIsExactIncludingSkewAndNonSquare) {
  struct Case {
    int rows, cols;
    double row_pitch, col_pitch, angle;
  };
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const Case& c : {Case{3, 3, 0.16 / 3, 0.16 / 3, 90}, Case{2, 4, 0.05, 0.03, 90}, Case{3, 2, 0.04, 0.06, 80},
                        Case{1, 1, 0.1, 0.1, 90}}) {
    for (int trial = 0; trial < 3; ++trial) {
      const double scale = std::exp(2 * u(rng));
      const Eigen::Matrix2Xd p =
          transform2d(gridPoints(c.rows, c.cols, c.row_pitch, c.col_pitch, c.angle, 150), M_PI * u(rng), {u(rng), u(rng)}, scale);
      const GridContour g = fitGrid(p, c.rows, c.cols, withThreshold(0.004 * scale));
      EXPECT_NEAR(g.pitch[0], scale * c.row_pitch, 1e-5 * scale) << c.rows << "x" << c.cols;
      EXPECT_NEAR(g.pitch[1], scale * c.col_pitch, 1e-5 * scale) << c.rows << "x" << c.cols;
      EXPECT_NEAR(g.angle_deg, c.angle, 1e-3);
      ASSERT_EQ(g.offsets[0].size(), static_cast<std::size_t>(c.rows + 1));
      ASSERT_EQ(g.offsets[1].size(), static_cast<std::size_t>(c.cols + 1));
      for (const double s : g.spacings[0]) EXPECT_NEAR(s, scale * c.row_pitch, 1e-5 * scale);
      EXPECT_LT(g.rms, 1e-5 * scale);
      EXPECT_EQ(g.inliers.size(), static_cast<std::size_t>(p.cols()));
    }
  }
}

TEST(ContourFit, BadInputsThrow) {
  Eigen::Matrix2Xd few(2, 2);
  few << 0, 1, 0, 1;
  EXPECT_THROW(fitCircle(few, withThreshold(0.1)), ContourFitError);
  Eigen::Matrix2Xd line(2, 50);
  for (int i = 0; i < 50; ++i) line.col(i) << 0.01 * i, 0.02 * i;
  EXPECT_THROW(fitCircle(line, withThreshold(1e-4)), ContourFitError);
  EXPECT_THROW(fitPolygon(line, 3, withThreshold(1e-4)), ContourFitError);
  EXPECT_THROW(fitPolygon(line, 2, withThreshold(1e-4)), ContourFitError);
  EXPECT_THROW(fitGrid(line, 0, 3, withThreshold(1e-4)), ContourFitError);
  Eigen::Matrix2Xd circle(2, 50);
  for (int i = 0; i < 50; ++i) circle.col(i) << std::cos(0.125 * i), std::sin(0.125 * i);
  EXPECT_THROW(fitCircle(circle, withThreshold(0)), ContourFitError);
  EXPECT_THROW(fitCircle(circle, withThreshold(-1)), ContourFitError);
  Eigen::Matrix2Xd nan = circle;
  nan(1, 7) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fitCircle(nan, withThreshold(0.01)), ContourFitError);
  try {
    fitGrid(circle, 3, 3, withThreshold(0.01));
    ADD_FAILURE() << "a circle is no grid";
  } catch (const ContourFitError& e) {
    EXPECT_NE(std::string(e.what()).find("grid"), std::string::npos);
  }
}

// Noise must not bias the side lengths. Assigning each point to its nearest side and fitting each side's line to its
// points lengthened every side of the paper's triangle by ~0.17 % at 3 mm of in-plane noise (a side claims the
// neighbour's points near a vertex and loses its own); the mean over many fits exposes it above the per-fit noise.
TEST(ContourFit, PolygonSideLengthsAreUnbiasedUnderNoise) {
  double sum = 0;
  int count = 0;
  for (std::uint32_t seed = 1; seed <= 30; ++seed) {
    ContourSampleOptions o;
    o.shape = ContourShape::triangle;
    o.points = 1000;
    o.in_plane_noise = 0.003;
    o.seed = seed;
    const ContourSample sample = sampleContour(o);  // identity pose: the shape frame's (x, y) are in-plane
    Eigen::Matrix2Xd uv(2, sample.cloud.size());
    for (std::size_t i = 0; i < sample.cloud.size(); ++i) uv.col(i) << sample.cloud[i].x, sample.cloud[i].y;
    const PolygonContour poly = fitPolygon(uv, 3, withThreshold(0.018));
    for (int i = 0; i < 3; ++i) {
      // The true side between the true vertices nearest to the fitted ends of side i.
      auto nearest = [&](const Eigen::Vector2d& v) {
        int best = 0;
        for (int k = 1; k < 3; ++k)
          if ((sample.truth.vertices[k].head<2>() - v).norm() < (sample.truth.vertices[best].head<2>() - v).norm()) best = k;
        return sample.truth.vertices[best].head<2>().eval();
      };
      const double truth = (nearest(poly.vertices[(i + 1) % 3]) - nearest(poly.vertices[i])).norm();
      sum += (poly.side_lengths[i] - truth) / truth;
      ++count;
    }
  }
  // Per fit a side is off by ~0.3 % (1 sigma); the mean of 90 sides by ~0.035 %. Old code: +0.17 %.
  EXPECT_LT(std::abs(100 * sum / count), 0.08) << "mean signed side-length error, %";
}

// The whole pipeline on noise-free generated clouds in random poses: plane, then contour, exact against the truth.
TEST(ContourPipeline, NoiseFreeShapesAreRecoveredExactly) {
  std::mt19937 rng(6);
  for (const auto shape : {ContourShape::circle, ContourShape::triangle, ContourShape::grid}) {
    for (int trial = 0; trial < 4; ++trial) {
      ContourSampleOptions o;
      o.shape = shape;
      o.points = paperPointCount(shape == ContourShape::grid ? shape : ContourShape::triangle);  // circle: 259 too
      o.pose = randomContourPose(rng());
      o.seed = rng();
      const ContourSample sample = sampleContour(o);
      auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      pcl::copyPointCloud(sample.cloud, *cloud);
      PlaneFitter<pcl::PointXYZ> fit;
      fit.setInputCloud(cloud);
      PlaneFitResult plane;
      fit.compute(plane);
      EXPECT_LT((plane.normal.cross(sample.truth.normal)).norm(), 1e-5);
      EXPECT_NEAR(std::abs(plane.d), std::abs(sample.truth.d), 1e-6);
      EXPECT_LT(plane.sigma, 1e-6);
      ContourFitOptions options;
      options.threshold = defaultContourThreshold(plane);
      const Eigen::Matrix2Xd uv = inPlaneCoordinates(*cloud, plane.inliers, plane);
      const double tol = 1e-5;  // metres: float storage of the cloud
      if (shape == ContourShape::circle) {
        const CircleContour c = fitCircle(uv, options);
        EXPECT_NEAR(c.radius, sample.truth.radius, tol);
        EXPECT_LT((plane.fromPlane(c.center) - sample.truth.center).norm(), tol);
      } else if (shape == ContourShape::triangle) {
        const PolygonContour p = fitPolygon(uv, 3, options);
        for (int i = 0; i < 3; ++i) {
          double nearest = 1e9;
          for (const auto& v : sample.truth.vertices) nearest = std::min(nearest, (plane.fromPlane(p.vertices[i]) - v).norm());
          EXPECT_LT(nearest, tol);
        }
        std::vector<double> l = p.side_lengths, a = p.interior_angles_deg;
        std::sort(l.begin(), l.end());
        std::sort(a.begin(), a.end());
        EXPECT_NEAR(l[0], 0.160, tol);
        EXPECT_NEAR(l[2], std::hypot(0.08, 0.16), tol);
        EXPECT_NEAR(a[0], 2 * std::atan(0.5) * 180 / M_PI, 1e-3);
        EXPECT_NEAR(a[2], std::atan(2.0) * 180 / M_PI, 1e-3);
      } else {
        const GridContour g = fitGrid(uv, 3, 3, options);
        EXPECT_NEAR(g.pitch[0], 0.16 / 3, tol);
        EXPECT_NEAR(g.pitch[1], 0.16 / 3, tol);
        EXPECT_NEAR(g.angle_deg, 90.0, 1e-3);
      }
    }
  }
}

// Property test: the measured lengths and angles of noisy clouds do not depend on the plane's pose. The circle and
// grid agree to float precision; the polygon's hard point-to-side assignment can settle in a neighbouring state
// when float rounding flips a RANSAC tie, which moves its lengths by ~0.1-0.3 mm (the statistical error of a side
// at this noise is ~1 mm): the tolerance is 0.5 mm, i.e. 0.3 %.
TEST(ContourPipeline, NoisyMeasurementsAreInvariantUnderRigidMotion) {
  std::mt19937 rng(8);
  for (const auto shape : {ContourShape::circle, ContourShape::triangle, ContourShape::grid}) {
    ContourSampleOptions o;
    o.shape = shape;
    o.points = paperPointCount(shape == ContourShape::grid ? shape : ContourShape::triangle);  // circle: 259 too
    o.plane_noise = 0.005;
    o.in_plane_noise = 0.0025;
    o.pose = randomContourPose(rng());
    o.seed = rng();
    const ContourSample base = sampleContour(o);
    auto measure = [&](const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud) {
      PlaneFitter<pcl::PointXYZ> fit;
      fit.setInputCloud(cloud);
      PlaneFitResult plane;
      fit.compute(plane);
      ContourFitOptions options;
      options.threshold = defaultContourThreshold(plane);
      const Eigen::Matrix2Xd uv = inPlaneCoordinates(*cloud, plane.inliers, plane);
      std::vector<double> m{plane.sigma};
      if (shape == ContourShape::circle) m.push_back(fitCircle(uv, options).radius);
      if (shape == ContourShape::triangle) {
        const PolygonContour p = fitPolygon(uv, 3, options);
        std::vector<double> l = p.side_lengths;
        std::sort(l.begin(), l.end());
        m.insert(m.end(), l.begin(), l.end());
      }
      if (shape == ContourShape::grid) {
        const GridContour g = fitGrid(uv, 3, 3, options);
        m.push_back(std::min(g.pitch[0], g.pitch[1]));
        m.push_back(std::max(g.pitch[0], g.pitch[1]));
        m.push_back(g.angle_deg / 1000);  // degrees, compared with the same tolerance
      }
      return m;
    };
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::copyPointCloud(base.cloud, *cloud);
    const std::vector<double> reference = measure(cloud);
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::Isometry3d t = randomContourPose(rng());
      auto moved = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      for (const auto& p : *cloud) {
        const Eigen::Vector3d q = t * p.getVector3fMap().cast<double>();
        moved->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
      }
      const std::vector<double> got = measure(moved);
      ASSERT_EQ(got.size(), reference.size());
      for (std::size_t i = 0; i < got.size(); ++i)
        EXPECT_NEAR(got[i], reference[i], shape == ContourShape::triangle ? 5e-4 : 2e-5)
            << toString(shape) << " measure " << i;
    }
  }
}

// Contour inliers are cloud indices, as every other index list: with a RANSAC plane the in-plane points are the
// plane's inliers, and each contour inlier is one of them, a point near the contour in the cloud.
TEST(ContourPipeline, InliersAreCloudIndices) {
  for (const auto shape : {ContourShape::circle, ContourShape::triangle, ContourShape::grid}) {
    ContourSampleOptions o;
    o.shape = shape;
    o.points = paperPointCount(shape);
    o.plane_noise = 0.002;
    o.outlier_fraction = 0.1;
    o.pose = randomContourPose(3);
    const ContourSample sample = sampleContour(o);
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::copyPointCloud(sample.cloud, *cloud);
    PlaneFitter<pcl::PointXYZ> fitter;
    fitter.setInputCloud(cloud);
    fitter.setRansacDistanceThreshold(0.006);
    PlaneFitResult plane;
    fitter.compute(plane);
    ASSERT_LT(plane.inliers.size(), cloud->size());  // so that positions and cloud indices differ
    ContourFitOptions options;
    options.threshold = defaultContourThreshold(plane);
    const Eigen::Matrix2Xd uv = inPlaneCoordinates(*cloud, plane.inliers, plane);
    pcl::Indices inliers;
    if (shape == ContourShape::circle) inliers = fitCircle(uv, options, plane.inliers).inliers;
    if (shape == ContourShape::triangle) inliers = fitPolygon(uv, 3, options, plane.inliers).inliers;
    if (shape == ContourShape::grid) inliers = fitGrid(uv, 3, 3, options, plane.inliers).inliers;
    ASSERT_FALSE(inliers.empty());
    EXPECT_TRUE(std::is_sorted(inliers.begin(), inliers.end()));
    EXPECT_TRUE(std::includes(plane.inliers.begin(), plane.inliers.end(), inliers.begin(), inliers.end()));
    std::size_t contour_points = 0;  // label 0: a contour point, 1: an outlier of the sampler
    for (const auto i : inliers) contour_points += sample.cloud[i].label == 0;
    EXPECT_GT(contour_points, 0.95 * inliers.size()) << toString(shape);
    EXPECT_THROW(fitCircle(uv, options, pcl::Indices(3, 0)), std::invalid_argument);
  }
}
