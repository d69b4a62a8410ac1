// The car-side lane-change logic of the paper's Fig. 8 (section III-D-2).
//
// The planner runs at 10 Hz, too slowly to steer a real car from its lane
// commands directly. The car looks at the first k lane commands of each plan:
// if their standard deviation exceeds epsilon_l, a lane change is imminent and
// the car drives a generated trajectory from its current pose to the plan's
// point P_end(s_k, l_k); otherwise it keeps the commanded lane.
#pragma once

#include "gnep/tracker/lane_plan.h"
#include "gnep/tracker/road_frame.h"

namespace gnep::tracker {

// Which lateral position the end point P_end takes.
enum class EndLane {
  // The lane command u_{l,k-1}: a lane centre, so the generated trajectory
  // ends on a lane centre and stays there. Our default: the planner's l_k
  // lags its command (model (7)), and a trajectory that ends part-way across
  // would hold the car between lanes.
  kLaneCommand,
  // The planned lane position l_k, literally as in the paper.
  kPlannedLanePosition,
};

struct LaneChangeLogicOptions {
  // k: how many of the plan's first lane commands are examined, and the plan
  // step whose position is P_end. The paper names k but gives no value; 8
  // planner steps (3.2 s at dt_h = 0.4 s) is our choice: about 54 m at
  // 17 m/s, room for the generator's default 150 m corners with a straight
  // part between them (peak lateral acceleration v^2/R = 1.9 m/s^2).
  int k = 8;
  // epsilon_l (lane units): the standard deviation above which a lane change
  // is required. The paper gives no value. With k = 8, a single differing
  // command gives sqrt(1/8 * 7/8) = 0.33 lane; 0.1 (our choice) triggers on
  // any lane change within the window and ignores sub-lane wobble.
  double epsilon_l = 0.1;
  EndLane end_lane = EndLane::kLaneCommand;
};

struct LaneChangeDecision {
  bool lane_change_required = false;
  // Standard deviation (population, 1/k) of the first k lane commands.
  double lane_command_std = 0.0;
  // Where the reference trajectory should arrive. If a lane change is
  // required: P_end = (s_k, lateral per options.end_lane). If not: the plan's
  // s_k on the lane of the current command u_{l,0} (lane keeping).
  core::RoadPose end_point;
};

// Throws std::invalid_argument naming the field if the options or the plan
// are unusable (k < 1, epsilon_l < 0, plan invalid).
LaneChangeDecision decide_lane_change(const LaneChangeLogicOptions& options, const LanePlan& plan);

}  // namespace gnep::tracker
