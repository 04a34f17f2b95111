#include "pcl_haptic/sample_consensus/sac_model_superquadric.h"

#include <limits>

namespace pcl_haptic {

Superquadric superquadricFromCoefficients(const Eigen::VectorXf& c) {
  Superquadric sq;
  if (c.size() != kSuperquadricCoefficients) {
    sq.a.setConstant(std::numeric_limits<double>::quiet_NaN());  // isValid() rejects it
    return sq;
  }
  const Eigen::VectorXd d = c.cast<double>();
  sq.a = d.segment<3>(0);
  sq.epsilon = d.segment<2>(3);
  sq.taper = d.segment<2>(5);
  sq.center = d.segment<3>(7);
  Eigen::Quaterniond q(d[10], d[11], d[12], d[13]);
  if (q.norm() > 0) q.normalize();
  sq.rotation = q.toRotationMatrix();
  return sq;
}

Eigen::VectorXf superquadricToCoefficients(const Superquadric& sq) {
  Eigen::VectorXd d(kSuperquadricCoefficients);
  const Eigen::Quaterniond q(sq.rotation);
  d << sq.a, sq.epsilon, sq.taper, sq.center, q.w(), q.x(), q.y(), q.z();
  return d.cast<float>();
}

}  // namespace pcl_haptic

#ifndef PCL_NO_PRECOMPILE
#include "pcl_haptic/sample_consensus/impl/sac_model_superquadric.hpp"

#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

PCL_INSTANTIATE(SampleConsensusModelSuperquadric, PCL_XYZ_POINT_TYPES)
#endif  // PCL_NO_PRECOMPILE
