#include "gnep/tracker/trajectory_generator.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tracker_test_support.h"

namespace gnep::tracker {
namespace {

using testing::kLaneWidth;

void expect_pose(const PathPose& pose, double s, double lane, double heading, double tol) {
  EXPECT_NEAR(pose.position.s_m, s, tol);
  EXPECT_NEAR(pose.position.l_lanes, lane, tol);
  EXPECT_NEAR(pose.heading_rad, heading, tol);
}

TEST(TrackerTrajectoryGenerator, SameLaneIsAStraightLine) {
  const LaneChangePath path({10.0, 1.0}, {60.0, 1.0}, kLaneWidth, {});
  EXPECT_EQ(path.corner_radius_m(), 0.0);
  expect_pose(path.at(25.0), 35.0, 1.0, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(path.arc_length_at(35.0), 25.0);
}

// 54 m along, one lane (3.2 m) left, R = 150 m fits: solving
// d sin(g) + (2R - h) cos(g) = 2R gives g = 0.074626 rad and a straight part
// m = (h - 2R (1 - cos g)) / sin g = 31.721 m.
TEST(TrackerTrajectoryGenerator, LaneChangeHandCase) {
  const LaneChangePath path({100.0, 0.0}, {154.0, 1.0}, kLaneWidth, {});
  EXPECT_DOUBLE_EQ(path.corner_radius_m(), 150.0);
  const double g = path.at(path.length_m() / 2).heading_rad;
  EXPECT_NEAR(g, 0.074626, 1e-6);
  EXPECT_NEAR(path.straight_length_m(), 31.721, 1e-3);
  // The arcs end where the straight starts: 2 R sin g + m cos g = d.
  EXPECT_NEAR(2 * 150.0 * std::sin(g) + path.straight_length_m() * std::cos(g), 54.0, 1e-9);

  expect_pose(path.at(0.0), 100.0, 0.0, 0.0, 1e-12);
  expect_pose(path.at(path.length_m()), 154.0, 1.0, 0.0, 1e-9);
  expect_pose(path.at(path.length_m() + 10.0), 164.0, 1.0, 0.0, 1e-9);
  // Symmetric about its middle: half a lane at s = 127 m.
  expect_pose(path.at(path.length_m() / 2), 127.0, 0.5, g, 1e-9);
}

// Heading is continuous and the curvature never exceeds 1/R, everywhere.
TEST(TrackerTrajectoryGenerator, HeadingContinuousCurvatureBounded) {
  for (double end_s : {25.0, 54.0, 120.0}) {
    const LaneChangePath path({0.0, 1.0}, {end_s, 0.0}, kLaneWidth, {});
    const double r = path.corner_radius_m();
    const double h = 0.01;
    for (double arc = -5.0; arc < path.length_m() + 5.0; arc += h) {
      const PathPose a = path.at(arc);
      const PathPose b = path.at(arc + h);
      ASSERT_LE(std::abs(b.heading_rad - a.heading_rad), h / r + 1e-12) << arc;
      // The path's direction is its heading (position and heading agree):
      // a chord points along the mean of its end headings, exactly on an
      // arc or a line; where the curvature jumps (by at most 2/R) inside the
      // chord, to within h / (4 R).
      const double ds = b.position.s_m - a.position.s_m;
      const double dl = (b.position.l_lanes - a.position.l_lanes) * kLaneWidth;
      ASSERT_NEAR(std::hypot(ds, dl), h, 1e-9) << arc;
      ASSERT_NEAR(std::atan2(dl, ds), 0.5 * (a.heading_rad + b.heading_rad), h / (4 * r) + 1e-9) << arc;
    }
    expect_pose(path.at(path.length_m()), end_s, 0.0, 0.0, 1e-9);
  }
}

// 25 m is too short for R = 150 m: the radius shrinks to (d^2 + h^2) / 4h
// and the straight part vanishes.
TEST(TrackerTrajectoryGenerator, ShortLaneChangeShrinksTheRadius) {
  const LaneChangePath path({0.0, 0.0}, {25.0, 1.0}, kLaneWidth, {});
  EXPECT_NEAR(path.corner_radius_m(), (25.0 * 25.0 + 3.2 * 3.2) / (4 * 3.2), 1e-9);
  EXPECT_NEAR(path.straight_length_m(), 0.0, 1e-6);
  expect_pose(path.at(path.length_m()), 25.0, 1.0, 0.0, 1e-9);
}

TEST(TrackerTrajectoryGenerator, EndPointTooNearIsPushedOut) {
  const LaneChangePath path({50.0, 0.0}, {52.0, 1.0}, kLaneWidth, {});
  EXPECT_DOUBLE_EQ(path.end().s_m, 70.0);  // 50 + min_transition_length_m
  EXPECT_DOUBLE_EQ(path.end().l_lanes, 1.0);
}

TEST(TrackerTrajectoryGenerator, ArcLengthAtInvertsAt) {
  const LaneChangePath path({5.0, 0.2}, {70.0, 1.0}, kLaneWidth, {});
  for (double arc = -3.0; arc < path.length_m() + 20.0; arc += 0.37) {
    ASSERT_NEAR(path.arc_length_at(path.at(arc).position.s_m), arc, 1e-9) << arc;
  }
}

using testing::constant_speed_plan;

TEST(TrackerTrajectoryGenerator, SamplesAtTheNmpcStep) {
  const StraightRoad road({0.0, 0.0}, 0.0, kLaneWidth);
  const LaneChangePath path({0.0, 0.0}, {1000.0, 0.0}, kLaneWidth, {});
  const std::vector<ReferencePose> ref = sample_reference({}, road, path, 3.0, constant_speed_plan(17.0), 0.0);
  ASSERT_EQ(ref.size(), 12u);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    EXPECT_NEAR(ref[i].x, 3.0 + 17.0 * 0.5 * i, 1e-9);
    EXPECT_NEAR(ref[i].y, 0.0, 1e-12);
    EXPECT_NEAR(ref[i].heading_rad, 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(ref[i].speed_mps, 17.0);
  }
}

// Reachable speeds: from the car's speed, at most the acceleration limits
// per step, never negative; positions integrate the limited speeds.
TEST(TrackerTrajectoryGenerator, ReachableSpeedsStartAtTheCarAndRespectTheLimits) {
  const StraightRoad road({0.0, 0.0}, 0.0, kLaneWidth);
  const LaneChangePath path({0.0, 0.0}, {1000.0, 0.0}, kLaneWidth, {});
  const LanePlan plan = constant_speed_plan(10.0);
  // The car at 14 m/s, the plan at 10: down at 3 m/s^2 (1.5 m/s per 0.5 s)
  // until the plan's speed is reached.
  const std::vector<ReferencePose> down =
      sample_reference({}, road, path, 0.0, plan, 0.0, ReachableSpeed{14.0, -3.0, 2.0});
  EXPECT_DOUBLE_EQ(down[0].speed_mps, 14.0);
  EXPECT_DOUBLE_EQ(down[1].speed_mps, 12.5);
  EXPECT_DOUBLE_EQ(down[2].speed_mps, 11.0);
  EXPECT_DOUBLE_EQ(down[3].speed_mps, 10.0);
  EXPECT_DOUBLE_EQ(down[11].speed_mps, 10.0);
  EXPECT_NEAR(down[2].x, 0.5 * (14.0 + 12.5) * 0.5 + 0.5 * (12.5 + 11.0) * 0.5, 1e-9);
  // The car at 6 m/s: up at 2 m/s^2 (1 m/s per step).
  const std::vector<ReferencePose> up =
      sample_reference({}, road, path, 0.0, plan, 0.0, ReachableSpeed{6.0, -3.0, 2.0});
  EXPECT_DOUBLE_EQ(up[1].speed_mps, 7.0);
  EXPECT_DOUBLE_EQ(up[4].speed_mps, 10.0);
  // Never below 0, even from a negative measured speed.
  const std::vector<ReferencePose> stop =
      sample_reference({}, road, path, 0.0, constant_speed_plan(0.0), 0.0, ReachableSpeed{-0.2, -3.0, 2.0});
  for (const ReferencePose& pose : stop) EXPECT_GE(pose.speed_mps, 0.0);
  EXPECT_THROW(sample_reference({}, road, path, 0.0, plan, 0.0, ReachableSpeed{6.0, 1.0, 2.0}), std::invalid_argument);
}

TEST(TrackerTrajectoryGenerator, SpeedFollowsThePlanAndPositionIntegratesIt) {
  LanePlan plan = constant_speed_plan(10.0);
  for (std::size_t k = 0; k < plan.speed_mps.size(); ++k) plan.speed_mps[k] = 10.0 + 0.4 * k;
  const StraightRoad road({0.0, 0.0}, 0.0, kLaneWidth);
  const LaneChangePath path({0.0, 0.0}, {1000.0, 0.0}, kLaneWidth, {});
  // The plan is 0.2 s old: speeds 10.2, 10.7, 11.2, ... (1 m/s^2).
  const std::vector<ReferencePose> ref = sample_reference({}, road, path, 0.0, plan, 0.2);
  EXPECT_NEAR(ref[0].speed_mps, 10.2, 1e-12);
  EXPECT_NEAR(ref[1].speed_mps, 10.7, 1e-12);
  EXPECT_NEAR(ref[2].x, 0.5 * (10.2 + 10.7) * 0.5 + 0.5 * (10.7 + 11.2) * 0.5, 1e-9);
}

TEST(TrackerTrajectoryGenerator, RotatedRoadAndLaneChangeInCartesian) {
  const double heading = 1.0;
  const StraightRoad road({10.0, 20.0}, heading, kLaneWidth);
  const LaneChangePath path({0.0, 0.0}, {54.0, 1.0}, kLaneWidth, {});
  const std::vector<ReferencePose> ref = sample_reference({}, road, path, 0.0, constant_speed_plan(10.0), 0.0);
  EXPECT_NEAR(ref[0].x, 10.0, 1e-12);
  EXPECT_NEAR(ref[0].y, 20.0, 1e-12);
  EXPECT_NEAR(ref[0].heading_rad, heading, 1e-12);
  // After the lane change (arc > 54.2 m, i.e. sample 11 at 55 m of arc): on
  // the left lane's centre line, heading along the road.
  const core::RoadPose last = road.to_road({ref[11].x, ref[11].y});
  EXPECT_NEAR(last.l_lanes, 1.0, 1e-9);
  EXPECT_NEAR(ref[11].heading_rad, heading, 1e-12);
  // In the middle, turned left of the road.
  EXPECT_GT(ref[5].heading_rad, heading);
}

TEST(TrackerTrajectoryGenerator, RejectsBadOptions) {
  TrajectoryGeneratorOptions options;
  options.corner_radius_m = 0.0;
  EXPECT_THROW(LaneChangePath({0, 0}, {50, 1}, kLaneWidth, options), std::invalid_argument);
  EXPECT_THROW(LaneChangePath({0, 0}, {50, 1}, 0.0, {}), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::tracker
