// The NMPC's prediction model and its derivatives, against finite
// differences and hand cases.
#include "nmpc_model.h"

#include <cmath>

#include <gtest/gtest.h>

namespace gnep::tracker::nmpc_detail {
namespace {

constexpr double kRear = 1.375;  // half the default wheelbase

TEST(TrackerNmpcModel, EulerStepHandCase) {
  const StateVector x = (StateVector() << 1.0, 2.0, 0.0, 10.0, 0.0).finished();
  const StateVector next = euler_step(x, ControlVector(1.0, 0.2), kRear, 0.25, 0.5);
  EXPECT_DOUBLE_EQ(next(kX), 6.0);  // 1 + 0.5 * 10
  EXPECT_DOUBLE_EQ(next(kY), 2.0);
  EXPECT_DOUBLE_EQ(next(kHeading), 0.0);  // no steer yet
  EXPECT_DOUBLE_EQ(next(kSpeed), 10.5);
  EXPECT_DOUBLE_EQ(next(kSteer), 0.1);
}

TEST(TrackerNmpcModel, PlainEulerMatchesSilModelDerivative) {
  // With no lookahead, F is the right-hand side of (20a), (20b), (20e).
  const KinematicTerms k = evaluate_kinematic_terms(0.3, 12.0, 0.2, kRear, 0.0);
  const double beta = std::atan(0.5 * std::tan(0.2));
  EXPECT_NEAR(k.value(0), 12.0 * std::cos(0.3 + beta), 1e-14);
  EXPECT_NEAR(k.value(1), 12.0 * std::sin(0.3 + beta), 1e-14);
  EXPECT_NEAR(k.value(2), 12.0 * std::sin(beta) / kRear, 1e-14);
}

// With lookahead dt/2, one step along a circle (constant speed and steer)
// lands exactly on the circle: the chord of the arc points along the
// direction of travel at the arc's middle, and its length v dt is the arc's
// to second order.
TEST(TrackerNmpcModel, MidpointDirectionFollowsTheCircle) {
  const double v = 17.0, steer = 0.05, dt = 0.5;
  const StateVector x = (StateVector() << 0.0, 0.0, 0.0, v, steer).finished();
  const double beta = std::atan(0.5 * std::tan(steer));
  const double radius = kRear / std::sin(beta);
  const double cx = -radius * std::sin(beta), cy = radius * std::cos(beta);
  const StateVector midpoint = euler_step(x, ControlVector::Zero(), kRear, 0.5 * dt, dt);
  const StateVector plain = euler_step(x, ControlVector::Zero(), kRear, 0.0, dt);
  const double midpoint_error = std::abs(std::hypot(midpoint(kX) - cx, midpoint(kY) - cy) - radius);
  const double plain_error = std::abs(std::hypot(plain(kX) - cx, plain(kY) - cy) - radius);
  EXPECT_LT(midpoint_error, 0.005);
  EXPECT_GT(plain_error, 10 * midpoint_error);
}

TEST(TrackerNmpcModel, SideSlipDerivativesMatchFiniteDifferences) {
  const double h = 1e-5;
  for (double d = -0.6; d <= 0.6; d += 0.05) {
    const SideSlip s = evaluate_side_slip(d);
    EXPECT_NEAR(s.first, (evaluate_side_slip(d + h).value - evaluate_side_slip(d - h).value) / (2 * h), 1e-8);
    EXPECT_NEAR(s.second, (evaluate_side_slip(d + h).first - evaluate_side_slip(d - h).first) / (2 * h), 1e-7);
  }
}

class TrackerNmpcModelDerivatives : public ::testing::TestWithParam<double> {};

TEST_P(TrackerNmpcModelDerivatives, JacobianAndHessiansMatchFiniteDifferences) {
  const double h = 1e-5;
  const double lookahead = GetParam();
  const Eigen::Vector3d z(0.4, 9.0, -0.25);  // heading, speed, steer
  auto eval = [lookahead](const Eigen::Vector3d& p) {
    return evaluate_kinematic_terms(p(0), p(1), p(2), kRear, lookahead);
  };
  const KinematicTerms k = eval(z);
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    step(c) = h;
    const KinematicTerms plus = eval(z + step);
    const KinematicTerms minus = eval(z - step);
    const Eigen::Vector3d jacobian_column = (plus.value - minus.value) / (2 * h);
    EXPECT_LT((jacobian_column - k.jacobian.col(c)).cwiseAbs().maxCoeff(), 1e-7) << c;
    for (int r = 0; r < 3; ++r) {
      const Eigen::Vector3d hessian_column = (plus.jacobian.row(r) - minus.jacobian.row(r)).transpose() / (2 * h);
      EXPECT_LT((hessian_column - k.hessian[r].col(c)).cwiseAbs().maxCoeff(), 1e-6) << "r " << r << " c " << c;
      EXPECT_TRUE(k.hessian[r].isApprox(k.hessian[r].transpose(), 1e-15));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Lookahead, TrackerNmpcModelDerivatives, ::testing::Values(0.0, 0.25));

}  // namespace
}  // namespace gnep::tracker::nmpc_detail
