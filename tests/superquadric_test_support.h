// Small helpers shared by the superquadric tests.
#pragma once

#include "pcl_haptic/geometry/superquadric.h"

namespace pcl_haptic {
namespace testing {

/// An axis-aligned superquadric at the origin with the given semi-axes and shape exponents.
inline Superquadric shape(const Eigen::Vector3d& size, const Eigen::Vector2d& eps) {
  Superquadric sq;
  sq.a = size;
  sq.epsilon = eps;
  return sq;
}

}  // namespace testing
}  // namespace pcl_haptic
