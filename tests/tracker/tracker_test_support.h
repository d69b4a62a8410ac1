#pragma once
// Helpers more than one tracker test uses.
#include "gnep/tracker/lane_plan.h"
#include "gnep/tracker/road_frame.h"

namespace gnep::tracker::testing {

// The tests' road: straight along +x from the origin, lanes 3.2 m wide
// (the paper scenario's lane width).
constexpr double kLaneWidth = 3.2;
inline const StraightRoad kRoad({0.0, 0.0}, 0.0, kLaneWidth);

// A plan in the right lane at a constant speed: the planner's 11 points
// (0.4 s apart, the MIQP's step dt_h) and its 10 lane commands, from s = 0.
inline LanePlan constant_speed_plan(double speed) {
  LanePlan plan;
  for (int k = 0; k <= 10; ++k) {
    plan.s_m.push_back(speed * 0.4 * k);
    plan.speed_mps.push_back(speed);
    plan.lane.push_back(0.0);
    if (k < 10) plan.lane_command.push_back(0.0);
  }
  return plan;
}

}  // namespace gnep::tracker::testing
