// The real-time-iteration backend against Ipopt, the reference: iterated to
// convergence it reaches Ipopt's optimum of (18); in closed loop, with its
// default budget, its applied controls stay close to Ipopt's on the same
// problems.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "gnep/tracker/kinematic_model.h"
#include "gnep/tracker/nmpc.h"
#include "gnep/tracker/trajectory_generator.h"

#include "tracker_test_support.h"

namespace gnep::tracker {
namespace {

using testing::kLaneWidth;
using testing::kRoad;

// A plan at `speed` that accelerates by `accel` per second (capped at 17).
LanePlan steady_plan(double speed, double accel) {
  LanePlan plan;
  double s = 0.0;
  for (int k = 0; k <= 10; ++k) {
    const double v = std::min(17.0, speed + accel * 0.4 * k);
    plan.s_m.push_back(s);
    plan.speed_mps.push_back(v);
    plan.lane.push_back(0.0);
    if (k < 10) plan.lane_command.push_back(0.0);
    s += v * 0.4;
  }
  return plan;
}

std::vector<ReferencePose> reference_along(const LaneChangePath& path, double speed, double accel) {
  return sample_reference({}, kRoad, path, 0.0, steady_plan(speed, accel), 0.0);
}

NmpcOptions converged_ipopt_options() {
  NmpcOptions options;
  options.backend = NmpcBackend::kIpopt;
  options.ipopt.tolerance = 1e-10;
  options.ipopt.max_iterations = 200;
  options.ipopt.max_cpu_time_s = 10.0;
  return options;
}

NmpcOptions converged_rti_options() {
  NmpcOptions options;
  options.rti.max_sqp_iterations = 200;
  options.rti.step_tolerance = 1e-9;
  return options;
}

struct Problem {
  const char* name;
  NmpcState state;
  std::vector<ReferencePose> reference;
};

std::vector<Problem> problems() {
  const LaneChangePath straight({0.0, 0.0}, {2000.0, 0.0}, kLaneWidth, {});
  const LaneChangePath change({0.0, 0.0}, {54.0, 1.0}, kLaneWidth, {});
  return {
      {"offset from a straight line", {0.0, 0.5, 0.05, 14.0, 0.0}, reference_along(straight, 15.0, 0.0)},
      {"lane change at 17 m/s", {0.0, 0.0, 0.0, 17.0, 0.0}, reference_along(change, 17.0, 0.0)},
      {"lane change while braking", {0.0, 0.2, -0.02, 16.0, 0.05}, reference_along(change, 15.0, -1.0)},
      // Acceleration slack active: the plan asks for 3 m/s^2, (18d) allows 2.
      {"start from standstill", {0.0, 0.0, 0.0, 0.0, 0.0}, reference_along(change, 0.0, 3.0)},
  };
}

// Iterated until its steps vanish, the SQP stops at Ipopt's optimum.
TEST(TrackerNmpcRti, IteratedToConvergenceItReachesIpoptsOptimum) {
  for (const Problem& p : problems()) {
    Nmpc rti(converged_rti_options());
    Nmpc ipopt(converged_ipopt_options());
    const NmpcSolution& a = rti.solve(p.state, p.reference, 0.0);
    const NmpcSolution& b = ipopt.solve(p.state, p.reference, 0.0);
    ASSERT_EQ(a.status, NmpcStatus::kOptimal) << p.name;
    ASSERT_EQ(b.status, NmpcStatus::kOptimal) << p.name;
    EXPECT_NEAR(a.cost, b.cost, 1e-7 * (1.0 + b.cost)) << p.name;
    for (std::size_t i = 0; i < a.controls.size(); ++i) {
      EXPECT_NEAR(a.controls[i].acceleration_mps2, b.controls[i].acceleration_mps2, 1e-5) << p.name << ", step " << i;
      EXPECT_NEAR(a.controls[i].steering_rate_radps, b.controls[i].steering_rate_radps, 1e-5)
          << p.name << ", step " << i;
      EXPECT_NEAR(a.states[i + 1].y, b.states[i + 1].y, 1e-5) << p.name << ", step " << i;
    }
    EXPECT_NEAR(a.acceleration_slack, b.acceleration_slack, 1e-5) << p.name;
    EXPECT_NEAR(a.steering_slack, b.steering_slack, 1e-5) << p.name;
    std::printf("%s: %d SQP steps (%d QP iterations), Ipopt %d iterations, cost %.6f\n", p.name, a.iterations,
                a.qp_iterations, b.iterations, b.cost);
  }
  // The standstill problem does use its slack.
  Nmpc ipopt(converged_ipopt_options());
  EXPECT_GT(ipopt.solve(problems().back().state, problems().back().reference, 0.0).acceleration_slack, 0.1);
}

// One step per solve() on an unchanged problem: the line search makes the cost
// fall at every step, down to Ipopt's optimum, even from standstill with the
// reference tens of metres ahead.
TEST(TrackerNmpcRti, EachStepLowersTheCost) {
  for (const Problem& p : problems()) {
    NmpcOptions options;
    options.rti.max_sqp_iterations = 1;
    Nmpc rti(options);
    double previous = std::numeric_limits<double>::infinity();
    NmpcStatus status = NmpcStatus::kNumericalError;
    int steps = 0;
    for (; steps < 60 && status != NmpcStatus::kOptimal; ++steps) {
      const NmpcSolution& s = rti.solve(p.state, p.reference, 0.0);
      EXPECT_LE(s.cost, previous * (1.0 + 1e-12)) << p.name << ", step " << steps;
      previous = s.cost;
      status = s.status;
      if (steps == 0) {
        EXPECT_EQ(status, NmpcStatus::kRealTimeIteration) << p.name;
      }
    }
    EXPECT_EQ(status, NmpcStatus::kOptimal) << p.name;
    Nmpc ipopt(converged_ipopt_options());
    EXPECT_NEAR(previous, ipopt.solve(p.state, p.reference, 0.0).cost, 1e-4 * (1.0 + previous)) << p.name;
    std::printf("%s: converged in %d real-time iterations\n", p.name, steps);
  }
}

// The car driven by the real-time iteration (default budget) along a
// reference that jumps twice, as the car side's do: lane keeping until a
// lane-change path is laid from the car at 2 s (the reference's end moves a
// lane sideways between two ticks), and a plan that drops from 17 to 14 m/s
// at 6 s. At every tick Ipopt solves the same problem (same state, reference
// and elapsed time, its own warm start). Bounds on u_0: at ticks where the
// SQP converged, the Ipopt tolerance's own criterion (1e-3 m/s^2, 3e-4
// rad/s, see NmpcIpoptOptions::tolerance); at ticks where it spent its
// budget, 1 % of each control's range: 0.05 m/s^2 and 0.01 rad/s.
TEST(TrackerNmpcRti, ClosedLoopControlsFollowIpopt) {
  const LaneChangePath keep({0.0, 0.0}, {2000.0, 0.0}, kLaneWidth, {});
  std::optional<LaneChangePath> change;
  const KinematicModelParams model;
  Nmpc rti;
  Nmpc ipopt(converged_ipopt_options());
  VehicleState car{0.0, 0.0, 17.0, 0.0, 0.0};
  double steer = 0.0;
  double worst_a = 0.0, worst_w = 0.0, worst_budget_a = 0.0, worst_budget_w = 0.0;
  int budget_spent = 0;
  for (int p = 0; p < 150; ++p) {
    const core::RoadPose here = kRoad.to_road({car.x, car.y});
    if (p == 20) change.emplace(here, core::RoadPose{here.s_m + 60.0, 1.0}, kLaneWidth, TrajectoryGeneratorOptions{});
    const LaneChangePath& path = change ? *change : keep;
    const LanePlan plan = steady_plan(p < 60 ? 17.0 : 14.0, 0.0);
    const std::vector<ReferencePose> ref = sample_reference({}, kRoad, path, path.arc_length_at(here.s_m), plan, 0.0);
    const NmpcState state{car.x, car.y, car.theta, car.v, steer};
    const NmpcSolution& a = rti.solve(state, ref, 0.1);
    const NmpcSolution& b = ipopt.solve(state, ref, 0.1);
    ASSERT_TRUE(has_solution(a.status));
    ASSERT_EQ(b.status, NmpcStatus::kOptimal);
    const double da = std::abs(a.controls[0].acceleration_mps2 - b.controls[0].acceleration_mps2);
    const double dw = std::abs(a.controls[0].steering_rate_radps - b.controls[0].steering_rate_radps);
    if (a.status == NmpcStatus::kOptimal) {
      worst_a = std::max(worst_a, da);
      worst_w = std::max(worst_w, dw);
    } else {
      ++budget_spent;
      worst_budget_a = std::max(worst_budget_a, da);
      worst_budget_w = std::max(worst_budget_w, dw);
    }
    for (int k = 0; k < 10; ++k) {
      steer += a.controls[0].steering_rate_radps * 0.01;
      car = rk4_step(model, car, {a.controls[0].acceleration_mps2, steer}, 0.01);
    }
  }
  std::printf("converged ticks: |da| %.2g |dw| %.2g; %d ticks on budget: |da| %.2g |dw| %.2g\n", worst_a, worst_w,
              budget_spent, worst_budget_a, worst_budget_w);
  EXPECT_GE(budget_spent, 1);   // the jumps do use the budget
  EXPECT_LE(budget_spent, 15);  // at most a tenth of the ticks
  EXPECT_LE(worst_a, 1e-3);
  EXPECT_LE(worst_w, 3e-4);
  EXPECT_LE(worst_budget_a, 0.05);
  EXPECT_LE(worst_budget_w, 0.01);
  EXPECT_NEAR(kRoad.to_road({car.x, car.y}).l_lanes, 1.0, 0.02);  // and it got there
}

// A QP that runs out of iterations keeps the previous iterate (here, from a
// cold start, zero controls) and says so.
TEST(TrackerNmpcRti, QpBudgetHitKeepsThePreviousIterate) {
  NmpcOptions options;
  options.rti.qp_max_iterations = 1;
  Nmpc rti(options);
  const Problem p = problems()[1];
  const NmpcSolution& s = rti.solve(p.state, p.reference, 0.0);
  EXPECT_EQ(s.status, NmpcStatus::kIterationLimit);
  EXPECT_FALSE(has_solution(s.status));
  for (const NmpcControl& u : s.controls) {
    EXPECT_EQ(u.acceleration_mps2, 0.0);
    EXPECT_EQ(u.steering_rate_radps, 0.0);
  }
}

}  // namespace
}  // namespace gnep::tracker
