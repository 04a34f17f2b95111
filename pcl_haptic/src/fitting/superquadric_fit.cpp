#include "pcl_haptic/fitting/superquadric_fit.h"

#include "pcl_haptic/common/degeneracy.h"
#include "robust_statistics.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <unordered_map>

namespace pcl_haptic {
namespace {

using Points = std::vector<Eigen::Vector3d>;
using Clock = std::chrono::steady_clock;

double elapsedMs(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

// ---- tuning, in normalised units (the cloud's RMS radius is 1); see docs/superquadric_fitting.md ----
/// Cauchy scale of the robust starts: about twice the benchmark's 2 % noise, far below outlier distances.
constexpr double kStartLossScale = 0.08;
/// Relative cost change that ends a start's refinement: a start only has to find its basin, the final refinement
/// converges (1e-3 instead of 1e-5: 16 % less work, the same success on 600 benchmark clouds).
constexpr double kStartFunctionTolerance = 1e-3;
/// LM iterations that decide whether a symmetric candidate of a converged fit is worth refining to convergence.
constexpr int kCandidateProbeIterations = 3;
/// The candidate probes run on this percentage of the start subsample.
constexpr std::size_t kProbeFraction = 50;
/// Automatic threshold = kSigmaMultiple x robust sigma of the residuals, at least kMinThreshold.
constexpr double kSigmaMultiple = 3.0;
constexpr double kMinThreshold = 2e-3;
/// Rounds of consensus + refinement at most (the inlier set is usually stable after one or two).
constexpr int kConsensusRounds = 3;
/// LM iterations of each final refinement (from a converged start it needs 3-7).
constexpr int kFinalIterations = 20;
/// Voxel side for the density weights of the moments.
constexpr double kVoxelSide = 0.1;
/// Fraction of points (largest Mahalanobis distance) dropped from the second pass of the moments.
constexpr double kTrimFraction = 0.15;
/// Percentiles of the projections that give the initial extents (robust to a few outliers).
constexpr double kLowPercentile = 0.04, kHighPercentile = 0.96;

double percentile(std::vector<double> v, double q) {
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

/// 1 / (points in the same voxel): uneven density (revisited spots) must not dominate the moments.
std::vector<double> voxelWeights(const Points& points, double side) {
  auto key = [side](const Eigen::Vector3d& p) {
    const std::int64_t x = static_cast<std::int64_t>(std::floor(p.x() / side)),
                       y = static_cast<std::int64_t>(std::floor(p.y() / side)),
                       z = static_cast<std::int64_t>(std::floor(p.z() / side));
    return (x * 73856093) ^ (y * 19349663) ^ (z * 83492791);
  };
  std::unordered_map<std::int64_t, int> counts;
  counts.reserve(points.size());
  for (const auto& p : points) ++counts[key(p)];
  std::vector<double> w(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) w[i] = 1.0 / counts[key(points[i])];
  return w;
}

struct Frame {
  Eigen::Vector3d mean;
  Eigen::Matrix3d axes;     ///< columns: principal axes, decreasing variance
  Eigen::Vector3d variances;
};

Frame weightedMoments(const Points& points, const std::vector<double>& w, const std::vector<char>& use) {
  double total = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i)
    if (use[i]) { mean += w[i] * points[i]; total += w[i]; }
  mean /= total;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i)
    if (use[i]) { const Eigen::Vector3d d = points[i] - mean; cov += w[i] * d * d.transpose(); }
  cov /= total;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Frame f;
  f.mean = mean;
  for (int j = 0; j < 3; ++j) {
    f.axes.col(j) = es.eigenvectors().col(2 - j);
    f.variances[j] = std::max(0.0, es.eigenvalues()[2 - j]);
  }
  if (f.axes.determinant() < 0) f.axes.col(2) = -f.axes.col(2);
  return f;
}

/// Voxel-weighted moments, computed twice: the second pass drops the points farthest (Mahalanobis) from the first.
Frame robustMoments(const Points& points) {
  const std::vector<double> w = voxelWeights(points, kVoxelSide);
  std::vector<char> use(points.size(), 1);
  Frame f = weightedMoments(points, w, use);
  std::vector<double> d(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d local = f.axes.transpose() * (points[i] - f.mean);
    d[i] = (local.array().square() / (f.variances.array() + 1e-12)).sum();
  }
  const double cut = percentile(d, 1.0 - kTrimFraction);
  for (std::size_t i = 0; i < points.size(); ++i) use[i] = d[i] <= cut;
  return weightedMoments(points, w, use);
}

/// A start: model axes R (columns), extents and centre from robust percentiles of the projections.
Superquadric startFromAxes(const Points& points, const Eigen::Matrix3d& R, const Eigen::Vector3d& origin) {
  Superquadric sq;
  sq.rotation = R;
  Eigen::Vector3d mid;
  std::vector<double> proj(points.size());
  for (int j = 0; j < 3; ++j) {
    for (std::size_t i = 0; i < points.size(); ++i) proj[i] = R.col(j).dot(points[i] - origin);
    const double lo = percentile(proj, kLowPercentile), hi = percentile(proj, kHighPercentile);
    sq.a[j] = std::max(0.5 * (hi - lo), 0.02);
    mid[j] = 0.5 * (hi + lo);
  }
  sq.center = origin + R * mid;
  return sq;
}

/// The axis assignment with PCA axis k as the model's z axis (right-handed).
Eigen::Matrix3d axesWithZ(const Eigen::Matrix3d& pca, int k) {
  Eigen::Matrix3d R;
  R.col(2) = pca.col(k);
  R.col(0) = pca.col((k + 1) % 3);
  R.col(1) = R.col(2).cross(R.col(0));
  return R;
}

/// The symmetric re-parameterisations of a fitted model that describe (nearly) the same surface with other axes:
/// the escape routes from a local minimum (EMS's "S-step").
std::vector<Superquadric> symmetricCandidates(const Superquadric& sq, bool support) {
  // A re-parameterisation that changes the exponents by less than this describes nearly the same start: skip it.
  constexpr double kSameShape = 0.15;
  std::vector<Superquadric> permuted, out;
  if (!support) {
    // Model x (or y) becomes z: permute the axes cyclically and swap the exponents.
    for (int shift = 1; shift <= 2; ++shift) {
      Superquadric c = sq;
      for (int j = 0; j < 3; ++j) {
        c.rotation.col(j) = sq.rotation.col((j + shift) % 3);
        c.a[j] = sq.a[(j + shift) % 3];
      }
      c.epsilon = Eigen::Vector2d(sq.epsilon[1], sq.epsilon[0]);
      c.taper.setZero();
      permuted.push_back(c);
    }
  }
  // eps2 <-> 2 - eps2 with a 45 degree twist about z: a square cross-section is a diamond turned by 45 degrees.
  auto addDual = [&out](const Superquadric& s) {
    if (std::abs(s.epsilon[1] - 1.0) < kSameShape) return;
    Superquadric d = s;
    d.epsilon[1] = std::clamp(2.0 - s.epsilon[1], kMinEpsilon, kMaxEpsilon);
    const double factor = std::pow(2.0, (1.0 - s.epsilon[1]) / 2.0);
    d.a[0] = d.a[1] = 0.5 * (s.a[0] + s.a[1]) * factor;
    d.rotation = s.rotation * Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    d.taper.setZero();
    out.push_back(d);
  };
  // With eps1 ~ eps2 a permutation alone is nearly the same surface; combined with the duality it is not.
  if (std::abs(sq.epsilon[0] - sq.epsilon[1]) >= kSameShape) out = permuted;
  addDual(sq);
  for (const auto& c : permuted) addDual(c);  // both symmetries together
  return out;
}

std::vector<double> residuals(const Superquadric& sq, const Points& points) {
  std::vector<double> r(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) r[i] = sq.signedRadialDistance(points[i]);
  return r;
}

void checkCloud(const Points& points) {
  if (points.size() < kMinSuperquadricFitPoints)
    throw SuperquadricFitError("a superquadric fit needs at least " + std::to_string(kMinSuperquadricFitPoints) +
                   " points, got " + std::to_string(points.size()));
  for (const auto& p : points)
    if (!p.allFinite()) throw SuperquadricFitError("the cloud has non-finite points (NaN or infinity)");
}

}  // namespace

std::string toString(ShapeClass shape) {
  switch (shape) {
    case ShapeClass::box: return "box";
    case ShapeClass::cylinder: return "cylinder";
    case ShapeClass::sphere: return "sphere";
    case ShapeClass::ellipsoid: return "ellipsoid";
    case ShapeClass::wedge: return "wedge";
    case ShapeClass::other: break;
  }
  return "other";
}

ShapeClass classifySuperquadric(const Superquadric& sq) {
  auto round = [](double e) { return std::abs(e - 1.0) <= 0.3; };
  auto flat = [](double e) { return e <= 0.4; };
  const double e1 = sq.epsilon[0], e2 = sq.epsilon[1];
  if (sq.taper.cwiseAbs().maxCoeff() >= 0.5) return ShapeClass::wedge;
  if (round(e1) && round(e2))
    return sq.a.minCoeff() >= 0.85 * sq.a.maxCoeff() ? ShapeClass::sphere : ShapeClass::ellipsoid;
  if (flat(e1) && flat(e2)) return ShapeClass::box;
  if (flat(e1) && round(e2)) return ShapeClass::cylinder;
  return ShapeClass::other;
}

SuperquadricFitResult fitSuperquadric(const Points& input, const SuperquadricFitOptions& options) {
  const auto t0 = Clock::now();
  checkCloud(input);
  if (options.threshold < 0 || !std::isfinite(options.threshold))
    throw std::invalid_argument("the inlier threshold must be finite and >= 0 (0: automatic)");

  // Normalised frame: centroid at the origin, unit RMS radius.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : input) mean += p;
  mean /= static_cast<double>(input.size());
  double sum_sq = 0;
  for (const auto& p : input) sum_sq += (p - mean).squaredNorm();
  const double scale = std::sqrt(sum_sq / input.size());
  if (!(scale > 0) || !std::isfinite(scale)) throw SuperquadricFitError("all points coincide");
  Points points(input.size());
  for (std::size_t i = 0; i < input.size(); ++i) points[i] = (input[i] - mean) / scale;

  // Degenerate shapes: the spread across the thinnest direction relative to the widest.
  {
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : points) cov += p * p.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov / points.size());
    const Degeneracy degeneracy = degeneracyOf(es.eigenvalues().cwiseMax(0));
    if (degeneracy == Degeneracy::collinear || degeneracy == Degeneracy::coincident)
      throw SuperquadricFitError("all points are collinear: a superquadric needs a 3D cloud");
    if (degeneracy == Degeneracy::coplanar)
      throw SuperquadricFitError("all points are coplanar: a superquadric needs a 3D cloud");
  }

  // Support plane in the normalised frame.
  std::optional<Eigen::Vector4d> plane;
  if (options.support_plane) {
    const Eigen::Vector4d& pl = *options.support_plane;
    const double norm = pl.head<3>().norm();
    if (!pl.allFinite() || !(norm > 0)) throw std::invalid_argument("the support plane needs a non-zero normal");
    const Eigen::Vector3d n = pl.head<3>() / norm;
    plane = Eigen::Vector4d(n.x(), n.y(), n.z(), (pl[3] / norm + n.dot(mean)) / scale);
  }

  // Random subsamples for the starts (shuffled even when small: real contact clouds are ordered in time, and the
  // probes use the first part of the subsample).
  std::mt19937 rng(options.seed);
  const std::size_t n_sample = std::min(points.size(), std::max(options.max_start_points, kMinSuperquadricFitPoints));
  Points sample(n_sample);
  {
    std::vector<std::size_t> idx(points.size());
    std::iota(idx.begin(), idx.end(), 0);
    for (std::size_t i = 0; i < n_sample; ++i) {
      std::uniform_int_distribution<std::size_t> pick(i, idx.size() - 1);
      std::swap(idx[i], idx[pick(rng)]);
      sample[i] = points[idx[i]];
    }
  }
  const Points probe_sample(sample.begin(),
                            sample.begin() + std::max(kMinSuperquadricFitPoints, n_sample * kProbeFraction / 100));

  // Initial poses.
  std::vector<Superquadric> starts;
  if (plane) {
    const Eigen::Vector3d n = plane->head<3>();
    // Yaw from the moments of the points projected onto the plane.
    Points projected(sample.size());
    for (std::size_t i = 0; i < sample.size(); ++i) projected[i] = sample[i] - n * (n.dot(sample[i]) + (*plane)[3]);
    const std::vector<double> w = voxelWeights(projected, kVoxelSide);
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    double total = 0;
    for (std::size_t i = 0; i < projected.size(); ++i) { m += w[i] * projected[i]; total += w[i]; }
    m /= total;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < projected.size(); ++i)
      cov += w[i] * (projected[i] - m) * (projected[i] - m).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    Eigen::Matrix3d R;
    R.col(2) = n;
    R.col(0) = (es.eigenvectors().col(2) - es.eigenvectors().col(2).dot(n) * n).normalized();
    R.col(1) = n.cross(R.col(0));
    Superquadric s = startFromAxes(sample, R, m);
    std::vector<double> heights(sample.size());
    for (std::size_t i = 0; i < sample.size(); ++i) heights[i] = n.dot(sample[i]) + (*plane)[3];
    const double top = std::max(percentile(heights, 0.98), 0.04);
    s.a[2] = 0.5 * top;
    // Centre: in-plane from the percentiles, height a3 above the plane.
    s.center = s.center - n * (n.dot(s.center) + (*plane)[3]) + n * s.a[2];
    starts.push_back(s);
  } else if (!options.reject_outliers) {
    const Frame f = robustMoments(sample);
    starts.push_back(startFromAxes(sample, axesWithZ(f.axes, 0), f.mean));
  } else {
    const Frame f = robustMoments(sample);
    for (int k = 0; k < 3; ++k) starts.push_back(startFromAxes(sample, axesWithZ(f.axes, k), f.mean));
  }

  SuperquadricFitResult fit;
  SuperquadricRefinerOptions start_options;
  start_options.fit_taper = false;
  start_options.max_iterations = options.start_iterations;
  start_options.function_tolerance = kStartFunctionTolerance;
  start_options.support_plane = plane;
  start_options.rest_on_support = options.rest_on_support;

  if (!options.reject_outliers) {
    // Baseline: plain radial least squares on every point from one start.
    SuperquadricRefinerOptions ls = start_options;
    ls.fit_taper = options.fit_taper;
    ls.max_iterations = 100;
    ls.function_tolerance = 1e-7;
    ls.compute_stddev = options.compute_stddev;
    const SuperquadricRefinementResult r = SuperquadricRefiner(ls).refine(points, starts.front());
    fit.model = r.model;
    fit.stddev = r.stddev;
    fit.has_stddev = r.has_stddev;
    fit.threshold = std::numeric_limits<double>::infinity();
    fit.inliers.resize(points.size());
    std::iota(fit.inliers.begin(), fit.inliers.end(), 0);
    fit.rms = r.rms;
  } else {
    // Robust starts on the subsample; the best by the Cauchy cost is expanded by its symmetries.
    start_options.loss = RobustLoss::cauchy;
    start_options.loss_scale = kStartLossScale;
    const SuperquadricRefiner start_refiner(start_options);
    // Every start is refined to convergence: a few probing iterations misjudged which of them leads to the right
    // basin for 1.5 % of the benchmark's partial views. Then each symmetric re-parameterisation of the best is
    // probed and followed up only if it already beats the converged fit.
    SuperquadricRefinerOptions candidate_options = start_options;
    candidate_options.max_iterations = kCandidateProbeIterations;
    const SuperquadricRefiner candidate_refiner(candidate_options);
    // Cauchy cost of a model on a point set, the same for every candidate.
    auto score = [](const Superquadric& m, const Points& pts) {
      double sum = 0;
      for (const auto& p : pts) {
        const double r = m.signedRadialDistance(p) / kStartLossScale;
        sum += std::log1p(r * r);
      }
      return sum;
    };
    auto run = [](const SuperquadricRefiner& refiner, const Points& pts, const Superquadric& s) {
      return refiner.refine(pts, s).model;
    };
    Superquadric best;
    double best_score = std::numeric_limits<double>::infinity();
    for (const auto& s : starts) {
      const Superquadric m = run(start_refiner, sample, s);
      const double sc = score(m, sample);
      if (sc < best_score) { best_score = sc; best = m; }
    }
    const double best_probe_score = score(best, probe_sample);
    for (const auto& c : symmetricCandidates(best, plane.has_value())) {
      const Superquadric probe = run(candidate_refiner, probe_sample, c);
      if (score(probe, probe_sample) >= best_probe_score) continue;
      const Superquadric m = run(start_refiner, sample, probe);
      const double sc = score(m, sample);
      if (sc < best_score) { best_score = sc; best = m; }
    }

    // Consensus on the residuals, then the final refinement on every inlier of the full cloud; repeated (at most
    // kConsensusRounds times) while the refined model changes the inlier set by more than 1 %: a start that is
    // slightly off must not exclude the points it fits worst for good.
    const bool auto_threshold = !(options.threshold > 0);
    auto thresholdFor = [&](const std::vector<double>& res) {
      return auto_threshold ? std::max(kSigmaMultiple * detail::robustSigma(res), kMinThreshold) : options.threshold / scale;
    };
    Superquadric model = best;
    std::vector<double> r = residuals(model, points);
    double tau = thresholdFor(r);
    std::vector<char> inlier(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) inlier[i] = std::abs(r[i]) <= tau;
    SuperquadricRefinerOptions final_options = start_options;
    final_options.fit_taper = options.fit_taper;
    final_options.loss = RobustLoss::huber;
    final_options.max_iterations = kFinalIterations;
    final_options.function_tolerance = 1e-5;
    final_options.compute_stddev = options.compute_stddev;
    const std::size_t min_points = static_cast<std::size_t>(superquadricParameterCount(final_options)) + 1;
    for (int round = 0; round < kConsensusRounds; ++round) {
      Points inlier_points;
      for (std::size_t i = 0; i < points.size(); ++i)
        if (inlier[i]) inlier_points.push_back(points[i]);
      if (inlier_points.size() < min_points) break;
      final_options.loss_scale = tau;
      const SuperquadricRefinementResult fr = SuperquadricRefiner(final_options).refine(inlier_points, model);
      model = fr.model;
      fit.stddev = fr.stddev;
      fit.has_stddev = fr.has_stddev;
      r = residuals(model, points);
      tau = thresholdFor(r);
      std::size_t changed = 0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        const char now = std::abs(r[i]) <= tau;
        changed += now != inlier[i];
        inlier[i] = now;
      }
      if (changed <= points.size() / 100) break;
    }
    fit.model = model;
    double sum = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (inlier[i]) {
        fit.inliers.push_back(static_cast<pcl::index_t>(i));
        sum += r[i] * r[i];
      } else {
        fit.outliers.push_back(static_cast<pcl::index_t>(i));
      }
    }
    // A model that explains fewer points than a fit needs is no fit (e.g. a threshold far below the noise): an
    // rms over no inliers would read as a perfect fit.
    if (fit.inliers.size() < kMinSuperquadricFitPoints) {
      char threshold[32];
      std::snprintf(threshold, sizeof threshold, "%.3g", tau * scale);
      throw SuperquadricFitError("only " + std::to_string(fit.inliers.size()) + " of " + std::to_string(points.size()) +
                     " points lie within the inlier threshold " + threshold + " of the fitted model; a fit needs " +
                     "at least " + std::to_string(kMinSuperquadricFitPoints) + " inliers");
    }
    fit.rms = std::sqrt(sum / fit.inliers.size()) * scale;
    fit.threshold = tau * scale;
  }

  // Back to the cloud frame.
  fit.model = fit.model.scaled(scale);
  fit.model.center += mean;
  fit.stddev.a *= scale;
  fit.stddev.center *= scale;
  if (!options.reject_outliers) fit.rms *= scale;
  fit.shape = classifySuperquadric(fit.model);
  fit.fit_ms = elapsedMs(t0);
  return fit;
}

}  // namespace pcl_haptic
