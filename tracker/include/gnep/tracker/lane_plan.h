// What the car side needs from the high-level planner's solution: the ego's
// planned states and lane commands over the horizon, in the road frame.
// cosim / vil_bridge fill it from the planner's intention.
#pragma once

#include <vector>

namespace gnep::tracker {

struct LanePlan {
  // Planner step dt_h (s). The paper's MIQP uses 0.4 s.
  double step_s = 0.4;
  // Planned states at k = 0..T (T + 1 entries each).
  std::vector<double> s_m;        // s_k, position along the road
  std::vector<double> speed_mps;  // v_k
  std::vector<double> lane;       // l_k, lane position (lane units)
  // Planned lane commands u_{l,k} at k = 0..T-1 (T entries, or T + 1).
  std::vector<double> lane_command;
};

// Throws std::invalid_argument naming the field if the plan is unusable
// (empty, lengths that disagree, non-positive step).
void validate(const LanePlan& plan);

// Planned speed at time t_s after the plan's k = 0 (linear interpolation,
// held constant after the horizon).
double planned_speed_at(const LanePlan& plan, double t_s);

}  // namespace gnep::tracker
