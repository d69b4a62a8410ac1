#include "gnep/planner/dense_qp.h"

#include <gtest/gtest.h>

#include <random>

namespace gnep::planner {
namespace {

// Checks the KKT conditions of min 0.5x'Hx+g'x s.t. Cx >= d at x.
void expect_kkt(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& C, const Eigen::VectorXd& d,
                const Eigen::VectorXd& x) {
  const Eigen::VectorXd s = C * x - d;
  EXPECT_GT(s.minCoeff(), -1e-8);
  std::vector<int> active;
  for (int i = 0; i < s.size(); ++i)
    if (s(i) < 1e-7) active.push_back(i);
  const Eigen::VectorXd grad = H * x + g;
  if (active.empty()) {
    EXPECT_LT(grad.norm(), 1e-8 * (1.0 + g.norm()));
    return;
  }
  Eigen::MatrixXd A(x.size(), active.size());
  for (size_t j = 0; j < active.size(); ++j) A.col(j) = C.row(active[j]).transpose();
  const Eigen::VectorXd lambda = A.colPivHouseholderQr().solve(grad);
  EXPECT_LT((A * lambda - grad).norm(), 1e-7 * (1.0 + grad.norm()));
  EXPECT_GT(lambda.minCoeff(), -1e-7);
}

TEST(planner_dense_qp, UnconstrainedMinimum) {
  Eigen::MatrixXd H(2, 2);
  H << 2, 0.5, 0.5, 1;
  const Eigen::VectorXd g = Eigen::Vector2d(-1, 3);
  DenseQp qp(H, g);
  ASSERT_EQ(qp.solve(), QpStatus::kOptimal);
  EXPECT_LT((qp.x() - H.ldlt().solve(-g)).norm(), 1e-12);
}

TEST(planner_dense_qp, BoxConstrainedByHand) {
  // min (x-2)^2 + (y+1)^2 on [0,1]^2 -> (1, 0), objective offset removed.
  const Eigen::MatrixXd H = 2.0 * Eigen::MatrixXd::Identity(2, 2);
  DenseQp qp(H, Eigen::Vector2d(-4, 2));
  qp.add_constraint(Eigen::Vector2d(1, 0), 0);
  qp.add_constraint(Eigen::Vector2d(-1, 0), -1);
  qp.add_constraint(Eigen::Vector2d(0, 1), 0);
  qp.add_constraint(Eigen::Vector2d(0, -1), -1);
  ASSERT_EQ(qp.solve(), QpStatus::kOptimal);
  EXPECT_NEAR(qp.x()(0), 1.0, 1e-12);
  EXPECT_NEAR(qp.x()(1), 0.0, 1e-12);
  EXPECT_NEAR(qp.objective(), 1 - 4 + 0, 1e-12);
}

TEST(planner_dense_qp, RandomProblemsSatisfyKkt) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 12, m = 1 + trial % 30;
    Eigen::MatrixXd M(n, n), C(m, n);
    for (int i = 0; i < n * n; ++i) M.data()[i] = N(rng);
    for (int i = 0; i < m * n; ++i) C.data()[i] = N(rng);
    const Eigen::MatrixXd H = M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd g(n), x_feasible(n), d(m);
    for (int i = 0; i < n; ++i) g(i) = 3 * N(rng), x_feasible(i) = N(rng);
    for (int i = 0; i < m; ++i) d(i) = C.row(i).dot(x_feasible) - std::abs(N(rng));  // feasible
    DenseQp qp(H, g);
    for (int i = 0; i < m; ++i) qp.add_constraint(C.row(i).transpose(), d(i));
    ASSERT_EQ(qp.solve(), QpStatus::kOptimal) << trial;
    expect_kkt(H, g, C, d, qp.x());
    EXPECT_NEAR(qp.objective(), 0.5 * qp.x().dot(H * qp.x()) + g.dot(qp.x()), 1e-9);
  }
}

TEST(planner_dense_qp, WarmStartEqualsColdStart) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N(0, 1);
  const int n = 8, m = 20;
  Eigen::MatrixXd M(n, n), C(m, n);
  for (int i = 0; i < n * n; ++i) M.data()[i] = N(rng);
  for (int i = 0; i < m * n; ++i) C.data()[i] = N(rng);
  const Eigen::MatrixXd H = M * M.transpose() + Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd g = Eigen::VectorXd::Ones(n) * 2;
  Eigen::VectorXd d(m);
  for (int i = 0; i < m; ++i) d(i) = -std::abs(N(rng));
  DenseQp warm(H, g), cold(H, g);
  for (int i = 0; i < m; ++i) cold.add_constraint(C.row(i).transpose(), d(i));
  for (int i = 0; i < m / 2; ++i) warm.add_constraint(C.row(i).transpose(), d(i));
  ASSERT_EQ(warm.solve(), QpStatus::kOptimal);
  DenseQp child = warm;  // a B&B child: parent + rows
  for (int i = m / 2; i < m; ++i) child.add_constraint(C.row(i).transpose(), d(i));
  ASSERT_EQ(child.solve(), QpStatus::kOptimal);
  ASSERT_EQ(cold.solve(), QpStatus::kOptimal);
  EXPECT_LT((child.x() - cold.x()).norm(), 1e-9);
  EXPECT_NEAR(child.objective(), cold.objective(), 1e-9);
}

TEST(planner_dense_qp, DetectsInfeasibility) {
  DenseQp qp(Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d::Zero());
  qp.add_constraint(Eigen::Vector2d(1, 1), 2);      // x + y >= 2
  qp.add_constraint(Eigen::Vector2d(-1, 0), -0.5);  // x <= 0.5
  qp.add_constraint(Eigen::Vector2d(0, -1), -0.5);  // y <= 0.5
  EXPECT_EQ(qp.solve(), QpStatus::kInfeasible);
}

TEST(planner_dense_qp, CutoffStopsEarlyWithAValidLowerBound) {
  const Eigen::MatrixXd H = 2.0 * Eigen::MatrixXd::Identity(1, 1);
  DenseQp qp(H, Eigen::VectorXd::Zero(1));
  qp.add_constraint(Eigen::VectorXd::Ones(1), 3.0);  // x >= 3: optimum 9
  EXPECT_EQ(qp.solve(5.0), QpStatus::kCutoff);
  EXPECT_GE(qp.objective(), 5.0);
  EXPECT_LE(qp.objective(), 9.0 + 1e-12);
}

TEST(planner_dense_qp, RejectsIndefiniteHessian) {
  Eigen::MatrixXd H(2, 2);
  H << 1, 0, 0, -1;
  DenseQp qp(H, Eigen::Vector2d::Zero());
  EXPECT_EQ(qp.solve(), QpStatus::kNotConvex);
}

}  // namespace
}  // namespace gnep::planner
