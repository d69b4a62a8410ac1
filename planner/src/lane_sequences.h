// Internal: the lane-command sequences admissible under (9) and the lane
// range. Each fixes the lateral trajectory l_0..l_T, hence the lateral part of
// the cost (2a) and every lateral-overlap indicator lambda of (11a).
#pragma once

#include <vector>

#include "gnep/planner/mpc_problem.h"

namespace gnep::planner::detail {

struct LaneSequence {
  std::vector<int> u_l;     // k = 0..T-1
  std::vector<double> l;    // lane position, k = 0..T
  std::vector<int> change;  // |u_k - u_{k-1}|, k = 0..T-1
  double lateral_cost = 0;  // lane terms of (2a)
};

// Depth-first over u_0..u_{T-1}, keeping only prefixes that satisfy (9).
// With the default lateral model and delta_l a change is possible only every
// ~7 steps, so T = 20 yields ~10^2 sequences instead of 2^20.
std::vector<LaneSequence> admissible_lane_sequences(const MpcProblem& problem);

}  // namespace gnep::planner::detail
