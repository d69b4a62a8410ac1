#include "gnep/planner/chance_constraints.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace gnep::planner {
namespace {

TEST(planner_chance_constraints, QuantileMatchesTables) {
  // Phi^{-1} to 12 digits (standard tables).
  EXPECT_NEAR(standard_normal_quantile(0.95), 1.6448536269514722, 1e-12);
  EXPECT_NEAR(standard_normal_quantile(0.975), 1.9599639845400540, 1e-12);
  EXPECT_NEAR(standard_normal_quantile(0.99), 2.3263478740408408, 1e-12);
  EXPECT_NEAR(standard_normal_quantile(0.999), 3.0902323061678132, 1e-12);
  EXPECT_EQ(standard_normal_quantile(0.5), 0.0);
  EXPECT_NEAR(standard_normal_quantile(0.05), -1.6448536269514722, 1e-12);
}

TEST(planner_chance_constraints, QuantileInvertsTheCdf) {
  for (double p : {1e-9, 0.001, 0.1, 0.3, 0.51, 0.7, 0.9, 0.99999, 1.0 - 1e-9}) {
    const double x = standard_normal_quantile(p);
    EXPECT_NEAR(0.5 * std::erfc(-x / std::sqrt(2.0)), p, 1e-14 + 1e-12 * p) << p;
  }
  EXPECT_THROW(standard_normal_quantile(0.0), std::invalid_argument);
  EXPECT_THROW(standard_normal_quantile(1.0), std::invalid_argument);
  EXPECT_THROW(standard_normal_quantile(std::nan("")), std::invalid_argument);
}

TEST(planner_chance_constraints, TighteningGrowsWithThePredictionStep) {
  // Defaults: alpha 0.95, sigma_k = 0.3 m + 0.3 m/s * k * 0.4 s, T = 20.
  const MpcParams mpc;
  const std::vector<double> gaps = chance_constraint_gaps({}, mpc);
  ASSERT_EQ(gaps.size(), 21u);
  const double z = 1.6448536269514722;
  EXPECT_NEAR(gaps[0], z * 0.3, 1e-12);                 // 0.4935 m
  EXPECT_NEAR(gaps[5], z * (0.3 + 0.3 * 2.0), 1e-12);   // t = 2 s: 1.4804 m
  EXPECT_NEAR(gaps[20], z * (0.3 + 0.3 * 8.0), 1e-12);  // t = 8 s: 4.4411 m
  EXPECT_NEAR(gaps[20], 4.441104792768975, 1e-9);
}

TEST(planner_chance_constraints, HalfProbabilityMeansNoTightening) {
  ChanceConstraintParams c;
  c.alpha = 0.5;
  for (double g : chance_constraint_gaps(c, MpcParams{})) EXPECT_EQ(g, 0.0);
}

TEST(planner_chance_constraints, RejectsBadParameters) {
  ChanceConstraintParams c;
  c.alpha = 0.4;  // would loosen the gap
  EXPECT_THROW(chance_constraint_gaps(c, MpcParams{}), std::invalid_argument);
  c.alpha = 1.0;
  EXPECT_THROW(chance_constraint_gaps(c, MpcParams{}), std::invalid_argument);
  c = {};
  c.sigma_rate_mps = -0.1;
  EXPECT_THROW(chance_constraint_gaps(c, MpcParams{}), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::planner
