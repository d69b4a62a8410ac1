#include "gnep/tracker/lane_plan.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace gnep::tracker {
namespace {

LanePlan three_steps() {
  LanePlan plan;
  plan.step_s = 0.4;
  plan.s_m = {0.0, 4.0, 8.4, 13.2};
  plan.speed_mps = {10.0, 11.0, 12.0, 12.0};
  plan.lane = {0.0, 0.0, 0.0, 0.0};
  plan.lane_command = {0.0, 0.0, 0.0};
  return plan;
}

TEST(TrackerLanePlan, SpeedIsInterpolatedAndHeld) {
  const LanePlan plan = three_steps();
  EXPECT_DOUBLE_EQ(planned_speed_at(plan, 0.0), 10.0);
  EXPECT_DOUBLE_EQ(planned_speed_at(plan, 0.2), 10.5);
  EXPECT_DOUBLE_EQ(planned_speed_at(plan, 0.7), 11.75);
  EXPECT_DOUBLE_EQ(planned_speed_at(plan, 5.0), 12.0);
  EXPECT_DOUBLE_EQ(planned_speed_at(plan, -1.0), 10.0);
}

TEST(TrackerLanePlan, ValidateNamesTheField) {
  EXPECT_NO_THROW(validate(three_steps()));
  LanePlan plan = three_steps();
  plan.speed_mps.pop_back();
  try {
    validate(plan);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("speed_mps"), std::string::npos);
  }
  plan = three_steps();
  plan.lane_command = {0.0};
  EXPECT_THROW(validate(plan), std::invalid_argument);
  plan = three_steps();
  plan.step_s = 0.0;
  EXPECT_THROW(validate(plan), std::invalid_argument);
  EXPECT_THROW(validate(LanePlan{}), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::tracker
