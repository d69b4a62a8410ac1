// GNEP-MPC (Algorithm 1) behind a SUMO-free API that the co-simulation calls
// once per planning step (10 Hz).
//
// Each step the CAVs plan in turn (input order). CAV v considers the
// vehicles select_neighbours() picks (neighbour_selection.h: up to two ahead
// and two behind per lane, its own and the adjacent ones, within 250 m),
// through a NeighbourIndex of the step's vehicles built once per step.
//
// gnep (share_intentions = true): v takes the other CAVs' latest intentions
// from the intent board, shifted to the current time; every vehicle that
// shares nothing, or whose intention is missing or has run out, is predicted
// by the pluggable Predictor (default: the baseline model (13)-(15)).
//
// baseline (share_intentions = false): every neighbour, CAVs included, is
// predicted.
//
// Both planners treat a predicted neighbour alike: the same Predictor, and the
// chance constraints (16) tighten the gap to it when it is the immediate
// preceding or trailing vehicle in v's lane (chance_constraints.h). So the
// two differ only in where a CAV neighbour's future comes from, which is the
// comparison the tool exists to make; with no CAV neighbour they plan the
// same. (`asymmetric_margins` restores an older variant in which gnep
// planned against its predictions without (16).)
//
// The Predictor sees v's context: its observation and its last predicted
// trajectory (its plan of the previous planning step shifted to now; a
// constant-speed guess before its first plan), taken once per planning step,
// so the Nash-gap re-solves and best-response rounds see the same predictions.
//
// v solves its MIQP and posts its plan. Afterwards the Nikaido-Isoda gap
// (3)-(4) is measured on the game between the CAVs: for each CAV, the cost a
// best response to the other CAVs' final plans would save over its posted
// plan, both evaluated in the same problem. The other CAVs enter it with their
// final plans whichever planner is running (for the baseline too, which
// planned against its predictions of them, so its gap shows what those
// predictions cost it); the vehicles that are not players (the impeding
// vehicle, human traffic) enter as this CAV's planner models them: predicted,
// with the chance constraints (16) where the planner applies them. A CAV
// whose best response finds no solution has no gap this step: it is counted,
// not recorded as zero.
//
// Iterated best response (--gne-iterations): the NI gap's re-solve of a CAV
// is its best response to the others' current plans. When it gains more than
// gne_epsilon the CAV adopts it (and posts it) at once, Gauss-Seidel in input
// order; a CAV is answered again only when a CAV in its MIQP has adopted a new
// plan since its last answer (the game splits into CAVs that interact, and a
// settled cluster costs nothing). The step ends at an epsilon-equilibrium,
// when a pass adopts nothing, or when the rounds run out; the last pass then
// only measures. Why it settles: with costs that depend only on a CAV's own
// motion and collision constraints that bind both CAVs of a pair alike, the
// game is a generalized potential game (the potential is the sum of the
// costs), and every adopted answer lowers the potential by more than epsilon,
// so the adoptions are finite. Our MIQP departs from that in known ways (the
// slack of (5a) is an infinity norm over all neighbours, a CAV may hold
// another in its MIQP that does not hold it, the lane-change guard), which is
// why the rounds are capped; README "The game" gives the measured rounds.
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "gnep/planner/chance_constraints.h"
#include "gnep/planner/intent_board.h"
#include "gnep/planner/lane_change_guard.h"
#include "gnep/planner/neighbour_selection.h"
#include "gnep/planner/predictor.h"
#include "gnep/planner/safety_layer.h"
#include "gnep/planner/solver.h"
#include "gnep/planner/vehicle_observation.h"

