// Fusion's defining properties on seeded random sightings: the inverse-variance mean without
// outliers, rejection of far sightings, order independence.
#include <random>

#include <gtest/gtest.h>

#include "ptzcov/vision/fusion.hpp"

namespace {

using ptzcov::vision::fuse;
using ptzcov::vision::Observation;

TEST(Fusion, AgreeingSightingsGiveTheInverseVarianceMean) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> sigma(0.005, 0.03);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d truth(2.0 + unit(rng), 3.0 + unit(rng), 0.0);
    std::vector<Observation> obs;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double w = 0.0;
    const int n = 1 + trial % 6;
    for (int i = 0; i < n; ++i) {
      const double s = sigma(rng);
      const Eigen::Vector3d p = truth + s * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) / 2.0;
      obs.push_back({p, s});
      sum += p / (s * s);
      w += 1.0 / (s * s);
    }
    const auto f = fuse(obs);
    EXPECT_LT((f.position - sum / w).norm(), 1e-12);
    EXPECT_NEAR(f.uncertainty_m, 1.0 / std::sqrt(w), 1e-15);
    EXPECT_EQ(f.inliers.size(), obs.size());
    EXPECT_TRUE(f.outliers.empty());
  }
}

TEST(Fusion, AFarSightingIsRejectedAndTheOrderDoesNotMatter) {
  std::mt19937 rng(5);
  std::normal_distribution<double> unit(0.0, 0.01);
  std::vector<Observation> obs;
  for (int i = 0; i < 4; ++i)
    obs.push_back({Eigen::Vector3d(2.6 + unit(rng), 1.9 + unit(rng), 0), 0.01});
  obs.push_back({Eigen::Vector3d(3.6, 1.9, 0.0), 0.005});  // confident, but 1 m off
  const auto f = fuse(obs);
  ASSERT_EQ(f.outliers, std::vector<std::size_t>{4});
  EXPECT_LT((f.position - Eigen::Vector3d(2.6, 1.9, 0)).norm(), 0.02);
  std::vector<Observation> reversed(obs.rbegin(), obs.rend());
  const auto g = fuse(reversed);
  EXPECT_LT((g.position - f.position).norm(), 1e-12);
  EXPECT_EQ(g.outliers, std::vector<std::size_t>{0});
}

TEST(Fusion, TwoDisagreeingSightingsKeepTheBetterConstrained) {
  const std::vector<Observation> obs = {{Eigen::Vector3d(0, 0, 0), 0.01},
                                        {Eigen::Vector3d(2, 0, 0), 0.02}};
  const auto f = fuse(obs);
  EXPECT_EQ(f.inliers, std::vector<std::size_t>{0});
  EXPECT_LT(f.position.norm(), 1e-12);
}

TEST(Fusion, RejectsNoSightingsAndBadSigmas) {
  EXPECT_THROW(fuse({}), std::invalid_argument);
  const std::vector<Observation> bad = {{Eigen::Vector3d::Zero(), 0.0}};
  EXPECT_THROW(fuse(bad), std::invalid_argument);
}

}  // namespace
