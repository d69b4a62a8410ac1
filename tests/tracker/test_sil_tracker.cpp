#include "gnep/tracker/sil_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "tracker_test_support.h"

namespace gnep::tracker {
namespace {

constexpr double kStep = 0.1;  // SUMO's default step length

// Right lane centre on y = 0, road along +x: l = y / 3.2.
using testing::kRoad;

SilTrackerOptions noise_free() {
  SilTrackerOptions options;
  options.noise_covariance.setZero();
  return options;
}

struct LaneRun {
  std::vector<double> lane;  // l after each step
  double max_abs_steer = 0.0;
};

LaneRun drive(SilTracker& tracker, double lane_command, double duration_s) {
  LaneRun run;
  const int steps = static_cast<int>(std::lround(duration_s / kStep));
  for (int i = 0; i < steps; ++i) {
    tracker.step({0.0, lane_command}, RoadGeometry::on_straight_road(kRoad, tracker.state()), kStep);
    run.lane.push_back(kRoad.to_road({tracker.x(), tracker.y()}).l_lanes);
    run.max_abs_steer = std::max(run.max_abs_steer, std::abs(tracker.steering_angle()));
  }
  return run;
}

// Lane change right -> left under a step lane command, noise-free, at the
// speeds the gains were tuned for (steering_law.h): within 5 % of a lane
// (0.05) from t = 5 s on and for the rest of a 20 s run, no overshoot beyond
// 1 % of a lane, steering inside the limits.
class TrackerSilLaneChange : public ::testing::TestWithParam<double> {};

// Last time (s) the lane is more than 0.05 from the target, plus one step:
// the lane change is settled from then on.
double settling_time(const LaneRun& run, double target) {
  double settled_s = 0.0;
  for (std::size_t i = 0; i < run.lane.size(); ++i) {
    if (std::abs(run.lane[i] - target) > 0.05) settled_s = (i + 2) * kStep;
  }
  return settled_s;
}

TEST_P(TrackerSilLaneChange, SettlesInFiveSecondsWithoutOvershoot) {
  const double speed = GetParam();
  SilTracker tracker(noise_free(), {0.0, 0.0, speed, 0.0, 0.0}, 1);
  const LaneRun run = drive(tracker, 1.0, 20.0);
  const double peak = *std::max_element(run.lane.begin(), run.lane.end());
  EXPECT_LE(peak - 1.0, 0.01) << "overshoot at " << speed << " m/s";
  EXPECT_LE(settling_time(run, 1.0), 5.0 + 1e-9) << speed << " m/s";
  EXPECT_NEAR(run.lane.back(), 1.0, 0.005);
  EXPECT_LE(run.max_abs_steer, SteeringLimits{}.max_rad);
  EXPECT_NEAR(tracker.speed(), speed, 1e-9);  // u_a = 0, a = 0: speed unchanged
}

INSTANTIATE_TEST_SUITE_P(Speeds, TrackerSilLaneChange, ::testing::Values(5.0, 8.0, 11.0, 14.0, 17.0));

// k2 is the smallest lane gain that settles in 5 s at every speed (the
// tuning criterion of steering_law.h): 2 % less and some speed takes longer.
TEST(TrackerSilTracker, LaneGainIsTheSmallestThatSettlesInFiveSeconds) {
  SilTrackerOptions options = noise_free();
  options.steering.gains.k2 *= 0.98;
  double slowest_s = 0.0;
  for (double speed : {5.0, 8.0, 11.0, 14.0, 17.0}) {
    SilTracker tracker(options, {0.0, 0.0, speed, 0.0, 0.0}, 1);
    slowest_s = std::max(slowest_s, settling_time(drive(tracker, 1.0, 20.0), 1.0));
  }
  EXPECT_GT(slowest_s, 5.0 + 1e-9);
}

// Lane keeping at 17 m/s under the default noise for 60 s.
// Bounds: |l| <= 0.05 lane (0.16 m) at every step, RMS <= 0.015 lane
// (measured: max 0.026, RMS 0.0075 on this seed; up to 0.033 and 0.0105 on
// seeds 1-3).
TEST(TrackerSilTracker, KeepsLaneAt17UnderNoise) {
  SilTracker tracker(SilTrackerOptions{}, {0.0, 0.0, 17.0, 0.0, 0.0}, 2024);
  const LaneRun run = drive(tracker, 0.0, 60.0);
  double sum_sq = 0.0;
  for (double l : run.lane) {
    ASSERT_LE(std::abs(l), 0.05);
    sum_sq += l * l;
  }
  EXPECT_LE(std::sqrt(sum_sq / run.lane.size()), 0.015);
  EXPECT_GT(tracker.x(), 60.0 * 17.0 - 50.0);
}

// Under noise the lane change still settles: overshoot <= 0.05 lane and within
// 0.06 lane of the target from t = 5 s on (measured on seeds 5-7: overshoot
// 0.014-0.019, deviation after 5 s 0.037-0.039).
TEST(TrackerSilTracker, LaneChangeUnderNoiseSettles) {
  SilTracker tracker(SilTrackerOptions{}, {0.0, 0.0, 17.0, 0.0, 0.0}, 5);
  const LaneRun run = drive(tracker, 1.0, 20.0);
  const double peak = *std::max_element(run.lane.begin(), run.lane.end());
  EXPECT_LE(peak - 1.0, 0.05);
  for (std::size_t i = 49; i < run.lane.size(); ++i) {
    ASSERT_NEAR(run.lane[i], 1.0, 0.06) << "t = " << (i + 1) * kStep;
  }
}

TEST(TrackerSilTracker, SameSeedSameRunOtherSeedOtherRun) {
  auto run = [](std::uint64_t seed) {
    SilTracker tracker(SilTrackerOptions{}, {0.0, 0.0, 10.0, 0.0, 0.0}, seed);
    std::vector<double> trace;
    for (int i = 0; i < 200; ++i) {
      tracker.step({0.5, i < 50 ? 0.0 : 1.0}, RoadGeometry::on_straight_road(kRoad, tracker.state()), kStep);
      const VehicleState& s = tracker.state();
      trace.insert(trace.end(), {s.x, s.y, s.v, s.a, s.theta});
    }
    return trace;
  };
  const std::vector<double> first = run(99);
  EXPECT_EQ(first, run(99));  // bit-identical
  const std::vector<double> other = run(100);
  ASSERT_EQ(first.size(), other.size());
  EXPECT_NE(first, other);
}

TEST(TrackerSilTracker, NoiseFreeAccelerationFollowsLag) {
  SilTrackerOptions options = noise_free();
  SilTracker tracker(options, {}, 0);
  for (int i = 0; i < 30; ++i) tracker.step({1.0, 0.0}, {0.0, 0.0}, kStep);
  const double tau = options.model.tau_s;
  EXPECT_NEAR(tracker.acceleration(), 1.0 - std::exp(-3.0 / tau), 1e-8);
  EXPECT_NEAR(tracker.speed(), 3.0 - tau * (1.0 - std::exp(-3.0 / tau)), 1e-8);
  EXPECT_EQ(tracker.y(), 0.0);
}

TEST(TrackerSilTracker, NoiseNeverMakesSpeedNegative) {
  SilTracker tracker(SilTrackerOptions{}, {}, 3);
  for (int i = 0; i < 100; ++i) {
    tracker.step({0.0, 0.0}, RoadGeometry::on_straight_road(kRoad, tracker.state()), kStep);
    ASSERT_GE(tracker.speed(), 0.0);
  }
}

TEST(TrackerSilTracker, LateralOffsetConversion) {
  const RoadGeometry g = RoadGeometry::from_lateral_offset(0.1, 1.6, 3.2);
  EXPECT_DOUBLE_EQ(g.road_heading_rad, 0.1);
  EXPECT_DOUBLE_EQ(g.lane_position, 0.5);
}

TEST(TrackerSilTracker, RejectsBadOptions) {
  SilTrackerOptions options;
  options.substeps = 0;
  EXPECT_THROW(SilTracker(options, {}, 0), std::invalid_argument);
  options = {};
  options.model.tau_s = 0.0;
  EXPECT_THROW(SilTracker(options, {}, 0), std::invalid_argument);
  SilTracker ok(SilTrackerOptions{}, {}, 0);
  EXPECT_THROW(ok.step({}, {}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::tracker