namespace gnep::planner {

// Where a neighbour's trajectory in a CAV's MIQP came from.
enum class NeighbourSource {
  kSharedIntention,  // its intention from the board, shifted to now
  kPrediction,       // the Predictor: it shares nothing, or its intention is missing, too old or withdrawn
};

const char* to_string(NeighbourSource source);

struct IntentionMarginParams {
  double alpha = 0.95;         // the level of (16), for the same reason
  PredictionErrorModel model;  // zero: no margin
};

// The round cap of `--gne-iterations auto`. Our choice: 10; in the paper's
// four sub-scenarios (seeds 1-3) iterated best response either settled within
// a few rounds or cycled, and a cycle does not end with more rounds (see the
// README's GNE section).
inline constexpr int kAutoBestResponseRounds = 10;

struct GnepOptions {
  MpcParams mpc;
  SolverKind solver = SolverKind::kBranchAndBound;
  SolverOptions solver_options;
  V2vChannelOptions channel;
  // Which vehicles enter a CAV's MIQP (the paper's sensor model; both
  // planners use it).
  NeighbourSelectionOptions neighbours;
  // true: gnep (intentions shared). false: baseline, CAVs share nothing and
  // predict everyone.
  bool share_intentions = true;
  // (16), applied to every predicted immediate preceding or trailing vehicle
  // by both planners. alpha = 0.5 turns the tightening off.
  ChanceConstraintParams chance_constraints;
  // true: with share_intentions, predicted vehicles enter without (16)'s
  // margin, so gnep and the baseline differ in the margin as well as in the
  // intentions. Off by default; it exists to reproduce figures made that way
  // and to measure how much of a gain is the margin rather than V2V.
  bool asymmetric_margins = false;
  // Measure the Nikaido-Isoda gap after each round (one extra solve per CAV).
  bool compute_nash_gap = true;
  // Iterated best response: at most this many rounds of solves per planning
  // step, stopping as soon as every CAV's gap is <= gne_epsilon. By default
  // the auto cap: the tool says it solves a GNEP, so it iterates toward one;
  // 1 is the paper's Algorithm 1, one pass. Rounds beyond the first need the
  // gap, so they run only with compute_nash_gap.
  int best_response_rounds = kAutoBestResponseRounds;
  // epsilon of an epsilon-equilibrium, in units of the cost (2a)/(5a). Our
  // choice: 1e-3, a millionth of the cost of a typical step (~1e3 at the start
  // of the scenario) and six orders above the solvers' optimality tolerance
  // (SolverOptions: 1e-9 relative), so that a gap below it is a property of
  // the plans, not of the solver's rounding.
  double gne_epsilon = 1e-3;
  // A shared intention is a promise that can break: the other CAV replans
  // every step, and its plant and the safety layer depart from its plan. A
  // CAV plans against another's intention with the margin
  // Phi^{-1}(alpha) sigma_k of this error model on both sides (the same on
  // both, so that a pair of CAVs keeps one constraint between them): the
  // executed position's departure from the posted one, calibrated like (16)
  // (tools/identify_intention_error.py).
  IntentionMarginParams intention_margin;
  // The safety layer's criterion (safety_layer.h): the layer after the MPC
  // checks each command against it, and the MIQP keeps its safe distances as
  // extra gaps to every neighbour, shared or predicted, so that the plans are
  // what the layer lets through. The same for both planners.
  SafetyParams safety;
  // No lane change starts on the collision slack (lane_change_guard.h): for
  // both planners, since both solve the same MIQP; the Nikaido-Isoda re-solves
  // answer under the same rule.
  LaneChangeGuardOptions lane_change_guard;
  // Applied when a solve returns no solution and no previous plan exists.
  double fallback_accel_mps2 = -2.0;
  // Non-empty: every MIQP solved is written there (miqp_io.h format).
  std::string dump_directory;
  // Called after every planning solve (not the Nash-gap re-solves), e.g. to
  // record instances or solve statistics.
  // (When the lane-change guard held the lane, the solution is that of the
  // problem with hold_lane set.)
  std::function<void(const MpcProblem&, const MpcSolution&)> on_solve;
  // Called for every predicted neighbour of a planning solve (not the NI-gap
  // re-solves), with the time, the ego and the neighbour's role, e.g. to
  // measure the prediction errors behind the chance constraints (16).
  std::function<void(double time_s, const std::string& ego_id, NeighbourRole role, MotionClass motion,
                     const NeighbourTrajectory& predicted)>
      on_prediction;
  // Called for every neighbour of a planning solve (not the NI-gap
  // re-solves) with where its trajectory came from and, for a shared
  // intention, that intention's plan time (NaN for a prediction): which
  // version of a neighbour a CAV planned against.
  std::function<void(double time_s, const std::string& ego_id, const std::string& neighbour_id, NeighbourSource source,
                     double intention_time_s)>
      on_neighbour;
};

struct CavPlan {
  std::string id;
  double u_a_mps2 = 0.0;  // command to apply until the next planning step
  int u_l = 0;            // lane command
  Intention intention;    // the planned states (and controls) over the horizon
  SolveInfo solve;        // what the solver reported (the last round's solve)
  // Time of every planning solve of this CAV this step (all rounds).
  double planning_time_s = 0.0;
  bool fallback = false;  // the solver found nothing; commands are a fallback
  // The optimum started a lane change on the collision slack; this plan keeps
  // the lane instead (lane_change_guard.h).
  bool lane_held = false;
  // The vehicles in this plan's MIQP (the last round's), and how many of them
  // entered with a shared intention rather than a prediction: what a solve's
  // size depends on (tools/scaling.py's figure).
  int neighbours = 0;
  int shared_neighbours = 0;
  std::vector<std::string> neighbour_ids;
};

struct NashGapReport {
  bool computed = false;
  // Over the CAVs whose gap was measured (NaN-free); 0 when none was.
  double max = 0.0;
  double mean = 0.0;
  // Same order as the plans; NaN where the gap could not be measured (the
  // best response found no solution, or the posted plan is inadmissible).
  std::vector<double> per_cav;
  int unsolved = 0;  // CAVs without a measured gap at the end of the step
  // Passes of best responses after Algorithm 1's round (the first one
  // measures every CAV's gap; a later one only the CAVs whose neighbours
  // changed), and the answers adopted in them.
  int rounds = 1;
  int adopted = 0;
  std::vector<double> round_max;  // the largest gap measured in each pass (rounds entries)
  // Every CAV's gap measured and <= gne_epsilon after the last round.
  bool equilibrium = false;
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
  // Whether rounds beyond the first run: gnep with more than one round and a
  // channel that delivers this step's plans this step.
  bool negotiates() const;
  const IntentBoard& board() const { return board_; }

