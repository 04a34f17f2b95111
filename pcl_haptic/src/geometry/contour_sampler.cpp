#include "pcl_haptic/geometry/contour_sampler.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

namespace pcl_haptic {
namespace {

using Segment = std::pair<Eigen::Vector2d, Eigen::Vector2d>;

// The straight pieces of the triangle and the grid, in the shape frame.
std::vector<Segment> shapeSegments(const ContourSampleOptions& o) {
  const double h = o.size / 2;
  std::vector<Segment> segments;
  if (o.shape == ContourShape::triangle) {
    const Eigen::Vector2d a(-h, -h), b(h, -h), c(0, h);
    segments = {{a, b}, {b, c}, {c, a}};
  } else if (o.shape == ContourShape::grid) {
    for (int r = 0; r <= o.rows; ++r) {
      const double y = -h + o.size * r / o.rows;
      segments.push_back({{-h, y}, {h, y}});
    }
    for (int c = 0; c <= o.cols; ++c) {
      const double x = -h + o.size * c / o.cols;
      segments.push_back({{x, -h}, {x, h}});
    }
  }
  return segments;
}

// The point at arc length t along the shape's contour.
Eigen::Vector2d contourPoint(const ContourSampleOptions& o, const std::vector<Segment>& segments, double t) {
  if (o.shape == ContourShape::circle) {
    const double angle = t / (o.size / 2);
    return {o.size / 2 * std::cos(angle), o.size / 2 * std::sin(angle)};
  }
  for (const auto& [a, b] : segments) {
    const double length = (b - a).norm();
    if (t <= length) return a + (b - a) * (t / length);
    t -= length;
  }
  return segments.back().second;
}

ContourTruth makeTruth(const ContourSampleOptions& o, const std::vector<Segment>& segments) {
  ContourTruth truth;
  truth.shape = o.shape;
  truth.normal = o.pose.linear().col(2);
  truth.center = o.pose.translation();
  truth.d = -truth.normal.dot(truth.center);
  if (o.shape == ContourShape::circle) truth.radius = o.size / 2;
  if (o.shape == ContourShape::triangle) {
    const std::size_t k = segments.size();
    for (std::size_t i = 0; i < k; ++i) {
      const Eigen::Vector2d& here = segments[i].first;
      const Eigen::Vector2d& next = segments[i].second;
      const Eigen::Vector2d& prev = segments[(i + k - 1) % k].first;
      truth.vertices.push_back(o.pose * Eigen::Vector3d(here.x(), here.y(), 0));
      truth.side_lengths.push_back((next - here).norm());
      const Eigen::Vector2d a = prev - here, b = next - here;
      truth.interior_angles_deg.push_back(std::acos(a.dot(b) / (a.norm() * b.norm())) * 180.0 / M_PI);
    }
  }
  if (o.shape == ContourShape::grid) {
    truth.rows = o.rows;
    truth.cols = o.cols;
    truth.row_pitch = o.size / o.rows;
    truth.col_pitch = o.size / o.cols;
  }
  return truth;
}

void validate(const ContourSampleOptions& o) {
  if (!(o.size > 0) || !std::isfinite(o.size)) throw std::invalid_argument("contour size must be a positive length");
  if (o.points < 1) throw std::invalid_argument("the number of points must be at least 1");
  if (!(o.plane_noise >= 0) || !(o.in_plane_noise >= 0)) throw std::invalid_argument("noise must be >= 0");
  if (!(o.outlier_fraction >= 0 && o.outlier_fraction <= 1))
    throw std::invalid_argument("the outlier fraction must be in [0, 1]");
  if (o.shape == ContourShape::grid && (o.rows < 1 || o.cols < 1))
    throw std::invalid_argument("a grid needs at least 1 x 1 cells");
}

}  // namespace

ContourShape parseContourShape(const std::string& name) {
  if (name == "circle") return ContourShape::circle;
  if (name == "triangle") return ContourShape::triangle;
  if (name == "grid") return ContourShape::grid;
  throw std::invalid_argument("unknown contour shape '" + name + "' (circle, triangle or grid)");
}

std::string toString(ContourShape shape) {
  switch (shape) {
    case ContourShape::circle: return "circle";
    case ContourShape::triangle: return "triangle";
    case ContourShape::grid: return "grid";
  }
  return "unknown";
}

ContourSample sampleContour(const ContourSampleOptions& o) {
  validate(o);
  const std::vector<Segment> segments = shapeSegments(o);
  double length = o.shape == ContourShape::circle ? M_PI * o.size : 0.0;
  for (const auto& [a, b] : segments) length += (b - a).norm();

  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> along(0.0, length);
  std::normal_distribution<double> unit_normal(0.0, 1.0);
  std::uniform_real_distribution<double> box(-0.5, 0.5);

  const int outliers = static_cast<int>(std::lround(o.outlier_fraction * o.points));
  std::vector<std::uint32_t> labels(o.points, 0);
  std::fill(labels.begin(), labels.begin() + outliers, 1u);
  std::shuffle(labels.begin(), labels.end(), rng);
  std::vector<double> arc(o.points - outliers);
  for (auto& t : arc) t = along(rng);
  std::sort(arc.begin(), arc.end());

  ContourSample sample;
  sample.truth = makeTruth(o, segments);
  sample.cloud.reserve(o.points);
  std::size_t next_arc = 0;
  for (int i = 0; i < o.points; ++i) {
    Eigen::Vector3d q;
    if (labels[i] == 1) {
      q << 1.5 * o.size * box(rng), 1.5 * o.size * box(rng), o.size * box(rng);
    } else {
      const Eigen::Vector2d p = contourPoint(o, segments, arc[next_arc++]);
      q << p.x() + o.in_plane_noise * unit_normal(rng), p.y() + o.in_plane_noise * unit_normal(rng),
          o.plane_noise * unit_normal(rng);
    }
    const Eigen::Vector3d x = o.pose * q;
    pcl::PointXYZL point;
    point.x = static_cast<float>(x.x());
    point.y = static_cast<float>(x.y());
    point.z = static_cast<float>(x.z());
    point.label = labels[i];
    sample.cloud.push_back(point);
  }
  return sample;
}

Eigen::Isometry3d randomContourPose(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // A normalised 4D Gaussian is a uniformly distributed rotation.
  Eigen::Quaterniond q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
  q.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() << -0.3 + 0.6 * uniform(rng), -0.3 + 0.6 * uniform(rng), 0.3 + 0.5 * uniform(rng);
  return pose;
}

Eigen::Isometry3d contourPose(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double angle_rad) {
  if (!(normal.norm() > 0) || !normal.allFinite()) throw std::invalid_argument("the plane normal must be non-zero");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), normal.normalized()) *
                   Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ()))
                      .toRotationMatrix();
  pose.translation() = center;
  return pose;
}

}  // namespace pcl_haptic
