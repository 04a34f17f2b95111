/*
 * The superquadric's inside-outside function and radial distance in the model's canonical frame, as templates so
 * that Ceres' automatic differentiation (ceres::Jet) and plain doubles share one implementation.
 *
 * Numerics (see docs/superquadric.md):
 *  - |x|^p is computed as (x^2 + tiny)^(p/2): no sign trouble and a finite derivative at x = 0;
 *  - every power u^p (u > 0: the tiny offset, or a sum of such powers) is evaluated as exp(p log u): with ceres::Jet
 *    a pow(Jet, Jet) costs two scalar pows and a log, exp/log one transcendental each, and F's terms share their
 *    logs (5 logs + 5 exps per evaluation instead of 5 Jet pows; a third of a fit's time was pow on Jets);
 *  - the exponents 2/eps stay finite because eps is bounded below by kMinEpsilon;
 *  - the radial distance is written as |x| - |x| F^(-eps1/2), where |x| F^(-eps1/2) is the distance from the centre
 *    to the surface along the ray through x: bounded, so a point at the centre does not blow up;
 *  - the tapering divisor is kept away from zero (|t| <= 1 makes it vanish at z = -/+a3).
 */
#pragma once

#include <cmath>

namespace pcl_haptic {

/// Shape exponents outside [kMinEpsilon, kMaxEpsilon] are not fitted: 2/eps overflows as eps -> 0 and shapes with
/// eps > 2 are not convex.
constexpr double kMinEpsilon = 0.1;
constexpr double kMaxEpsilon = 2.0;
/// Tapering factors are bounded by |t| <= kMaxTaper (Solina & Bajcsy).
constexpr double kMaxTaper = 1.0;

namespace superquadric {
namespace detail {

/// Squared-length offset that keeps powers differentiable at 0; relative to unit-scale data (fitting normalises).
constexpr double kTiny = 1e-12;
/// Smallest tapering divisor (t z / a3 + 1) accepted before clamping.
constexpr double kMinTaperDivisor = 1e-2;

/// u^p for u > 0 as exp(p log u) (see the numerics note above), given log u. std::exp for double, ceres' exp for
/// ceres::Jet (found by argument-dependent lookup).
template <typename T>
T powFromLog(const T& log_u, const T& p) {
  using std::exp;
  return exp(p * log_u);
}

}  // namespace detail

/// Undoes the Solina-Bajcsy tapering along z: (x, y, z) -> (x / (tx z/a3 + 1), y / (ty z/a3 + 1), z).
template <typename T>
void untaper(const T* a, const T* taper, const T* q, T* out) {
  T fx = taper[0] * q[2] / a[2] + T(1);
  T fy = taper[1] * q[2] / a[2] + T(1);
  if (fx < T(detail::kMinTaperDivisor)) fx = T(detail::kMinTaperDivisor);
  if (fy < T(detail::kMinTaperDivisor)) fy = T(detail::kMinTaperDivisor);
  out[0] = q[0] / fx;
  out[1] = q[1] / fy;
  out[2] = q[2];
}

/// F for an untapered point u in the canonical frame: 1 on the surface, < 1 inside, > 1 outside.
/// a = (a1, a2, a3), eps = (eps1, eps2). F > 0 always: every term is at least 1e-12^(1/eps).
template <typename T>
T insideOutsideUntapered(const T* a, const T* eps, const T* u) {
  using detail::kTiny;
  using detail::powFromLog;
  using std::log;
  const T xx = u[0] / a[0], yy = u[1] / a[1], zz = u[2] / a[2];
  const T inv_e1 = T(1) / eps[0], inv_e2 = T(1) / eps[1];
  const T fxy = powFromLog(log(xx * xx + T(kTiny)), inv_e2) + powFromLog(log(yy * yy + T(kTiny)), inv_e2);
  return powFromLog(log(fxy), eps[1] * inv_e1) + powFromLog(log(zz * zz + T(kTiny)), inv_e1);
}

/// F for a (tapered) point q in the canonical frame.
template <typename T>
T insideOutside(const T* a, const T* eps, const T* taper, const T* q) {
  T u[3];
  untaper(a, taper, q, u);
  return insideOutsideUntapered(a, eps, u);
}

/// Radial Euclidean distance of Gross & Boult, signed: > 0 outside, < 0 inside.
/// d = |q| (1 - F^(-eps1/2)) = |q| - (distance from the centre to the surface along the ray through q).
template <typename T>
T signedRadialDistance(const T* a, const T* eps, const T* taper, const T* q) {
  using detail::kTiny;
  using std::log;
  using std::sqrt;
  const T norm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + T(kTiny));
  const T f = insideOutside(a, eps, taper, q);
  return norm * (T(1) - detail::powFromLog(log(f), -eps[0] / T(2)));
}

}  // namespace superquadric
}  // namespace pcl_haptic
