// CommandMessage (road frame) -> tracker::LanePlan for the car emulator.
#include "gnep/vil/car_sim/command_to_plan.h"

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace gnep::vil::car_sim {
namespace {

// A road-frame command with points at the given offsets, s, l and speed.
CommandMessage command(const std::vector<double>& offsets, const std::vector<double>& s, const std::vector<double>& l,
                       const std::vector<double>& v, int lane_command = 0) {
  CommandMessage c;
  c.plan_time_s = 1000.0;
  c.frame = PlanFrame::kRoad;
  c.lane_command = lane_command;
  c.accel_command_mps2 = 0.5;
  for (std::size_t i = 0; i < offsets.size(); ++i) c.trajectory.push_back({offsets[i], {s[i], l[i]}, v[i]});
  return c;
}

TEST(CarSimCommandToPlan, LaneKeepingPlanOnTheGridComesThroughUnchanged) {
  const CommandMessage c =
      command({0.0, 0.4, 0.8, 1.2}, {100.0, 104.0, 108.2, 112.6}, {0.02, 0.01, 0.0, 0.0}, {10.0, 10.25, 10.75, 11.0});
  const ConvertedPlan p = command_to_plan(c);
  EXPECT_DOUBLE_EQ(p.plan_time_s, 1000.0);
  EXPECT_DOUBLE_EQ(p.plan.step_s, 0.4);
  EXPECT_EQ(p.plan.s_m, (std::vector<double>{100.0, 104.0, 108.2, 112.6}));
  EXPECT_EQ(p.plan.speed_mps, (std::vector<double>{10.0, 10.25, 10.75, 11.0}));
  EXPECT_EQ(p.plan.lane, (std::vector<double>{0.02, 0.01, 0.0, 0.0}));
  EXPECT_EQ(p.plan.lane_command, (std::vector<double>{0.0, 0.0, 0.0}));
  EXPECT_EQ(p.target_lane, 0);
  EXPECT_EQ(p.lane_change_step, -1);
}

// The planner commands lane 1 from step 2: its critically damped lateral
// model (omega_n 1.5 rad/s) moves l by 0.122 in the first 0.4 s after the
// switch, so l_3 is the first point past 0.1 and u_{l,2} the first command of
// the new lane.
TEST(CarSimCommandToPlan, LaneCommandsSwitchAtTheStepThePlannedChangeStarts) {
  CommandMessage c = command({0.0, 0.4, 0.8, 1.2, 1.6, 2.0, 2.4}, {0, 6, 12, 18, 24, 30, 36},
                             {0.0, 0.0, 0.0, 0.122, 0.337, 0.56, 0.73}, {15, 15, 15, 15, 15, 15, 15});
  c.lane_change_end = PlanPosition{60.0, 1.0};
  const ConvertedPlan p = command_to_plan(c);
  EXPECT_EQ(p.plan.lane_command, (std::vector<double>{0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(p.target_lane, 1);
  EXPECT_EQ(p.lane_change_step, 2);

  // Without P_end the lane the plan ends in is the target: the same commands.
  c.lane_change_end.reset();
  EXPECT_EQ(command_to_plan(c).plan.lane_command, (std::vector<double>{0, 0, 1, 1, 1, 1}));

  // A change to the right, from lane 1 to lane 0.
  CommandMessage right = command({0.0, 0.4, 0.8, 1.2}, {0, 6, 12, 18}, {1.0, 1.0, 0.878, 0.663}, {15, 15, 15, 15}, 1);
  right.lane_change_end = PlanPosition{40.0, 0.0};
  EXPECT_EQ(command_to_plan(right).plan.lane_command, (std::vector<double>{1, 0, 0}));
}

TEST(CarSimCommandToPlan, AChangeAlreadyCommandedOrBeyondTheHorizonKeepsOneCommand) {
  // u_{l,0} is already the target lane: every command is the target.
  CommandMessage under_way = command({0.0, 0.4, 0.8}, {0, 6, 12}, {0.3, 0.5, 0.7}, {15, 15, 15}, 1);
  under_way.lane_change_end = PlanPosition{40.0, 1.0};
  ConvertedPlan p = command_to_plan(under_way);
  EXPECT_EQ(p.plan.lane_command, (std::vector<double>{1, 1}));
  EXPECT_EQ(p.lane_change_step, -1);

  // P_end in lane 1 but the plan's l never moves within the horizon.
  CommandMessage later = command({0.0, 0.4, 0.8}, {0, 6, 12}, {0.0, 0.05, 0.0}, {15, 15, 15}, 0);
  later.lane_change_end = PlanPosition{40.0, 1.0};
  p = command_to_plan(later);
  EXPECT_EQ(p.plan.lane_command, (std::vector<double>{0, 0}));
  EXPECT_EQ(p.target_lane, 1);
  EXPECT_EQ(p.lane_change_step, -1);
}

TEST(CarSimCommandToPlan, OffGridPointsAreResampledAtTheStep) {
  // Point 0 at offset 0.1: the plan's k = 0 is at plan time + 0.1 s; the grid
  // 0.1, 0.5, 0.9 falls on point 0, between points 1 and 2 (f = 1/4), on point 3.
  const CommandMessage c =
      command({0.1, 0.3, 1.1, 0.9 + 0.4}, {0.0, 2.0, 10.0, 12.0}, {0.0, 0.0, 0.4, 0.4}, {10, 10, 14, 14});
  const ConvertedPlan p = command_to_plan(c);
  EXPECT_DOUBLE_EQ(p.plan_time_s, 1000.1);
  ASSERT_EQ(p.plan.s_m.size(), 4u);  // 0.1, 0.5, 0.9, 1.3
  EXPECT_NEAR(p.plan.s_m[1], 2.0 + 0.25 * 8.0, 1e-9);
  EXPECT_NEAR(p.plan.lane[1], 0.1, 1e-9);
  EXPECT_NEAR(p.plan.speed_mps[1], 11.0, 1e-9);
  EXPECT_NEAR(p.plan.s_m[2], 2.0 + 0.75 * 8.0, 1e-9);
  EXPECT_DOUBLE_EQ(p.plan.s_m[3], 12.0);
  EXPECT_EQ(p.plan.lane_command.size(), 3u);
}

TEST(CarSimCommandToPlan, OnePointIsHeldForOneStep) {
  const ConvertedPlan p = command_to_plan(command({0.0}, {50.0}, {0.0}, {12.0}));
  EXPECT_EQ(p.plan.s_m, (std::vector<double>{50.0, 50.0 + 12.0 * 0.4}));
  EXPECT_EQ(p.plan.speed_mps, (std::vector<double>{12.0, 12.0}));
  EXPECT_EQ(p.plan.lane_command, (std::vector<double>{0.0}));
}

TEST(CarSimCommandToPlan, UnusablePlansAreRejectedNamingTheField) {
  CommandMessage net = command({0.0, 0.4}, {500.0, 504.0}, {-4.8, -4.8}, {10, 10});
  net.frame = PlanFrame::kNet;
  try {
    command_to_plan(net);
    FAIL() << "a net-frame plan was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame"), std::string::npos) << e.what();
  }
  EXPECT_THROW(command_to_plan(command({}, {}, {}, {})), std::invalid_argument);
  EXPECT_THROW(command_to_plan(command({0.4, 0.4}, {0, 1}, {0, 0}, {1, 1})), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::vil::car_sim
