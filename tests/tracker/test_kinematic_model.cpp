#include "gnep/tracker/kinematic_model.h"

#include <cmath>

#include <gtest/gtest.h>

namespace gnep::tracker {
namespace {

VehicleState integrate(const KinematicModelParams& params, VehicleState state, const ModelInput& input,
                       double duration_s, int steps) {
  const double dt = duration_s / steps;
  for (int i = 0; i < steps; ++i) state = rk4_step(params, state, input, dt);
  return state;
}

// With a = u_a from the start, the lag is settled and the motion is a
// quadratic in time: RK4 integrates it exactly (to rounding).
TEST(TrackerKinematicModel, ConstantAccelerationOnStraightLineIsExact) {
  KinematicModelParams params;
  const double accel = 1.5;
  const double v0 = 3.0;
  const double heading = 0.3;
  const VehicleState start{10.0, -2.0, v0, accel, heading};
  const double t = 4.0;
  const VehicleState end = integrate(params, start, {accel, 0.0}, t, 40);

  const double distance = v0 * t + 0.5 * accel * t * t;
  EXPECT_NEAR(end.x, 10.0 + distance * std::cos(heading), 1e-10);
  EXPECT_NEAR(end.y, -2.0 + distance * std::sin(heading), 1e-10);
  EXPECT_NEAR(end.v, v0 + accel * t, 1e-12);
  EXPECT_NEAR(end.a, accel, 1e-12);
  EXPECT_DOUBLE_EQ(end.theta, heading);
}

// Step in u_a from rest: a = u (1 - e^{-t/tau}), v = u (t - tau (1 - e^{-t/tau})).
// RK4 is fourth order: halving the step must cut the error by about 16.
TEST(TrackerKinematicModel, AccelerationLagMatchesAnalyticWithFourthOrderError) {
  KinematicModelParams params;
  params.tau_s = 0.5;
  const double u = 2.0;
  const double t = 3.0;
  const double decay = std::exp(-t / params.tau_s);
  const double v_exact = u * (t - params.tau_s * (1.0 - decay));
  const double x_exact = u * (0.5 * t * t - params.tau_s * t + params.tau_s * params.tau_s * (1.0 - decay));

  const VehicleState coarse = integrate(params, {}, {u, 0.0}, t, 30);
  const VehicleState fine = integrate(params, {}, {u, 0.0}, t, 60);
  EXPECT_NEAR(fine.a, u * (1.0 - decay), 1e-7);
  EXPECT_NEAR(fine.v, v_exact, 1e-7);
  EXPECT_NEAR(fine.x, x_exact, 1e-7);
  const double ratio = std::abs(coarse.v - v_exact) / std::abs(fine.v - v_exact);
  EXPECT_GT(ratio, 12.0);
  EXPECT_LT(ratio, 20.0);
}

// Constant steer: the path curvature is sin(beta) / L_m whatever the speed,
// so the centre of gravity stays on a circle of radius L_m / sin(beta) even
// while the speed is still settling under the lag; once a = u_a = 0 the yaw
// rate is v / R.
TEST(TrackerKinematicModel, ConstantSteerDrivesACircle) {
  KinematicModelParams params;
  const double steer = 0.2;
  const double beta = side_slip_angle(steer);
  EXPECT_NEAR(beta, std::atan(0.5 * std::tan(steer)), 1e-15);
  const double radius = 0.5 * params.wheelbase_m / std::sin(beta);

  // Start with a = 0.8 and u_a = 0: the speed rises by a0 * tau and settles.
  const double v0 = 5.0;
  const double a0 = 0.8;
  VehicleState state{0.0, 0.0, v0, a0, 0.0};
  // The velocity points at theta + beta; the centre is to its left.
  const double cx = -radius * std::sin(beta);
  const double cy = radius * std::cos(beta);
  const double dt = 0.01;
  double max_radius_error = 0.0;
  for (int i = 0; i < 2000; ++i) {  // 20 s, about 40 tau
    state = rk4_step(params, state, {0.0, steer}, dt);
    max_radius_error = std::max(max_radius_error, std::abs(std::hypot(state.x - cx, state.y - cy) - radius));
  }
  EXPECT_LT(max_radius_error, 1e-8 * radius);
  const double v_settled = v0 + a0 * params.tau_s;
  EXPECT_NEAR(state.v, v_settled, 1e-9);
  EXPECT_NEAR(state.a, 0.0, 1e-9);

  // Settled: one more second turns the heading by v / R.
  const double theta_before = state.theta;
  for (int i = 0; i < 100; ++i) state = rk4_step(params, state, {0.0, steer}, dt);
  EXPECT_NEAR(state.theta - theta_before, v_settled / radius * 1.0, 1e-9);
}

TEST(TrackerKinematicModel, StraightAheadKeepsHeading) {
  KinematicModelParams params;
  const VehicleState end = integrate(params, {0, 0, 10, 0, -1.0}, {0.0, 0.0}, 2.0, 20);
  EXPECT_DOUBLE_EQ(end.theta, -1.0);
  EXPECT_NEAR(std::hypot(end.x, end.y), 20.0, 1e-12);
}

}  // namespace
}  // namespace gnep::tracker
