// The car side end to end: a synthetic planner sends plans at 10 Hz, the
// SiL model (20) with a steering-angle state plays the car.
#include "gnep/tracker/car_side_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gnep/tracker/kinematic_model.h"

namespace gnep::tracker {
namespace {

constexpr double kPeriod = 0.1;  // plans and control at 10 Hz
const StraightRoad kRoad({0.0, 0.0}, 0.0, 3.2);

// The plan a planner would send at time t from the car's position s: 17 m/s,
// lane command `from` until switch_time_s and `to` after it.
LanePlan SyntheticPlan(double s, double t, double switch_time_s, double from, double to) {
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

DriveLog Drive(NmpcBackend backend, double switch_time_s, double duration_s) {
  CarSideTrackerOptions options;
  options.nmpc.backend = backend;
  CarSideTracker car_side(options, kRoad);
  const KinematicModelParameters model;
  VehicleState car{0.0, 0.0, 17.0, 0.0, 0.0};
  double steer = 0.0;
  DriveLog run;
  for (int p = 0; p * kPeriod < duration_s; ++p) {
    const double t = p * kPeriod;
    car_side.SetPlan(SyntheticPlan(car.x, t, switch_time_s, 0.0, 1.0), t);
    const CarCommand cmd = car_side.Update({car.x, car.y, car.theta, car.v, steer}, t);
    if (!has_solution(cmd.status)) ++run.failed;
    for (int k = 0; k < 10; ++k) {
      steer += cmd.steering_rate_radps * kPeriod / 10;
      car = Rk4Step(model, car, {cmd.acceleration_mps2, steer}, kPeriod / 10);
    }
    run.lane.push_back(kRoad.ToRoad({car.x, car.y}).lane);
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
  const DriveLog run = Drive(GetParam(), 1e9, 5.0);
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
  const DriveLog run = Drive(GetParam(), 4.0, 12.0);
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

TEST(TrackerCarSideTracker, RequiresAPlanAndConsistentOptions) {
  CarSideTracker car_side({}, kRoad);
  EXPECT_THROW(car_side.Update({}, 0.0), std::logic_error);
  CarSideTrackerOptions options;
  options.trajectory.sample_count = 5;
  EXPECT_THROW(CarSideTracker(options, kRoad), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::tracker
