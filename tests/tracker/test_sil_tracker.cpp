#include "gnep/tracker/sil_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace gnep::tracker {
namespace {

constexpr double kStep = 0.1;  // SUMO's default step length

// Right lane centre on y = 0, road along +x: l = y / 3.2.
const StraightRoad kRoad({0.0, 0.0}, 0.0, 3.2);

SilTrackerOptions NoiseFree() {
  SilTrackerOptions options;
  options.noise_covariance.setZero();
  return options;
}

struct LaneRun {
  std::vector<double> lane;  // l after each step
  double max_abs_steer = 0.0;
};

LaneRun Drive(SilTracker& tracker, double lane_command, double duration_s) {
  LaneRun run;
  const int steps = static_cast<int>(std::lround(duration_s / kStep));
  for (int i = 0; i < steps; ++i) {
    tracker.Step({0.0, lane_command}, RoadGeometry::OnStraightRoad(kRoad, tracker.state()), kStep);
    run.lane.push_back(kRoad.ToRoad({tracker.x(), tracker.y()}).lane);
    run.max_abs_steer = std::max(run.max_abs_steer, std::abs(tracker.steering_angle()));
  }
  return run;
}

// Lane change right -> left under a step lane command, noise-free.
// Bounds: overshoot <= 0.05 lane; within 0.05 lane of the target after 8 s and
// for the rest of a 20 s run; steering inside the limits.
class TrackerSilLaneChange : public ::testing::TestWithParam<double> {};

TEST_P(TrackerSilLaneChange, CompletesWithBoundedOvershoot) {
  const double speed = GetParam();
  SilTracker tracker(NoiseFree(), {0.0, 0.0, speed, 0.0, 0.0}, 1);
  const LaneRun run = Drive(tracker, 1.0, 20.0);
  const double peak = *std::max_element(run.lane.begin(), run.lane.end());
  EXPECT_LE(peak - 1.0, 0.05) << "overshoot at " << speed << " m/s";
  for (std::size_t i = 80; i < run.lane.size(); ++i) {
    ASSERT_NEAR(run.lane[i], 1.0, 0.05) << "t = " << (i + 1) * kStep << " s";
  }
  EXPECT_NEAR(run.lane.back(), 1.0, 0.005);
  EXPECT_LE(run.max_abs_steer, SteeringLimits{}.max_rad);
  EXPECT_NEAR(tracker.speed(), speed, 1e-9);  // u_a = 0, a = 0: speed unchanged
}

INSTANTIATE_TEST_SUITE_P(Speeds, TrackerSilLaneChange, ::testing::Values(5.0, 11.0, 17.0));

// Lane keeping at 17 m/s under the default noise for 60 s.
// Bounds: |l| <= 0.1 lane (0.32 m) at every step, RMS <= 0.04 lane.
TEST(TrackerSilTracker, KeepsLaneAt17UnderNoise) {
  SilTracker tracker(SilTrackerOptions{}, {0.0, 0.0, 17.0, 0.0, 0.0}, 2024);
  const LaneRun run = Drive(tracker, 0.0, 60.0);
  double sum_sq = 0.0;
  for (double l : run.lane) {
    ASSERT_LE(std::abs(l), 0.1);
    sum_sq += l * l;
  }
  EXPECT_LE(std::sqrt(sum_sq / run.lane.size()), 0.04);
  EXPECT_GT(tracker.x(), 60.0 * 17.0 - 50.0);
}

TEST(TrackerSilTracker, LaneChangeUnderNoiseSettles) {
  SilTracker tracker(SilTrackerOptions{}, {0.0, 0.0, 17.0, 0.0, 0.0}, 5);
  const LaneRun run = Drive(tracker, 1.0, 20.0);
  const double peak = *std::max_element(run.lane.begin(), run.lane.end());
  EXPECT_LE(peak - 1.0, 0.1);
  for (std::size_t i = 100; i < run.lane.size(); ++i) ASSERT_NEAR(run.lane[i], 1.0, 0.1);
}

TEST(TrackerSilTracker, SameSeedSameRunOtherSeedOtherRun) {
  auto run = [](std::uint64_t seed) {
    SilTracker tracker(SilTrackerOptions{}, {0.0, 0.0, 10.0, 0.0, 0.0}, seed);
    std::vector<double> trace;
    for (int i = 0; i < 200; ++i) {
      tracker.Step({0.5, i < 50 ? 0.0 : 1.0}, RoadGeometry::OnStraightRoad(kRoad, tracker.state()),
                   kStep);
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
  SilTrackerOptions options = NoiseFree();
  SilTracker tracker(options, {}, 0);
  for (int i = 0; i < 30; ++i) tracker.Step({1.0, 0.0}, {0.0, 0.0}, kStep);
  const double tau = options.model.tau_s;
  EXPECT_NEAR(tracker.acceleration(), 1.0 - std::exp(-3.0 / tau), 1e-8);
  EXPECT_NEAR(tracker.speed(), 3.0 - tau * (1.0 - std::exp(-3.0 / tau)), 1e-8);
  EXPECT_EQ(tracker.y(), 0.0);
}

TEST(TrackerSilTracker, NoiseNeverMakesSpeedNegative) {
  SilTracker tracker(SilTrackerOptions{}, {}, 3);
  for (int i = 0; i < 100; ++i) {
    tracker.Step({0.0, 0.0}, RoadGeometry::OnStraightRoad(kRoad, tracker.state()), kStep);
    ASSERT_GE(tracker.speed(), 0.0);
  }
}

TEST(TrackerSilTracker, LateralOffsetConversion) {
  const RoadGeometry g = RoadGeometry::FromLateralOffset(0.1, 1.6, 3.2);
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
  EXPECT_THROW(ok.Step({}, {}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::tracker
