#pragma once
// MPC parameters a scenario file may set for the gnep and baseline planners
// (its `planner:` section), so that a study can vary them one scenario file
// at a time and every run records the exact values it used. Unset fields keep
// the planner's defaults (planner/include/gnep/planner/mpc_problem.h,
// chance_constraints.h), where their sources are stated.
#include <optional>

namespace gnep::cosim {

struct MpcOverrides {
  std::optional<int> horizon_steps;          // T
  std::optional<double> lane_weight;         // q_3 (and q_{3,T}) of (2a)
  std::optional<double> chance_alpha;        // alpha of (16)
  std::optional<double> chance_error_scale;  // multiplies the growth of (16)'s error models
  // Best-response rounds per planning step (`gne_iterations: K` or `auto`,
  // which is planner::kAutoBestResponseRounds); the command line's wins.
  std::optional<int> gne_rounds;
};

}  // namespace gnep::cosim
