// The small dense QP solver of the real-time iteration: against closed-form
// solutions, and against the KKT conditions on random strictly convex QPs.
#include "dense_qp.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace gnep::tracker::nmpc_detail {
namespace {

Eigen::MatrixXd random_spd(std::mt19937_64& g, int n) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = normal(g);
  return a * a.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

// No constraints: z = -H^-1 g.
TEST(TrackerDenseQp, UnconstrainedIsTheNewtonStep) {
  std::mt19937_64 g(1);
  const Eigen::MatrixXd H = random_spd(g, 6);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, -3.0, 2.0);
  DenseQpSolver solver(6, 0);
  const DenseQpResult& r = solver.solve(H, q, Eigen::MatrixXd(0, 6), Eigen::VectorXd(0), {});
  ASSERT_EQ(r.status, DenseQpStatus::kSolved);
  const Eigen::VectorXd expected = -H.ldlt().solve(q);
  EXPECT_LT((r.z - expected).lpNorm<Eigen::Infinity>(), 1e-9);
}

// H = I, box constraints: the solution is the projection of -g on the box,
// and the multipliers are how far -g lies outside it.
TEST(TrackerDenseQp, BoxWithIdentityIsAProjection) {
  const int n = 5;
  Eigen::VectorXd q(n);
  q << 3.0, -0.2, 0.0, -5.0, 0.9;
  Eigen::MatrixXd C(2 * n, n);
  C << Eigen::MatrixXd::Identity(n, n), -Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd d = Eigen::VectorXd::Constant(2 * n, 1.0);  // -1 <= z <= 1
  DenseQpSolver solver(n, 2 * n);
  const DenseQpResult& r = solver.solve(Eigen::MatrixXd::Identity(n, n), q, C, d, DenseQpOptions{});
  ASSERT_EQ(r.status, DenseQpStatus::kSolved);
  Eigen::VectorXd expected(n);
  expected << -1.0, 0.2, 0.0, 1.0, -0.9;
  // At an active bound z is off by about s = mu / lambda, mu ~ 1e-9 x the
  // objective's size.
  EXPECT_LT((r.z - expected).lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_NEAR(r.lambda(n + 0), 2.0, 1e-7);  // -z <= 1 active, g = 3: lambda = 3 - 1
  EXPECT_NEAR(r.lambda(3), 4.0, 1e-7);      // z <= 1 active, g = -5: lambda = 5 - 1
  EXPECT_NEAR(r.lambda(1), 0.0, 1e-7);
}

// Random feasible problems (d = C z0 + a random margin, some margins zero so
// that constraints are active at the optimum): the result satisfies the KKT
// conditions.
TEST(TrackerDenseQp, RandomProblemsMeetTheKktConditions) {
  std::mt19937_64 g(7);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 2 + trial % 23;
    const int m = 3 * n;
    const Eigen::MatrixXd H = random_spd(g, n);
    Eigen::VectorXd q(n), z0(n), d(m);
    Eigen::MatrixXd C(m, n);
    for (int i = 0; i < n; ++i) q(i) = 10.0 * normal(g), z0(i) = normal(g);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) C(i, j) = normal(g);
    for (int i = 0; i < m; ++i) d(i) = C.row(i).dot(z0) + (uniform(g) < 0.3 ? 0.0 : uniform(g));
    DenseQpSolver solver(n, m);
    const DenseQpResult& r = solver.solve(H, q, C, d, DenseQpOptions{});
    ASSERT_EQ(r.status, DenseQpStatus::kSolved) << "trial " << trial;
    const double scale = 1.0 + q.lpNorm<Eigen::Infinity>();
    const Eigen::VectorXd stationarity = H * r.z + q + C.transpose() * r.lambda;
    EXPECT_LT(stationarity.lpNorm<Eigen::Infinity>(), 1e-7 * scale) << "trial " << trial;
    const Eigen::VectorXd residual = d - C * r.z;
    EXPECT_GT(residual.minCoeff(), -1e-7) << "trial " << trial;
    EXPECT_GE(r.lambda.minCoeff(), 0.0) << "trial " << trial;
    EXPECT_LT(residual.cwiseMax(0.0).dot(r.lambda), 1e-6 * scale) << "trial " << trial;
    EXPECT_LT(r.iterations, 40) << "trial " << trial;
  }
}

TEST(TrackerDenseQp, BudgetAndBadInputHaveTheirStatus) {
  std::mt19937_64 g(3);
  const Eigen::MatrixXd H = random_spd(g, 4);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(4, 5.0);
  const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(4, 4);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(4, -1.0);  // z <= -1, the unconstrained z is not
  DenseQpSolver solver(4, 4);
  DenseQpOptions one;
  one.max_iterations = 1;
  EXPECT_EQ(solver.solve(H, q, C, d, one).status, DenseQpStatus::kIterationLimit);
  EXPECT_EQ(solver.solve(H, q, C, d, {}).status, DenseQpStatus::kSolved);
  // Infeasible (z_0 <= -1 and -z_0 <= -1): never reported solved.
  Eigen::MatrixXd C2(2, 4);
  C2.setZero();
  C2(0, 0) = 1.0;
  C2(1, 0) = -1.0;
  DenseQpSolver small(4, 2);
  EXPECT_NE(small.solve(H, q, C2, Eigen::Vector2d(-1.0, -1.0), {}).status, DenseQpStatus::kSolved);
  Eigen::VectorXd nan_q = q;
  nan_q(2) = std::nan("");
  EXPECT_EQ(solver.solve(H, nan_q, C, d, {}).status, DenseQpStatus::kNumericalError);
  EXPECT_THROW(solver.solve(H, q, C2, Eigen::Vector2d(1.0, 1.0), {}), std::invalid_argument);
  EXPECT_STREQ(to_string(DenseQpStatus::kSolved), "Solved");
}

}  // namespace
}  // namespace gnep::tracker::nmpc_detail
