#include "pcl_haptic/geometry/superquadric.h"

#include <cmath>

namespace pcl_haptic {

double signedPower(double v, double e) {
  const double magnitude = std::pow(std::abs(v), e);
  return v < 0 ? -magnitude : magnitude;
}

double Superquadric::insideOutside(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = toCanonical(p);
  return superquadric::insideOutside(a.data(), epsilon.data(), taper.data(), q.data());
}

double Superquadric::signedRadialDistance(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = toCanonical(p);
  return superquadric::signedRadialDistance(a.data(), epsilon.data(), taper.data(), q.data());
}

Eigen::Vector3d Superquadric::surfacePoint(double eta, double omega) const {
  const double ce = signedPower(std::cos(eta), epsilon[0]);
  const double se = signedPower(std::sin(eta), epsilon[0]);
  const double cw = signedPower(std::cos(omega), epsilon[1]);
  const double sw = signedPower(std::sin(omega), epsilon[1]);
  Eigen::Vector3d q(a[0] * ce * cw, a[1] * ce * sw, a[2] * se);
  q.x() *= taper[0] * q.z() / a[2] + 1.0;
  q.y() *= taper[1] * q.z() / a[2] + 1.0;
  return fromCanonical(q);
}

Superquadric Superquadric::transformed(const Eigen::Isometry3d& transform) const {
  Superquadric out = *this;
  out.rotation = transform.linear() * rotation;
  out.center = transform * center;
  return out;
}

Superquadric Superquadric::scaled(double factor) const {
  Superquadric out = *this;
  out.a *= factor;
  out.center *= factor;
  return out;
}

bool Superquadric::isValid(std::string* why) const {
  auto reject = [why](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  if (!a.allFinite() || !epsilon.allFinite() || !taper.allFinite() || !center.allFinite() ||
      !rotation.allFinite())
    return reject("non-finite parameter");
  if ((a.array() <= 0).any()) return reject("size must be > 0");
  if ((epsilon.array() < kMinEpsilon - 1e-9).any() || (epsilon.array() > kMaxEpsilon + 1e-9).any())
    return reject("epsilon outside [0.1, 2]");
  if ((taper.array().abs() > kMaxTaper + 1e-9).any()) return reject("taper outside [-1, 1]");
  if (!(rotation.transpose() * rotation).isIdentity(1e-6) || rotation.determinant() < 0)
    return reject("rotation is not a proper rotation matrix");
  return true;
}

}  // namespace pcl_haptic
