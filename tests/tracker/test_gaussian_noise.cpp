#include "gnep/tracker/gaussian_noise.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace gnep::tracker {
namespace {

TEST(TrackerGaussianNoise, SameSeedSameSequenceOtherSeedOther) {
  StandardNormalSource a(42), b(42), c(43);
  bool any_difference = false;
  for (int i = 0; i < 100; ++i) {
    const double va = a.next();
    EXPECT_EQ(va, b.next());
    any_difference |= (va != c.next());
  }
  EXPECT_TRUE(any_difference);
}

// mt19937_64 is fully specified by the standard (its 10000th output is fixed
// by [rand.predef]), and our Box-Muller uses only it: the first sample is a
// fixed number on every standard library (up to libm's last ulp).
TEST(TrackerGaussianNoise, GeneratorIsTheStandardOne) {
  std::mt19937_64 generator;  // default seed 5489
  generator.discard(9999);
  EXPECT_EQ(generator(), 9981545732273789042ull);
}

TEST(TrackerGaussianNoise, MomentsMatchStandardNormal) {
  StandardNormalSource source(7);
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0, sum_4 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double z = source.next();
    sum += z;
    sum_sq += z * z;
    sum_4 += z * z * z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum_sq / n, 1.0, 0.01);
  EXPECT_NEAR(sum_4 / n, 3.0, 0.06);  // kurtosis of a normal
}

TEST(TrackerGaussianNoise, SampleCovarianceMatchesGivenCovariance) {
  Eigen::Matrix3d covariance;
  covariance << 4.0, 1.0, 0.0,  //
      1.0, 2.0, 0.0,            //
      0.0, 0.0, 0.0;            // a state without noise
  GaussianNoise<3> noise(covariance, 11);
  const int n = 100000;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d w = noise.sample();
    sum += w * w.transpose();
  }
  const Eigen::Matrix3d estimate = sum / n;
  EXPECT_LT((estimate - covariance).cwiseAbs().maxCoeff(), 0.06);
  EXPECT_EQ(estimate(2, 2), 0.0);
}

TEST(TrackerGaussianNoise, ZeroCovarianceGivesZero) {
  GaussianNoise<2> noise(Eigen::Matrix2d::Zero(), 1);
  EXPECT_TRUE(noise.is_zero());
  EXPECT_TRUE(noise.sample().isZero(0.0));
}

TEST(TrackerGaussianNoise, RejectsIndefiniteOrAsymmetricCovariance) {
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 0.0, 0.0, -1.0;
  EXPECT_THROW(GaussianNoise<2>(indefinite, 1), std::invalid_argument);
  Eigen::Matrix2d asymmetric;
  asymmetric << 1.0, 0.5, 0.0, 1.0;
  EXPECT_THROW(GaussianNoise<2>(asymmetric, 1), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::tracker
