#include "gnep/tracker/lane_change_logic.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace gnep::tracker {
namespace {

// A 12-step plan at 17 m/s; lane commands as given, lane positions lagging.
LanePlan plan_with_commands(const std::vector<double>& lane_command) {
  LanePlan plan;
  for (std::size_t k = 0; k <= lane_command.size(); ++k) {
    plan.s_m.push_back(100.0 + 17.0 * 0.4 * k);
    plan.speed_mps.push_back(17.0);
    plan.lane.push_back(k == 0 ? 0.0 : 0.5 * lane_command[k - 1]);
  }
  plan.lane_command = lane_command;
  return plan;
}

TEST(TrackerLaneChangeLogic, ConstantCommandsKeepTheLane) {
  const LaneChangeDecision d = decide_lane_change({}, plan_with_commands({1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1}));
  EXPECT_FALSE(d.lane_change_required);
  EXPECT_EQ(d.lane_command_std, 0.0);
  EXPECT_DOUBLE_EQ(d.end_point.s_m, 100.0 + 17.0 * 0.4 * 8);
  EXPECT_EQ(d.end_point.l_lanes, 1.0);
}

TEST(TrackerLaneChangeLogic, ChangeInsideTheWindowIsRequired) {
  // k = 8; commands 0,0,0,1,1,1,1,1 -> p = 5/8, std = sqrt(p (1 - p)).
  const LaneChangeDecision d = decide_lane_change({}, plan_with_commands({0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1}));
  EXPECT_TRUE(d.lane_change_required);
  EXPECT_NEAR(d.lane_command_std, std::sqrt(5.0 / 8.0 * 3.0 / 8.0), 1e-15);
  EXPECT_DOUBLE_EQ(d.end_point.s_m, 100.0 + 17.0 * 0.4 * 8);
  EXPECT_EQ(d.end_point.l_lanes, 1.0);  // the command, not the lagging l_k
}

TEST(TrackerLaneChangeLogic, ChangeBeyondTheWindowIsNotYetRequired) {
  const LaneChangeDecision d = decide_lane_change({}, plan_with_commands({0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1}));
  EXPECT_FALSE(d.lane_change_required);
  EXPECT_EQ(d.end_point.l_lanes, 0.0);
}

TEST(TrackerLaneChangeLogic, ThresholdIsStrict) {
  // k = 4, commands 0,0,0,1: std = sqrt(3) / 4 = 0.4330.
  LaneChangeLogicOptions options;
  options.k = 4;
  const LanePlan plan = plan_with_commands({0, 0, 0, 1, 1, 1});
  options.epsilon_l = 0.44;
  EXPECT_FALSE(decide_lane_change(options, plan).lane_change_required);
  options.epsilon_l = 0.43;
  EXPECT_TRUE(decide_lane_change(options, plan).lane_change_required);
}

TEST(TrackerLaneChangeLogic, PaperEndPointUsesPlannedLanePosition) {
  LaneChangeLogicOptions options;
  options.end_lane = EndLane::kPlannedLanePosition;
  const LanePlan plan = plan_with_commands({0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1});
  const LaneChangeDecision d = decide_lane_change(options, plan);
  EXPECT_TRUE(d.lane_change_required);
  EXPECT_EQ(d.end_point.l_lanes, plan.lane[8]);
}

TEST(TrackerLaneChangeLogic, ShortPlanIsExaminedAsFarAsItGoes) {
  const LaneChangeDecision d = decide_lane_change({}, plan_with_commands({0, 1, 1}));
  EXPECT_TRUE(d.lane_change_required);
  EXPECT_DOUBLE_EQ(d.end_point.s_m, 100.0 + 17.0 * 0.4 * 3);
  EXPECT_EQ(d.end_point.l_lanes, 1.0);
}

TEST(TrackerLaneChangeLogic, RejectsBadOptions) {
  LaneChangeLogicOptions options;
  options.k = 0;
  EXPECT_THROW(decide_lane_change(options, plan_with_commands({0, 0})), std::invalid_argument);
  options = {};
  options.epsilon_l = -1.0;
  EXPECT_THROW(decide_lane_change(options, plan_with_commands({0, 0})), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::tracker
