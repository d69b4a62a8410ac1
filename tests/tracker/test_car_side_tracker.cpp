// The car side end to end: a synthetic planner sends plans at 10 Hz, the
// SiL model (20) with a steering-angle state plays the car.
#include "gnep/tracker/car_side_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gnep/tracker/kinematic_model.h"

#include "tracker_test_support.h"

namespace gnep::tracker {
namespace {

constexpr double kPeriod = 0.1;  // plans and control at 10 Hz
using testing::kRoad;

// The plan a planner would send at time t from the car's position s: 17 m/s,
// lane command `from` until switch_time_s and `to` after it.
LanePlan synthetic_plan(double s, double t, double switch_time_s, double from, double to) {
  LanePlan plan;
  for (int k = 0; k <= 12; ++k) {
    const double command = t + 0.4 * k >= switch_time_s ? to : from;
    plan.s_m.push_back(s + 17.0 * 0.4 * k);
    plan.speed_mps.push_back(17.0);
    plan.lane.push_back(command);
    if (k < 12) plan.lane_command.push_back(command);
  }
  return plan;
}

struct DriveLog {
  std::vector<double> lane;
  std::vector<CarSideMode> modes;
  int failed = 0;
};

// The backend's options, except Ipopt's real-time CPU limit: the drives are
// judged on the car's lanes, modes and stops, and a sanitizer build can
// exceed the limit (see test_nmpc.cpp).
CarSideTrackerOptions untimed(NmpcBackend backend) {
  CarSideTrackerOptions options;
  options.nmpc.backend = backend;
  options.nmpc.ipopt.max_cpu_time_s = 10.0;
  return options;
}

DriveLog drive(NmpcBackend backend, double switch_time_s, double duration_s) {
  CarSideTracker car_side(untimed(backend), kRoad);
  const KinematicModelParams model;
  VehicleState car{0.0, 0.0, 17.0, 0.0, 0.0};
  double steer = 0.0;
  DriveLog run;
  for (int p = 0; p * kPeriod < duration_s; ++p) {
    const double t = p * kPeriod;
    car_side.set_plan(synthetic_plan(car.x, t, switch_time_s, 0.0, 1.0), t);
    const CarCommand cmd = car_side.update({car.x, car.y, car.theta, car.v, steer}, t);
    if (!has_solution(cmd.status)) ++run.failed;
    for (int k = 0; k < 10; ++k) {
      steer += cmd.steering_rate_radps * kPeriod / 10;
      car = rk4_step(model, car, {cmd.acceleration_mps2, steer}, kPeriod / 10);
    }
    run.lane.push_back(kRoad.to_road({car.x, car.y}).l_lanes);
    run.modes.push_back(car_side.mode());
  }
  return run;
}

// Both NMPC backends drive the car side.
class TrackerCarSideTrackerBackends : public ::testing::TestWithParam<NmpcBackend> {};

INSTANTIATE_TEST_SUITE_P(Backend, TrackerCarSideTrackerBackends,
                         ::testing::Values(NmpcBackend::kRealTimeIteration, NmpcBackend::kIpopt),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST_P(TrackerCarSideTrackerBackends, KeepsTheLaneWhenThePlanDoes) {
  const DriveLog run = drive(GetParam(), 1e9, 5.0);
  EXPECT_EQ(run.failed, 0);
  for (std::size_t i = 0; i < run.lane.size(); ++i) {
    ASSERT_EQ(run.modes[i], CarSideMode::kLaneKeeping);
    ASSERT_NEAR(run.lane[i], 0.0, 1e-3);
  }
}

// The plan switches to the left lane at t = 4 s. The logic (k = 8 steps of
// 0.4 s) sees it from t = 4 - 7 * 0.4 = 1.2 s, drives the rounded path and
// returns to lane keeping. Bounds: overshoot <= 0.05 lane; within 0.02 lane
// of the left lane's centre after 8 s.
TEST_P(TrackerCarSideTrackerBackends, ChangesLaneAheadOfTheCommand) {
  const DriveLog run = drive(GetParam(), 4.0, 12.0);
  EXPECT_EQ(run.failed, 0);
  // Lane keeping until the change enters the window, then changing lane.
  EXPECT_EQ(run.modes[10], CarSideMode::kLaneKeeping);   // t = 1.0 s
  EXPECT_EQ(run.modes[13], CarSideMode::kChangingLane);  // t = 1.3 s
  EXPECT_EQ(run.modes.back(), CarSideMode::kLaneKeeping);
  EXPECT_GT(run.lane[30], 0.3);  // well under way at t = 3 s, before u_{l,0} switches
  const double peak = *std::max_element(run.lane.begin(), run.lane.end());
  EXPECT_LE(peak - 1.0, 0.05);
  for (std::size_t i = 80; i < run.lane.size(); ++i) ASSERT_NEAR(run.lane[i], 1.0, 0.02);
}

// After 2 s of steady driving at 14 m/s, plans that start 4.8 m/s below the
// car's speed and brake at 5 m/s^2, harder than (18d) lets the car (3
// m/s^2): what the ViL loop's planner sent once, after which the car left the
// road. With the reference's speeds made reachable the car brakes at its
// limit and stays in its lane; without, the NMPC sheds the distance it cannot
// brake away by steering out of the lane.
// Braking at `decel` from `speed` (m/s, m/s^2), in the right lane.
LanePlan braking_plan(double s, double speed, double decel) {
  LanePlan plan;
  double v = speed;
  for (int k = 0; k <= 12; ++k) {
    plan.s_m.push_back(s);
    plan.speed_mps.push_back(v);
    plan.lane.push_back(0.0);
    if (k < 12) plan.lane_command.push_back(0.0);
    const double next = std::max(0.0, v - decel * 0.4);
    s += 0.5 * (v + next) * 0.4;
    v = next;
  }
  return plan;
}

struct StopLog {
  double max_abs_lane = 0.0;
  double speed_after_2s = 0.0;  // of braking
  double stopped_after_s = 0.0;
};

StopLog hard_stop(NmpcBackend backend, bool reachable) {
  CarSideTrackerOptions options = untimed(backend);
  options.reachable_reference_speeds = reachable;
  CarSideTracker car_side(options, kRoad);
  const KinematicModelParams model;
  VehicleState car{0.0, 0.0, 14.0, 0.0, 0.0};
  double steer = 0.0;
  StopLog log;
  for (int p = 0; p < 100; ++p) {
    const double t = p * kPeriod;
    const bool braking = p >= 20;
    car_side.set_plan(braking ? braking_plan(car.x, car.v - 4.8, 5.0) : braking_plan(car.x, 14.0, 0.0), t);
    const CarCommand cmd = car_side.update({car.x, car.y, car.theta, car.v, steer}, t);
    for (int k = 0; k < 10; ++k) {
      steer += cmd.steering_rate_radps * kPeriod / 10;
      car = rk4_step(model, car, {cmd.acceleration_mps2, steer}, kPeriod / 10);
      car.v = std::max(0.0, car.v);  // brakes do not reverse a car (as the emulator's plant)
    }
    log.max_abs_lane = std::max(log.max_abs_lane, std::abs(kRoad.to_road({car.x, car.y}).l_lanes));
    if (p == 39) log.speed_after_2s = car.v;
    if (braking && car.v < 0.05 && log.stopped_after_s == 0.0) log.stopped_after_s = t + kPeriod - 2.0;
  }
  return log;
}

TEST_P(TrackerCarSideTrackerBackends, BrakesInLaneWhenThePlanBrakesHarderThanTheCar) {
  const StopLog in_lane = hard_stop(GetParam(), true);
  // The car's centre stays in its lane (|l| < 0.5). The real-time iteration
  // drives straight (measured 0.0000 lane); Ipopt's exact-Hessian iterations
  // find local optima with a steering excursion (measured 0.24 lane).
  EXPECT_LT(in_lane.max_abs_lane, GetParam() == NmpcBackend::kIpopt ? 0.5 : 0.02);
  // It brakes at the 3 m/s^2 limit from 14 m/s through the SiL model's
  // powertrain lag (tau 0.5 s): 14 - 3 (2 - tau (1 - e^(-2 / tau))) = 9.47
  // m/s after 2 s (+-0.3), stopped within 5.5 s (14 / 3 + tau = 5.2 s).
  EXPECT_NEAR(in_lane.speed_after_2s, 9.47, 0.3);
  EXPECT_GT(in_lane.stopped_after_s, 0.0);
  EXPECT_LT(in_lane.stopped_after_s, 5.5);
  const StopLog unreachable = hard_stop(GetParam(), false);
  EXPECT_GT(unreachable.max_abs_lane, 1.0);  // the defect the option removes
  std::printf("in lane: max |l| %.4f, %.2f m/s after 2 s, stopped after %.1f s; unreachable: max |l| %.2f\n",
              in_lane.max_abs_lane, in_lane.speed_after_2s, in_lane.stopped_after_s, unreachable.max_abs_lane);
}

TEST(TrackerCarSideTracker, RequiresAPlanAndConsistentOptions) {
  CarSideTracker car_side({}, kRoad);
  EXPECT_THROW(car_side.update({}, 0.0), std::logic_error);
  CarSideTrackerOptions options;
  options.trajectory.sample_count = 5;
  EXPECT_THROW(CarSideTracker(options, kRoad), std::invalid_argument);
  options = {};
  options.nmpc.limits.acceleration_min_mps2 = 0.5;  // no braking at all
  options.nmpc.limits.acceleration_max_mps2 = 1.0;
  EXPECT_THROW(CarSideTracker(options, kRoad), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::tracker
