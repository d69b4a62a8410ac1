// GNEP-MPC (Algorithm 1) behind a SUMO-free API that the co-simulation calls
// once per planning step (10 Hz).
//
// Each step the CAVs plan in turn (input order). CAV v considers the
// vehicles select_neighbours() picks (neighbour_selection.h: up to two ahead
// and two behind per lane, its own and the adjacent ones, within 250 m).
//
// gnep (share_intentions = true): v takes the other CAVs' latest intentions
// from the intent board, shifted to the current time; every vehicle that
// shares nothing, or whose intention is missing or has run out, is predicted
// by the pluggable Predictor (default: the baseline model (13)-(15)). No
// chance constraints, as in the paper: its (16) belongs to the baseline.
//
// baseline (share_intentions = false): every neighbour, CAVs included, is
// predicted, and the chance constraints (16) tighten the gap to the
// immediate preceding and trailing vehicles in v's lane
// (chance_constraints.h).
//
// The Predictor sees v's context: its observation and its last predicted
// trajectory (its plan of the previous planning step shifted to now; a
// constant-speed guess before its first plan), taken once per planning step,
// so the Nash-gap re-solves and best-response rounds see the same predictions.
//
// v solves its MIQP and posts its plan. Afterwards the Nikaido-Isoda gap
// (3)-(4) is measured: for each CAV, the improvement a best response against
// the others' final intentions would bring over its posted plan, evaluated
// against the same constraints.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "gnep/planner/chance_constraints.h"
#include "gnep/planner/intent_board.h"
#include "gnep/planner/neighbour_selection.h"
#include "gnep/planner/predictor.h"
#include "gnep/planner/solver.h"
#include "gnep/planner/vehicle_observation.h"

namespace gnep::planner {

struct GnepOptions {
  MpcParams mpc;
  SolverKind solver = SolverKind::BranchAndBound;
  SolverSettings solver_settings;
  V2vChannelOptions channel;
  // Which vehicles enter a CAV's MIQP (the paper's sensor model; both
  // planners use it).
  NeighbourSelectionOptions neighbours;
  // true: gnep (intentions shared). false: baseline, CAVs share nothing and
  // predict everyone, with the chance constraints (16).
  bool share_intentions = true;
  // (16), applied only when share_intentions == false. alpha = 0.5 turns the
  // tightening off.
  ChanceConstraintParams chance_constraints;
  // Measure the Nikaido-Isoda gap after each step (one extra solve per CAV).
  bool compute_nash_gap = true;
  // Iterated best response: repeat the round of solves up to this many times
  // within one planning step while the gap exceeds nash_gap_tolerance.
  int best_response_iterations = 1;
  double nash_gap_tolerance = 1e-6;
  // Applied when a solve returns no solution and no previous plan exists.
  double fallback_accel_mps2 = -2.0;
  // Non-empty: every MIQP solved is written there (miqp_io.h format).
  std::string dump_directory;
  // Called after every planning solve (not the Nash-gap re-solves), e.g. to
  // record instances or solve statistics.
  std::function<void(const MpcProblem&, const MpcSolution&)> on_solve;
};

struct CavPlan {
  std::string id;
  double u_a_mps2 = 0.0;  // command to apply until the next planning step
  int u_l = 0;            // lane command
  Intention intention;    // the planned states (and controls) over the horizon
  SolveInfo solve;        // what the solver reported
  bool fallback = false;  // the solver found nothing; commands are a fallback
};

struct NashGapReport {
  bool computed = false;
  double max = 0.0;
  double mean = 0.0;
  std::vector<double> per_cav;  // same order as the plans
  int rounds = 1;               // best-response rounds run this step
};

struct PlanningStepResult {
  double time_s = 0.0;
  std::vector<CavPlan> plans;  // one per CAV, input order
  NashGapReport nash_gap;
};

class GnepPlanner {
 public:
  explicit GnepPlanner(GnepOptions options = {});

  // Replaces predict() (default: BaselinePredictor with its default
  // parameters, the paper's model).
  void set_predictor(std::shared_ptr<const Predictor> predictor);

  // One planning step at time_s. Throws std::invalid_argument on bad input
  // (duplicate ids, a CAV without a speed preference...).
  PlanningStepResult plan(double time_s, const std::vector<VehicleObservation>& vehicles);

  const GnepOptions& options() const { return options_; }
  const IntentBoard& board() const { return board_; }

  // The MPC problem CAV `ego` would solve now against the given neighbour
  // trajectories (exposed for tests and tools).
  MpcProblem build_problem(const VehicleObservation& ego,
                           std::vector<NeighbourTrajectory> neighbours) const;

 private:
  struct Memory {
    int lane_command = 0;
    bool has_plan = false;
    double plan_time_s = 0.0;
    MpcSolution last;
    std::vector<std::string> neighbour_ids;
    bool has_posted = false;
    Intention posted;  // the last plan posted (a fallback one included)
  };

  EgoContext ego_context(const VehicleObservation& ego, double time_s) const;
  std::vector<NeighbourTrajectory> neighbours_of(
      const VehicleObservation& ego, const std::vector<VehicleObservation>& all,
      double time_s, bool use_board, const std::unordered_map<std::string, Intention>* final_intentions) const;
  CavPlan plan_one(const VehicleObservation& ego, const std::vector<VehicleObservation>& all,
                   double time_s);
  NashGapReport measure_nash_gap(const std::vector<VehicleObservation>& all,
                                 const std::vector<CavPlan>& plans, double time_s);
  WarmStart warm_start(const Memory& memory, double time_s) const;
  // The plan CAV cav_id posted this step (its controls u_a, u_l) as the first
  // incumbent of a re-solve (the Nikaido-Isoda gap), with the sides of its
  // planning solve as hints.
  WarmStart posted_plan_warm_start(const std::string& cav_id, const std::vector<double>& u_a,
                                   const std::vector<int>& u_l) const;
  void dump(const MpcProblem& problem, const std::string& id) const;

  GnepOptions options_;
  std::unique_ptr<MpcSolver> solver_;
  std::shared_ptr<const Predictor> predictor_;
  IntentBoard board_;
  std::unordered_map<std::string, Memory> memory_;
  std::unordered_map<std::string, EgoContext> contexts_;  // this planning step's
  std::vector<double> chance_gaps_;  // (16) tightening per step k = 0..T
  int64_t step_ = 0;
};

// The ideal plant: a CAV's observation advanced by dt_s (one SUMO step) under
// the plan's held commands with the continuous model (8), exactly.
VehicleObservation advance_ideal(const VehicleObservation& vehicle, const CavPlan& plan,
                                 const ModelParams& model, double dt_s);

}  // namespace gnep::planner
