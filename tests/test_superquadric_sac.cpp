// SampleConsensusModelSuperquadric, in the style of PCL's test/sample_consensus: the model's contract (sizes, name,
// validity, distances, projection), and PCL's own estimators running it unchanged on a cloud with outliers.
#include "pcl_haptic/geometry/surface_distance.h"
#include "pcl_haptic/geometry/synthetic_cloud.h"
#include "pcl_haptic/sample_consensus/sac_model_superquadric.h"

#include <pcl/point_types.h>
#include <pcl/sample_consensus/lmeds.h>
#include <pcl/sample_consensus/msac.h>
#include <pcl/sample_consensus/prosac.h>
#include <pcl/sample_consensus/ransac.h>

#include <gtest/gtest.h>

#include <random>

using namespace pcl_haptic;
using Model = SampleConsensusModelSuperquadric<pcl::PointXYZ>;

namespace {

Superquadric truthShape() {
  Superquadric sq;
  sq.a = {0.06, 0.04, 0.09};
  sq.epsilon = {0.5, 0.8};
  sq.center = {0.3, -0.2, 0.1};
  sq.rotation = Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return sq;
}

/// 300 surface points with 0.5 mm noise and 15 % outliers.
pcl::PointCloud<pcl::PointXYZ>::Ptr makeCloud(const Superquadric& sq, unsigned seed,
                                              std::vector<std::uint8_t>* is_outlier = nullptr) {
  std::mt19937 rng(seed);
  SyntheticCloudOptions so;
  so.points = 300;
  so.noise_sigma = 0.0005;
  so.outlier_fraction = 0.15;
  const SyntheticCloud synthetic = makeSyntheticCloud(sq, so, rng);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : synthetic.points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  if (is_outlier) *is_outlier = synthetic.is_outlier;
  return cloud;
}

template <typename Estimator>
void expectRecovers(const char* name) {
  const Superquadric truth = truthShape();
  std::vector<std::uint8_t> is_outlier;
  const auto cloud = makeCloud(truth, 3, &is_outlier);
  Model::Ptr model(new Model(cloud));
  Estimator sac(model, 0.002);
  sac.setMaxIterations(300);
  sac.setProbability(0.99);
  ASSERT_TRUE(sac.computeModel()) << name;
  ASSERT_TRUE(sac.refineModel(2.0, 5)) << name;  // refineModel -> optimizeModelCoefficients (the LM refiner)
  Eigen::VectorXf coefficients;
  sac.getModelCoefficients(coefficients);
  ASSERT_EQ(coefficients.size(), 14);
  const Superquadric fitted = superquadricFromCoefficients(coefficients);
  EXPECT_LT(chamferScore(fitted, truth, 2000), 0.02) << name;
  pcl::Indices inliers;
  sac.getInliers(inliers);
  std::size_t outliers_in = 0;
  for (const auto i : inliers) outliers_in += is_outlier[i];
  EXPECT_GT(inliers.size(), 250u) << name;
  EXPECT_LT(outliers_in, 15u) << name;
}

}  // namespace

