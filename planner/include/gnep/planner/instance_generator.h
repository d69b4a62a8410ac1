// Scenario-like MPC instances for tests and benchmarks: the paper's setting
// (CAVs about 15 m apart, an impeding vehicle ahead at 5 m/s, speeds 0..17
// m/s, speed preferences from (17, 14, 11, 8)), randomised.
#pragma once

#include <cstdint>
#include <random>

#include "gnep/planner/gnep_planner.h"
#include "gnep/planner/mpc_problem.h"

namespace gnep::planner {

struct RandomInstanceOptions {
  int num_neighbours = 4;  // the impeding vehicle plus other CAVs
  // Probability that a neighbour (other than the impeding vehicle) is
  // changing lanes over the horizon.
  double lane_change_probability = 0.3;
};

// One random instance with the given parameters (horizon included).
MpcProblem random_scenario_problem(std::mt19937_64& rng, const MpcParams& params,
                                   const RandomInstanceOptions& options = {});

// Smallest distance, over every lane sequence admissible under (9) and every
// (neighbour, step), of the lane position to a lateral-overlap boundary of
// (11a), and of (9) to its bound for sequences that just pass or fail it.
// Instances with a tiny margin are ambiguous at solver tolerances (the
// Big-M MIQP lets lambda take either value on the boundary): generators skip
// them.
double lateral_decision_margin(const MpcProblem& problem);

// Number of (lane sequence, ordering) leaves an exhaustive enumeration visits:
// sum over admissible sequences of 2^(steps of lateral overlap).
double enumeration_leaf_count(const MpcProblem& problem);

// The paper's scenario in closed loop with the ideal plant: four CAVs start
// 15 m apart on the right lane at 0 m/s (CAV 1 rearmost), an impeding
// vehicle drives at 5 m/s from 200 m (constant speed here, SUMO's IDM in the
// co-simulation). Planner at 10 Hz, plant steps of 0.1 s.
struct PaperScenarioOptions {
  double preferences_mps[4] = {17.0, 14.0, 11.0, 8.0};
  double duration_s = 40.0;
  double cav_spacing_m = 15.0;
  double iv_start_m = 200.0;
  double iv_speed_mps = 5.0;
  GnepOptions planner;  // on_solve is chained, not replaced
};

struct PaperScenarioRun {
  std::vector<PlanningStepResult> steps;
  double ego_final_s_m = 0.0;
  double min_gap_m = 0.0;  // smallest bumper-to-bumper gap between laterally overlapping vehicles
};

PaperScenarioRun run_paper_scenario(const PaperScenarioOptions& options);

// A copy of `problem` with a shorter horizon (neighbour trajectories cut,
// s_ref recomputed): small instances from real closed-loop states.
MpcProblem truncate_horizon(const MpcProblem& problem, int horizon_steps);

}  // namespace gnep::planner