  // The MPC problem CAV `ego` would solve now against the given neighbour
  // trajectories (exposed for tests and tools).
  MpcProblem build_problem(const VehicleObservation& ego, std::vector<NeighbourTrajectory> neighbours) const;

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
  // The neighbours of `ego` with their trajectories: from the intent board as
  // the planner sees them (final_plans == null), or, for the NI gap, every
  // sharing CAV from `final_plans`. `shared` (if given) counts the
  // neighbours that came with an intention.
  std::vector<NeighbourTrajectory> neighbours_of(const VehicleObservation& ego,
                                                 const std::vector<VehicleObservation>& all, double time_s,
                                                 const std::unordered_map<std::string, Intention>* final_plans,
                                                 int* shared = nullptr) const;
  NeighbourTrajectory modelled_neighbour(const VehicleObservation& v, NeighbourRole role, const EgoContext& context,
                                         MotionClass motion) const;
  CavPlan plan_one(const VehicleObservation& ego, const std::vector<VehicleObservation>& all, double time_s);
  // The plan of a solution of `problem` (a braking fallback without one),
  // remembered and posted.
  CavPlan adopt(const VehicleObservation& ego, const MpcProblem& problem, const GuardedSolution& guarded,
                std::vector<std::string> neighbour_ids, int shared, double time_s);
  // One CAV's best response to the others' current plans (`final_plans`),
  // and what it gains over its plan: its Nikaido-Isoda gap (NaN when the
  // re-solve finds nothing or the plan is inadmissible there).
  struct BestResponse {
    MpcProblem problem;
    GuardedSolution guarded;
    std::vector<std::string> ids;
    int shared = 0;
    double gain = std::numeric_limits<double>::quiet_NaN();
  };
  BestResponse best_response(const VehicleObservation& ego, const CavPlan& plan,
                             const std::vector<VehicleObservation>& all, double time_s,
                             const std::unordered_map<std::string, Intention>& final_plans);
  // The NI gap of every CAV after the step's first round and, when the
  // planner negotiates, best responses adopted until none gains more than
  // gne_epsilon or the rounds run out (gnep_planner.h, top).
  NashGapReport iterate_best_responses(const std::vector<VehicleObservation>& all, std::vector<CavPlan>& plans,
                                       double time_s);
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
  // The last planning step at which a CAV that had planned before was
  // observed sharing nothing (is_cav false: a vehicle-in-the-loop car whose
  // stream went stale). Its intentions posted until then are withdrawn: when
  // it shares again, a CAV planning before it in the same step predicts it
  // rather than use the plan it made before it went silent.
  std::unordered_map<std::string, double> withdrawn_until_s_;
  std::unordered_map<std::string, EgoContext> contexts_;  // this planning step's
  std::unique_ptr<NeighbourIndex> index_;                 // this planning step's vehicles
  std::vector<std::string> cav_ids_;                      // this step's CAVs, input order: every post's receivers
  // (16) tightening per motion class and step k = 0..T: (16a) behind the
  // preceding vehicle, (16b) ahead of the trailing one.
  std::array<std::vector<double>, 3> chance_gaps_preceding_, chance_gaps_trailing_;
  FollowingGaps following_gaps_;
  std::vector<double> intention_margin_;  // per step k = 0..T; empty for a zero model
  // Adds the margin of a shared intention `age_s` old to its extra gaps.
  void add_intention_margin(NeighbourTrajectory& neighbour, double age_s) const;
  int64_t step_ = 0;
};

// The ideal plant: a CAV's observation advanced by dt_s (one SUMO step) under
// the plan's held commands with the continuous model (8), exactly.
VehicleObservation advance_ideal(const VehicleObservation& vehicle, const CavPlan& plan, const ModelParams& model,
                                 double dt_s);

}  // namespace gnep::planner