TEST(SampleConsensusModelSuperquadric, Contract) {
  const Superquadric truth = truthShape();
  const auto cloud = makeCloud(truth, 1);
  Model model(cloud);
  EXPECT_EQ(model.getSampleSize(), Model::kSampleSize);
  EXPECT_EQ(model.getModelSize(), 14u);
  EXPECT_EQ(model.getClassName(), "SampleConsensusModelSuperquadric");
  EXPECT_EQ(model.getModelType(), SACMODEL_SUPERQUADRIC);
  // The (cloud, indices, random) constructor sets the same fields (SACSegmentation uses it).
  pcl::Indices some(100);
  std::iota(some.begin(), some.end(), 0);
  Model with_indices(cloud, some, true);
  EXPECT_EQ(with_indices.getSampleSize(), Model::kSampleSize);
  EXPECT_EQ(with_indices.getModelSize(), 14u);
  EXPECT_EQ(with_indices.getIndices()->size(), 100u);

  // Coefficients round trip, and validity.
  const Eigen::VectorXf c = superquadricToCoefficients(truth);
  const Superquadric back = superquadricFromCoefficients(c);
  EXPECT_TRUE(back.a.isApprox(truth.a, 1e-6));
  EXPECT_TRUE(back.rotation.isApprox(truth.rotation, 1e-6));
  std::vector<double> distances;
  model.getDistancesToModel(c, distances);
  ASSERT_EQ(distances.size(), cloud->size());
  Eigen::VectorXf bad = c;
  bad[3] = 5;  // eps1 out of range
  model.getDistancesToModel(bad, distances);
  EXPECT_TRUE(distances.empty());
  EXPECT_EQ(model.countWithinDistance(bad, 1.0), 0u);
  EXPECT_EQ(model.countWithinDistance(Eigen::VectorXf::Zero(3), 1.0), 0u);

  // select / count agree; the sample of surface points verifies the true model.
  pcl::Indices inliers;
  model.selectWithinDistance(c, 0.002, inliers);
  EXPECT_EQ(inliers.size(), model.countWithinDistance(c, 0.002));
  EXPECT_GT(inliers.size(), 280u);
  const std::set<pcl::index_t> sample(inliers.begin(), inliers.begin() + 20);
  EXPECT_TRUE(model.doSamplesVerifyModel(sample, c, 0.002));
  EXPECT_FALSE(model.doSamplesVerifyModel(sample, c, 1e-7));

  // Projection puts the inliers on the surface; copy_data_fields keeps the others.
  pcl::PointCloud<pcl::PointXYZ> projected;
  model.projectPoints(inliers, c, projected, false);
  ASSERT_EQ(projected.size(), inliers.size());
  for (const auto& p : projected) EXPECT_NEAR(truth.insideOutside(p.getVector3fMap().cast<double>()), 1.0, 1e-4);
  model.projectPoints(inliers, c, projected, true);
  EXPECT_EQ(projected.size(), cloud->size());

  // A sample from the surface gives a model close to the truth; a coplanar sample is refused.
  Eigen::VectorXf from_sample;
  pcl::Indices twenty(inliers.begin(), inliers.begin() + Model::kSampleSize);
  EXPECT_TRUE(model.computeModelCoefficients(twenty, from_sample));
  EXPECT_EQ(from_sample.size(), 14);
  pcl::PointCloud<pcl::PointXYZ>::Ptr flat(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 40; ++i) flat->push_back(pcl::PointXYZ(std::cos(i * 1.3f) * i, std::sin(i * 0.7f), 0));
  Model flat_model(flat);
  pcl::Indices first(Model::kSampleSize);
  std::iota(first.begin(), first.end(), 0);
  EXPECT_FALSE(flat_model.computeModelCoefficients(first, from_sample));

  // optimizeModelCoefficients improves a perturbed model.
  Eigen::VectorXf perturbed = c;
  perturbed[0] *= 1.1f;
  perturbed[7] += 0.003f;
  Eigen::VectorXf optimized;
  model.optimizeModelCoefficients(inliers, perturbed, optimized);
  EXPECT_NEAR(optimized[0], c[0], 5e-4);
  EXPECT_NEAR(optimized[7], c[7], 5e-4);
}

TEST(SampleConsensusModelSuperquadric, RandomSampleConsensus) {
  expectRecovers<pcl::RandomSampleConsensus<pcl::PointXYZ>>("RANSAC");
}
TEST(SampleConsensusModelSuperquadric, MEstimatorSampleConsensus) {
  expectRecovers<pcl::MEstimatorSampleConsensus<pcl::PointXYZ>>("MSAC");
}
TEST(SampleConsensusModelSuperquadric, LeastMedianSquares) {
  expectRecovers<pcl::LeastMedianSquares<pcl::PointXYZ>>("LMedS");
}
TEST(SampleConsensusModelSuperquadric, ProgressiveSampleConsensus) {
  expectRecovers<pcl::ProgressiveSampleConsensus<pcl::PointXYZ>>("PROSAC");
}

// The model type is none of PCL's model types (SACMODEL_TORUS, which it used to return, is a PCL model from 1.15), and
// the minimal sample is what the sample fit needs; the estimators above run with it unchanged.
TEST(SampleConsensusModelSuperquadric, ModelTypeIsNoneOfPcls) {
  for (int type = pcl::SACMODEL_PLANE; type <= pcl::SACMODEL_ELLIPSE3D; ++type)
    EXPECT_NE(static_cast<int>(SACMODEL_SUPERQUADRIC), type);
  const auto cloud = makeCloud(truthShape(), 1);
  Model::Ptr model(new Model(cloud));
  EXPECT_EQ(model->getModelType(), SACMODEL_SUPERQUADRIC);
  EXPECT_EQ(Model::kSampleSize, kMinSuperquadricFitPoints);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, 0.002);
  ransac.setMaxIterations(100);
  EXPECT_TRUE(ransac.computeModel());
}
