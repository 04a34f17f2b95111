// The body of test_point_types (precompiled instantiations from the library) and test_point_types_no_precompile
// (the same tests with PCL_NO_PRECOMPILE: every template instantiated from impl/*.hpp in the test itself). Every
// templated class is built and run with PointXYZL (the type the samplers write) and PointNormal.
#pragma once

#include "pcl_haptic/common/point_adapter.h"
#include "pcl_haptic/fitting/plane_fit.h"
#include "pcl_haptic/fitting/superquadric_fitter.h"
#include "pcl_haptic/geometry/synthetic_cloud.h"
#include "pcl_haptic/sample_consensus/sac_model_superquadric.h"

#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>

#include <gtest/gtest.h>

#include <random>

#ifndef POINT_TYPES_SUITE
#error "define POINT_TYPES_SUITE before including point_types_test_body.h"
#endif

namespace {

template <typename PointT>
class POINT_TYPES_SUITE : public ::testing::Test {
 protected:
  using Cloud = pcl::PointCloud<PointT>;

  /// 200 surface points of an ellipsoid-like shape, no noise.
  static typename Cloud::Ptr superquadricCloud() {
    pcl_haptic::Superquadric truth;
    truth.a = {0.05, 0.04, 0.08};
    truth.epsilon = {0.6, 0.9};
    truth.center = {0.1, 0.2, 0.5};
    std::mt19937 rng(5);
    pcl_haptic::SyntheticCloudOptions options;
    options.points = 200;
    const auto synthetic = pcl_haptic::makeSyntheticCloud(truth, options, rng);
    return pcl::make_shared<Cloud>(pcl_haptic::cloudFromEigen<PointT>(synthetic.points));
  }
};

using PointTypes = ::testing::Types<pcl::PointXYZL, pcl::PointNormal>;
TYPED_TEST_SUITE(POINT_TYPES_SUITE, PointTypes);

TYPED_TEST(POINT_TYPES_SUITE, PlaneFitter) {
  auto cloud = pcl::make_shared<pcl::PointCloud<TypeParam>>();
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) cloud->push_back(pcl_haptic::fromEigen<TypeParam>({i * 0.01, j * 0.01, 0.3}));
  pcl_haptic::PlaneFitter<TypeParam> fitter;
  fitter.setInputCloud(cloud);
  pcl_haptic::PlaneFitResult plane;
  fitter.compute(plane);
  EXPECT_NEAR(plane.normal.z(), -1.0, 1e-9);  // towards the origin
  EXPECT_EQ(plane.inliers.size(), 25u);
}

TYPED_TEST(POINT_TYPES_SUITE, SuperquadricFitter) {
  pcl_haptic::SuperquadricFitter<TypeParam> fitter;
  fitter.setInputCloud(this->superquadricCloud());
  fitter.setComputeStdDev(false);
  pcl_haptic::SuperquadricFitResult fit;
  fitter.compute(fit);
  EXPECT_LT(fit.rms, 1e-3);
  EXPECT_EQ(fit.inliers.size() + fit.outliers.size(), 200u);
}

TYPED_TEST(POINT_TYPES_SUITE, SampleConsensusModelSuperquadric) {
  using Model = pcl_haptic::SampleConsensusModelSuperquadric<TypeParam>;
  typename Model::Ptr model(new Model(this->superquadricCloud()));
  pcl::RandomSampleConsensus<TypeParam> ransac(model, 0.002);
  ransac.setMaxIterations(50);
  ASSERT_TRUE(ransac.computeModel());
  pcl::Indices inliers;
  ransac.getInliers(inliers);
  EXPECT_GT(inliers.size(), 150u);
}

}  // namespace
