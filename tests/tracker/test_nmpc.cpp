// The NMPC (18) in closed loop, with the SiL model (20) as the car: the
// powertrain lag tau and the RK4-integrated continuous dynamics are model
// mismatch the NMPC does not know about. Every behaviour test runs on both
// backends (the real-time iteration and Ipopt).
#include "gnep/tracker/nmpc.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "gnep/tracker/kinematic_model.h"
#include "gnep/tracker/trajectory_generator.h"

#include "tracker_test_support.h"

namespace gnep::tracker {
namespace {

constexpr double kControlPeriod = 0.1;  // NMPC re-solved at 10 Hz
using testing::constant_speed_plan;
using testing::kLaneWidth;

struct LoopResult {
  double max_cross_track_m = 0.0;  // from the path, over the whole run
  double final_cross_track_m = 0.0;
  double final_heading_error = 0.0;
  double final_speed_error = 0.0;
  double max_lane = -1e9;  // largest lane position reached
  double max_abs_steer = 0.0;
  double max_abs_steer_rate = 0.0;
  double max_solve_s = 0.0;
  int failed_solves = 0;
  int solves = 0;
};

// Drives the car (model (20) plus a steering-angle state moved at the
// NMPC's steering rate) along `path` at `speed` for `duration_s`.
LoopResult run_closed_loop(const NmpcOptions& options, const LaneChangePath& path, double speed, VehicleState car,
                           double duration_s) {
  const StraightRoad road({0.0, 0.0}, 0.0, kLaneWidth);
  const LanePlan plan = constant_speed_plan(speed);
  const KinematicModelParams model;
  Nmpc nmpc(options);
  double steer = 0.0;
  LoopResult r;
  const int periods = static_cast<int>(std::lround(duration_s / kControlPeriod));
  for (int p = 0; p < periods; ++p) {
    const core::RoadPose here = road.to_road({car.x, car.y});
    const double arc = path.arc_length_at(here.s_m);
    const std::vector<ReferencePose> ref = sample_reference({}, road, path, arc, plan, 0.0);
    const NmpcSolution& sol = nmpc.solve({car.x, car.y, car.theta, car.v, steer}, ref, kControlPeriod);
    ++r.solves;
    if (!has_solution(sol.status)) ++r.failed_solves;
    r.max_solve_s = std::max(r.max_solve_s, sol.solve_time_s);
    const NmpcControl u = sol.controls.front();
    r.max_abs_steer_rate = std::max(r.max_abs_steer_rate, std::abs(u.steering_rate_radps));
    // Apply u_0 for one control period in 10 RK4 sub-steps.
    for (int k = 0; k < 10; ++k) {
      steer += u.steering_rate_radps * kControlPeriod / 10;
      car = rk4_step(model, car, {u.acceleration_mps2, steer}, kControlPeriod / 10);
    }
    r.max_abs_steer = std::max(r.max_abs_steer, std::abs(steer));
    const core::RoadPose now = road.to_road({car.x, car.y});
    const PathPose on_path = path.at(path.arc_length_at(now.s_m));
    const double cross_track = (now.l_lanes - on_path.position.l_lanes) * kLaneWidth;
    r.max_cross_track_m = std::max(r.max_cross_track_m, std::abs(cross_track));
    r.final_cross_track_m = cross_track;
    r.final_heading_error = car.theta - on_path.heading_rad;
    r.final_speed_error = car.v - speed;
    r.max_lane = std::max(r.max_lane, now.l_lanes);
  }
  std::printf(
      "max cross-track %.3f m, final %.4f m, heading %.4f rad, speed %.3f m/s, "
      "max lane %.4f, max steer %.3f, max rate %.3f, max solve %.1f ms, failed %d/%d\n",
      r.max_cross_track_m, r.final_cross_track_m, r.final_heading_error, r.final_speed_error, r.max_lane,
      r.max_abs_steer, r.max_abs_steer_rate, 1e3 * r.max_solve_s, r.failed_solves, r.solves);
  return r;
}

// The backend's own options, except Ipopt's CPU limit: these tests judge the
// tracking, and a sanitizer build needs several times the 0.05 s real-time
// default (one lane-change solve took 102 ms in CI). The limit's own
// behaviour is tested in test_nmpc_ipopt.cpp; its timing in bench_tracker.
NmpcOptions with_backend(NmpcBackend backend) {
  NmpcOptions options;
  options.backend = backend;
  options.ipopt.max_cpu_time_s = 10.0;
  return options;
}

// Options under which either backend solves to convergence (the real-time
// iteration stops after 3 SQP steps by default).
NmpcOptions converging(NmpcBackend backend) {
  NmpcOptions options = with_backend(backend);
  options.rti.max_sqp_iterations = 100;
  return options;
}

class TrackerNmpcBackends : public ::testing::TestWithParam<NmpcBackend> {};

INSTANTIATE_TEST_SUITE_P(Backend, TrackerNmpcBackends,
                         ::testing::Values(NmpcBackend::kRealTimeIteration, NmpcBackend::kIpopt),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// Straight line from an offset start: 0.5 m to the left, 0.05 rad off, 1 m/s
// slow. Tolerances after 8 s: 0.05 m cross-track, 0.01 rad, 0.1 m/s.
TEST_P(TrackerNmpcBackends, TracksAStraightLine) {
  const LaneChangePath path({0.0, 0.0}, {2000.0, 0.0}, kLaneWidth, {});
  const LoopResult r = run_closed_loop(with_backend(GetParam()), path, 15.0, {0.0, 0.5, 14.0, 0.0, 0.05}, 8.0);
  EXPECT_EQ(r.failed_solves, 0);
  EXPECT_LT(std::abs(r.final_cross_track_m), 0.05);
  EXPECT_LT(std::abs(r.final_heading_error), 0.01);
  EXPECT_LT(std::abs(r.final_speed_error), 0.1);
  // It starts 0.5 m off and heading away at 0.7 m/s: the error peaks just
  // after the start.
  EXPECT_LE(r.max_cross_track_m, 0.8);
}

// Lane change at 17 m/s along the generated path (54 m, one lane left).
// Tolerances: cross-track <= 0.3 m throughout, <= 0.05 m at the end of 12 s,
// overshoot past the target lane <= 0.05 lane, steering rate within its
// hard bounds, steering angle within its soft bounds.
TEST_P(TrackerNmpcBackends, TracksALaneChange) {
  const LaneChangePath path({0.0, 0.0}, {54.0, 1.0}, kLaneWidth, {});
  const LoopResult r = run_closed_loop(with_backend(GetParam()), path, 17.0, {0.0, 0.0, 17.0, 0.0, 0.0}, 12.0);
  EXPECT_EQ(r.failed_solves, 0);
  EXPECT_LE(r.max_cross_track_m, 0.3);
  EXPECT_LT(std::abs(r.final_cross_track_m), 0.05);
  EXPECT_LE(r.max_lane - 1.0, 0.05);
  EXPECT_LE(r.max_abs_steer_rate, NmpcLimits{}.steering_rate_max_radps + 1e-6);
  EXPECT_LE(r.max_abs_steer, NmpcLimits{}.steering_max_rad + 1e-3);
}

std::vector<ReferencePose> straight_reference(double speed) {
  std::vector<ReferencePose> ref;
  for (int i = 0; i <= 11; ++i) ref.push_back({speed * 0.5 * i, 0.0, 0.0, speed});
  return ref;
}

// Solving the same problem again from the (unshifted) previous solution
// takes next to no iterations; a reset goes back to a cold start.
TEST_P(TrackerNmpcBackends, WarmStartFromThePreviousSolution) {
  Nmpc nmpc(converging(GetParam()));
  const NmpcState start{0.0, 0.4, 0.02, 15.0, 0.0};
  const std::vector<ReferencePose> ref = straight_reference(15.0);
  const NmpcSolution cold = nmpc.solve(start, ref, 0.0);
  ASSERT_EQ(cold.status, NmpcStatus::kOptimal);
  const NmpcSolution warm = nmpc.solve(start, ref, 0.0);
  ASSERT_EQ(warm.status, NmpcStatus::kOptimal);
  EXPECT_LT(warm.iterations, cold.iterations);
  // Ipopt: at most 2 iterations; the SQP: its first step is already below
  // the step tolerance.
  EXPECT_LE(warm.iterations, GetParam() == NmpcBackend::kIpopt ? 2 : 1);
  EXPECT_NEAR(warm.cost, cold.cost, 1e-6 * (1.0 + cold.cost));
  nmpc.reset_warm_start();
  EXPECT_EQ(nmpc.solve(start, ref, 0.0).iterations, cold.iterations);
  // The solution starts at the given state and is consistent in size.
  ASSERT_EQ(warm.states.size(), 12u);
  ASSERT_EQ(warm.controls.size(), 11u);
  EXPECT_EQ(warm.states.front().y, 0.4);
  // It steers right, towards the line.
  EXPECT_LT(warm.controls.front().steering_rate_radps, 0.0);
  EXPECT_EQ(warm.backend, GetParam());
  EXPECT_GT(warm.cpu_time_s, 0.0);
  EXPECT_GE(warm.solve_time_s, 0.0);
}

// Reference headings a full turn away from the car's are the same heading.
TEST_P(TrackerNmpcBackends, ReferenceHeadingsAreUnwrapped) {
  constexpr double kTwoPi = 6.283185307179586;
  std::vector<ReferencePose> ref = straight_reference(10.0);
  Nmpc plain(with_backend(GetParam()));
  const NmpcSolution a = plain.solve({0.0, 0.0, 0.0, 10.0, 0.0}, ref, 0.0);
  for (ReferencePose& pose : ref) pose.heading_rad += kTwoPi;
  Nmpc wrapped(with_backend(GetParam()));
  const NmpcSolution b = wrapped.solve({0.0, 0.0, 0.0, 10.0, 0.0}, ref, 0.0);
  EXPECT_NEAR(a.cost, b.cost, 1e-9);
  EXPECT_NEAR(b.cost, 0.0, 1e-6);
}

// The steering slack of (18c) with the tracking weights almost off, so that
// only the bounds, the steering-rate weight R = 10 and the slack weight 1e4
// matter. The car starts past the 0.5 rad limit; the rate is bounded by
// 0.5 rad/s, so after the first 0.5 s step delta_1 >= delta_0 - 0.25.
TEST_P(TrackerNmpcBackends, SlackAbsorbsAnInfeasibleSteeringBound) {
  NmpcOptions options = converging(GetParam());
  options.weights.state << 0.0, 0.0, 0.0, 0.0, 1e-3;
  options.weights.terminal = options.weights.state;
  // delta_0 = 0.7: reachable (omega_0 = -0.4), but a whisker of slack is
  // cheaper than the last bit of rate: minimising 10 w^2 + 1e4 eps^2 with
  // eps = 0.7 + 0.5 w - 0.5 gives eps = 8e-4.
  Nmpc feasible(options);
  const NmpcSolution s = feasible.solve({0.0, 0.0, 0.0, 5.0, 0.7}, straight_reference(5.0), 0.0);
  EXPECT_EQ(s.status, NmpcStatus::kOptimal);
  EXPECT_NEAR(s.steering_slack, 8e-4, 2e-4);
  // delta_0 = 0.9: even at full rate delta_1 = 0.65, so eps_theta = 0.15.
  Nmpc infeasible(options);
  const NmpcSolution far = infeasible.solve({0.0, 0.0, 0.0, 5.0, 0.9}, straight_reference(5.0), 0.0);
  EXPECT_EQ(far.status, NmpcStatus::kOptimal);
  EXPECT_NEAR(far.controls[0].steering_rate_radps, -0.5, 1e-6);
  EXPECT_NEAR(far.steering_slack, 0.15, 1e-3);
  EXPECT_LE(far.states[1].steering_rad, 0.5 + far.steering_slack + 1e-6);
}

// A state with NaN in it is a numerical error, never a crash, on both.
TEST_P(TrackerNmpcBackends, NanStateIsANumericalError) {
  Nmpc nmpc(with_backend(GetParam()));
  const double nan = std::nan("");
  const NmpcSolution& s = nmpc.solve({0.0, nan, 0.0, 15.0, 0.0}, straight_reference(15.0), 0.1);
  EXPECT_EQ(s.status, NmpcStatus::kNumericalError);
  EXPECT_FALSE(has_solution(s.status));
}

TEST(TrackerNmpc, StatusNames) {
  EXPECT_STREQ(to_string(NmpcStatus::kOptimal), "Optimal");
  EXPECT_STREQ(to_string(NmpcStatus::kRealTimeIteration), "RealTimeIteration");
  EXPECT_STREQ(to_string(NmpcStatus::kIterationLimit), "IterationLimit");
  EXPECT_STREQ(to_string(NmpcStatus::kNumericalError), "NumericalError");
  EXPECT_TRUE(has_solution(NmpcStatus::kAcceptable));
  EXPECT_TRUE(has_solution(NmpcStatus::kRealTimeIteration));
  EXPECT_FALSE(has_solution(NmpcStatus::kIterationLimit));
  EXPECT_FALSE(has_solution(NmpcStatus::kTimeLimit));
  EXPECT_STREQ(to_string(NmpcBackend::kIpopt), "ipopt");
  EXPECT_STREQ(to_string(NmpcBackend::kRealTimeIteration), "rti");
  // A failing check on a status prints its name, not a number.
  EXPECT_EQ(::testing::PrintToString(NmpcStatus::kTimeLimit), "TimeLimit");
  EXPECT_EQ(::testing::PrintToString(NmpcBackend::kIpopt), "ipopt");
}

TEST(TrackerNmpc, RejectsBadInput) {
  NmpcOptions options;
  options.horizon_steps = 0;
  EXPECT_THROW(Nmpc{options}, std::invalid_argument);
  options = {};
  options.rti.max_sqp_iterations = 0;
  EXPECT_THROW(Nmpc{options}, std::invalid_argument);
  options = {};
  options.backend = NmpcBackend::kIpopt;
  options.ipopt.ipopt_string_options["no_such_option"] = "yes";
  EXPECT_THROW(Nmpc{options}, std::invalid_argument);
  Nmpc nmpc;
  EXPECT_THROW(nmpc.solve({}, std::vector<ReferencePose>(5), 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::tracker
