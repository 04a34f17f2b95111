// Maximum-likelihood polygon refinement: the points are modelled as drawn uniformly along the perimeter plus
// isotropic Gaussian noise, over a constant background for clutter. Unlike "assign to the nearest side, fit each
// side's line", the likelihood of a point near a vertex sums over both sides, so points near a vertex are neither
// claimed by the wrong side nor lost by the right one: the hard assignment lengthened the triangle's legs by
// ~0.4 mm (0.2 %) at 3 mm of noise, this does not (tests/test_contour_fit.cpp,
// ContourFit.PolygonSideLengthsAreUnbiasedUnderNoise).
#include "contour_fit_detail.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/jet.h>

#include <array>
#include <cmath>
#include <vector>

namespace pcl_haptic {
namespace contour_detail {

namespace {

// Density of a point at (along, across) of a segment of length `length`, integrated over the segment's points:
// phi(across / sigma) / sigma * (Phi((length - along) / sigma) - Phi(-along / sigma)); per unit perimeter.
template <typename T>
T segmentDensity(const Eigen::Vector2d& p, const T* a, const T* b, double sigma, T& length) {
  const T dx = b[0] - a[0], dy = b[1] - a[1];
  length = sqrt(dx * dx + dy * dy);
  const T ux = dx / length, uy = dy / length;
  const T px = T(p.x()) - a[0], py = T(p.y()) - a[1];
  const T along = px * ux + py * uy;
  const T across = ux * py - uy * px;
  const double s2 = sigma * std::sqrt(2.0);
  const T z = across / sigma;
  return exp(-0.5 * z * z) / (sigma * std::sqrt(2.0 * M_PI)) * 0.5 * (erf((length - along) / s2) + erf(along / s2));
}

class PolygonNegativeLogLikelihood : public ceres::FirstOrderFunction {
 public:
  PolygonNegativeLogLikelihood(const Eigen::Matrix2Xd& points, int sides, double sigma, double background)
      : points_(points), sides_(sides), sigma_(sigma), background_(background) {}

  int NumParameters() const override { return 2 * sides_; }

  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    using Jet = ceres::Jet<double, 4>;  // the two vertices of one side
    std::vector<Jet> length(sides_);
    std::vector<std::array<Jet, 2>> a(sides_), b(sides_);
    for (int s = 0; s < sides_; ++s) {
      const int e = (s + 1) % sides_;
      a[s] = {Jet(x[2 * s], 0), Jet(x[2 * s + 1], 1)};
      b[s] = {Jet(x[2 * e], 2), Jet(x[2 * e + 1], 3)};
    }
    double perimeter = 0.0;
    std::vector<Eigen::Vector4d> d_length(sides_);
    for (int s = 0; s < sides_; ++s) {
      const Jet dx = b[s][0] - a[s][0], dy = b[s][1] - a[s][1];
      const Jet l = sqrt(dx * dx + dy * dy);
      perimeter += l.a;
      d_length[s] = l.v;
    }
    *cost = 0.0;
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(2 * sides_);
    std::vector<Jet> g(sides_);
    for (Eigen::Index i = 0; i < points_.cols(); ++i) {
      double sum = 0.0;
      for (int s = 0; s < sides_; ++s) {
        Jet l;
        g[s] = segmentDensity<Jet>(points_.col(i), a[s].data(), b[s].data(), sigma_, l);
        sum += g[s].a;
      }
      const double density = sum / perimeter + background_;
      *cost -= std::log(density);
      if (gradient == nullptr) continue;
      // d(-log(sum / P + c)) = -(d sum / P - sum / P^2 d P) / (sum / P + c)
      const double w = -1.0 / (density * perimeter);
      for (int s = 0; s < sides_; ++s) {
        const int e = (s + 1) % sides_;
        const Eigen::Vector4d dg = w * (g[s].v - (sum / perimeter) * d_length[s]);
        grad.segment<2>(2 * s) += dg.head<2>();
        grad.segment<2>(2 * e) += dg.tail<2>();
      }
    }
    if (gradient != nullptr) Eigen::Map<Eigen::VectorXd>(gradient, 2 * sides_) = grad;
    return std::isfinite(*cost);
  }

 private:
  const Eigen::Matrix2Xd& points_;
  int sides_;
  double sigma_;
  double background_;
};

}  // namespace

void refinePolygonLikelihood(const Eigen::Matrix2Xd& points, double sigma, double truncation, double max_move,
                             std::vector<Eigen::Vector2d>& vertices) {
  const int sides = static_cast<int>(vertices.size());
  // The bias this removes scales with sigma; without noise the side fits are exact already (and 1 / sigma explodes).
  if (!(sigma > 1e-9) || sides < 3) return;
  double perimeter = 0.0;
  for (int s = 0; s < sides; ++s) perimeter += (vertices[(s + 1) % sides] - vertices[s]).norm();
  // The background equals the density of a point `truncation` sigmas off a side: beyond that a point counts as
  // clutter (the smooth counterpart of the truncated quadratic cost).
  const double background =
      std::exp(-0.5 * truncation * truncation) / (sigma * std::sqrt(2.0 * M_PI)) / perimeter;
  Eigen::VectorXd x(2 * sides);
  for (int s = 0; s < sides; ++s) x.segment<2>(2 * s) = vertices[s];
  ceres::GradientProblem problem(new PolygonNegativeLogLikelihood(points, sides, sigma, background));
  ceres::GradientProblemSolver::Options options;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.max_num_iterations = 200;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, x.data(), &summary);
  if (!summary.IsSolutionUsable() || !x.allFinite()) return;
  // A polish, not a search: a vertex that would move by more than `max_move` means the start was not near the
  // maximum (or the likelihood is flat, e.g. sparse sides); keep the start then.
  for (int s = 0; s < sides; ++s)
    if ((x.segment<2>(2 * s) - vertices[s]).norm() > max_move) return;
  for (int s = 0; s < sides; ++s) vertices[s] = x.segment<2>(2 * s);
}

}  // namespace contour_detail
}  // namespace pcl_haptic
