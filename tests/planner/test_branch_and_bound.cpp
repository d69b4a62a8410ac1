#include "gnep/planner/branch_and_bound.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "gnep/planner/bonmin_backend.h"
#include "gnep/planner/chance_constraints.h"
#include "gnep/planner/enumeration_oracle.h"
#include "gnep/planner/instance_generator.h"
#include "gnep/planner/miqp.h"
#include "gnep/test_support/numbers.h"

namespace gnep::planner {
namespace {

using test_support::relative_difference;

// Random small instances whose enumeration stays cheap and whose lateral
// decisions are unambiguous.
std::vector<MpcProblem> small_instances(int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<MpcProblem> out;
  while (static_cast<int>(out.size()) < count) {
    MpcParams p;
    p.horizon_steps = 3 + static_cast<int>(rng() % 3);
    RandomInstanceOptions o;
    o.num_neighbours = 1 + static_cast<int>(rng() % 4);
    MpcProblem pb = random_scenario_problem(rng, p, o);
    if (lateral_decision_margin(pb) < 1e-4 || enumeration_leaf_count(pb) > 2048) continue;
    out.push_back(pb);
  }
  return out;
}

// The B&B's optimum against enumeration of the Big-M MIQP of the same
// problem: both proven optimal, with the same objective.
void expect_matches_enumeration(const MpcSolution& ours, const MpcProblem& pb, int i) {
  const MiqpResult oracle = solve_by_enumeration(build_big_m_miqp(pb));
  ASSERT_EQ(ours.info.status, SolveStatus::kOptimal) << "instance " << i;
  ASSERT_EQ(oracle.info.status, SolveStatus::kOptimal) << "instance " << i;
  EXPECT_LT(relative_difference(ours.info.objective, oracle.info.objective), 1e-6)
      << "instance " << i << ": bnb " << ours.info.objective << " enumeration " << oracle.info.objective;
}

TEST(planner_branch_and_bound, MatchesEnumerationOnRandomSmallInstances) {
  BranchAndBoundSolver bnb;
  int i = 0;
  for (const MpcProblem& pb : small_instances(40, 7)) {
    const MpcSolution ours = bnb.solve(pb);
    ASSERT_NO_FATAL_FAILURE(expect_matches_enumeration(ours, pb, i));
    ++i;
  }
}

// The tightening of (16) with random position and speed errors in [0.5, 3] (large,
// so that it binds often in these short horizons) on the first neighbour, and
// on each other one with probability 1/2; on one side or both, at random, so
// that the two sides are exercised apart.
MpcProblem with_extra_gaps(MpcProblem pb, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.5, 3.0);
  for (size_t j = 0; j < pb.neighbours.size(); ++j) {
    if (j > 0 && rng() % 2 == 0) continue;
    ChanceConstraintParams c;
    const PredictionErrorModel m{unit(rng), unit(rng), 0.0};
    const std::vector<double> gaps = chance_constraint_gaps(c, m, pb.params);
    const unsigned sides = 1 + static_cast<unsigned>(rng() % 3);  // 1 behind, 2 ahead, 3 both
    if (sides & 1u) pb.neighbours[j].extra_gap_behind_m = gaps;
    if (sides & 2u) pb.neighbours[j].extra_gap_ahead_m = gaps;
  }
  return pb;
}

TEST(planner_branch_and_bound, MatchesEnumerationWithExtraGaps) {
  // The per-step extra gap (chance constraints (16)) in both formulations.
  BranchAndBoundSolver bnb;
  std::mt19937_64 rng(17);
  int i = 0, changed = 0;
  for (const MpcProblem& plain : small_instances(80, 9)) {
    const MpcProblem pb = with_extra_gaps(plain, rng);
    const MpcSolution ours = bnb.solve(pb);
    ASSERT_NO_FATAL_FAILURE(expect_matches_enumeration(ours, pb, i));
    const FixedControlEvaluation ev = evaluate_fixed_controls(pb, ours.u_a, ours.u_l);
    EXPECT_NEAR(ev.cost, ours.info.objective, 1e-7 * std::max(1.0, ours.info.objective));
    changed += relative_difference(ours.info.objective, bnb.solve(plain).info.objective) > 1e-6;
    ++i;
  }
  EXPECT_GE(changed, 4);  // the gaps bind in a good share of the instances (9 of 80)
}

}  // namespace
}  // namespace gnep::planner

namespace gnep::planner {
namespace {

MpcProblem busy_problem() {
  // T = 20, four neighbours, a real search.
  std::mt19937_64 rng(5);
  MpcProblem pb = random_scenario_problem(rng, MpcParams{});
  for (int i = 0; i < 100; ++i) {
    const MpcSolution s = BranchAndBoundSolver().solve(pb);
    if (s.info.nodes > 50) break;
    pb = random_scenario_problem(rng, MpcParams{});
  }
  return pb;
}

TEST(planner_branch_and_bound, TimeLimitZeroGivesNoIncumbent) {
  SolverOptions s;
  s.time_limit_s = 0.0;
  const MpcSolution sol = BranchAndBoundSolver(s).solve(busy_problem());
  EXPECT_EQ(sol.info.status, SolveStatus::kTimeLimitNoIncumbent);
  EXPECT_TRUE(sol.u_a.empty());
}

TEST(planner_branch_and_bound, NodeLimitKeepsTheIncumbentWithAProvenGap) {
  const MpcProblem pb = busy_problem();
  const MpcSolution full = BranchAndBoundSolver().solve(pb);
  ASSERT_EQ(full.info.status, SolveStatus::kOptimal);
  SolverOptions s;
  s.node_limit = 25;
  const MpcSolution cut = BranchAndBoundSolver(s).solve(pb);
  if (cut.info.status == SolveStatus::kOptimal) GTEST_SKIP() << "solved within the limit";
  ASSERT_EQ(cut.info.status, SolveStatus::kNodeLimitWithIncumbent);
  EXPECT_GE(cut.info.objective, full.info.objective - 1e-9);
  EXPECT_LE(cut.info.bound, full.info.objective + 1e-6);
  EXPECT_GE(cut.info.gap, 0.0);
  EXPECT_NEAR(cut.info.gap, (cut.info.objective - cut.info.bound) / std::max(1.0, cut.info.objective), 1e-12);
}

TEST(planner_branch_and_bound, WarmStartChangesTheWorkNotTheOptimum) {
  const MpcProblem pb = busy_problem();
  const MpcSolution cold = BranchAndBoundSolver().solve(pb);
  WarmStart w;
  w.u_l = cold.u_l;
  for (const auto& nb : pb.neighbours) w.neighbour_ids.push_back(nb.id);
  w.sides = cold.sides;
  const MpcSolution warm = BranchAndBoundSolver().solve(pb, &w);
  ASSERT_EQ(warm.info.status, SolveStatus::kOptimal);
  EXPECT_NEAR(warm.info.objective, cold.info.objective, 1e-9 * std::max(1.0, cold.info.objective));
  EXPECT_LE(warm.info.nodes, cold.info.nodes);
}

TEST(planner_branch_and_bound, ReportedObjectiveIsTheCostOfTheReturnedControls) {
  std::mt19937_64 rng(8);
  for (int i = 0; i < 20; ++i) {
    const MpcProblem pb = random_scenario_problem(rng, MpcParams{});
    const MpcSolution s = BranchAndBoundSolver().solve(pb);
    ASSERT_EQ(s.info.status, SolveStatus::kOptimal);
    const FixedControlEvaluation ev = evaluate_fixed_controls(pb, s.u_a, s.u_l);
    ASSERT_TRUE(ev.admissible);
    EXPECT_NEAR(ev.cost, s.info.objective, 1e-7 * std::max(1.0, s.info.objective));
  }
}

}  // namespace
}  // namespace gnep::planner

namespace gnep::planner {
namespace {

TEST(planner_branch_and_bound, OneSolverServesProblemsOfDifferentShapes) {
  // The workspace is kept across solves and rebuilt when the shape changes.
  std::mt19937_64 rng(12);
  BranchAndBoundSolver kept;
  for (int i = 0; i < 12; ++i) {
    MpcParams p;
    p.horizon_steps = i % 3 == 0 ? 20 : 4 + i;
    if (i % 4 == 1) p.weights.accel = 3.0;
    const MpcProblem pb = random_scenario_problem(rng, p);
    const MpcSolution a = kept.solve(pb), b = BranchAndBoundSolver().solve(pb);
    ASSERT_EQ(a.info.status, SolveStatus::kOptimal);
    EXPECT_EQ(a.info.objective, b.info.objective) << "solve " << i;
    EXPECT_EQ(a.u_a, b.u_a) << "solve " << i;
  }
}

TEST(planner_branch_and_bound, AWarmPlanWithControlsIsTheFirstIncumbent) {
  const MpcProblem pb = busy_problem();
  const MpcSolution cold = BranchAndBoundSolver().solve(pb);
  ASSERT_EQ(cold.info.status, SolveStatus::kOptimal);
  std::vector<std::string> ids;
  for (const auto& nb : pb.neighbours) ids.push_back(nb.id);
  // A worse plan than the optimum: its commands a little off.
  std::vector<double> u_a = cold.u_a;
  for (double& u : u_a) u = std::clamp(u + 0.3, pb.params.u_a_min_mps2, pb.params.u_a_max_mps2);
  const WarmStart plan = plan_warm_start(u_a, cold.u_l, ids, cold.sides);
  const double plan_cost = evaluate_fixed_controls(pb, u_a, cold.u_l).cost;
  ASSERT_GT(plan_cost, cold.info.objective);
  SolverOptions none;
  none.node_limit = 0;  // no QP beyond the root: only the warm plan is known
  const MpcSolution stopped = BranchAndBoundSolver(none).solve(pb, &plan);
  ASSERT_EQ(stopped.info.status, SolveStatus::kNodeLimitWithIncumbent);
  EXPECT_NEAR(stopped.info.objective, plan_cost, 1e-9 * plan_cost);
  EXPECT_EQ(stopped.u_a, u_a);
  const MpcSolution full = BranchAndBoundSolver().solve(pb, &plan);
  ASSERT_EQ(full.info.status, SolveStatus::kOptimal);
  EXPECT_NEAR(full.info.objective, cold.info.objective, 1e-9 * std::max(1.0, cold.info.objective));
  // A plan whose lane commands break (9) is no incumbent, only hints.
  std::vector<int> bad = cold.u_l;
  for (size_t k = 0; k < bad.size(); ++k) bad[k] = static_cast<int>(k % 2);
  ASSERT_FALSE(lane_sequence_admissible(pb, bad));
  const WarmStart broken = plan_warm_start(u_a, bad, ids, cold.sides);
  EXPECT_EQ(BranchAndBoundSolver(none).solve(pb, &broken).info.status, SolveStatus::kNodeLimitNoIncumbent);
  EXPECT_NEAR(BranchAndBoundSolver().solve(pb, &broken).info.objective, cold.info.objective,
              1e-9 * std::max(1.0, cold.info.objective));
}

}  // namespace
}  // namespace gnep::planner

// The three changes of the formulation against the specification: each case
// solved by the B&B, the enumeration oracle and Bonmin B-BB on the Big-M MIQP.
namespace gnep::planner {
namespace {

// The B&B's optimum, after checking that enumeration and Bonmin prove the
// same one.
MpcSolution solve_three_ways(const MpcProblem& pb) {
  const MpcSolution ours = BranchAndBoundSolver().solve(pb);
  const Miqp miqp = build_big_m_miqp(pb);
  const MiqpResult oracle = solve_by_enumeration(miqp);
  const MiqpResult bonmin = solve_with_bonmin(miqp);
  EXPECT_EQ(ours.info.status, SolveStatus::kOptimal);
  EXPECT_EQ(oracle.info.status, SolveStatus::kOptimal);
  EXPECT_EQ(bonmin.info.status, SolveStatus::kOptimal) << bonmin.info.message;
  EXPECT_LT(relative_difference(ours.info.objective, oracle.info.objective), 1e-6)
      << "bnb " << ours.info.objective << " enumeration " << oracle.info.objective;
  EXPECT_LT(relative_difference(ours.info.objective, bonmin.info.objective), 1e-6)
      << "bnb " << ours.info.objective << " bonmin " << bonmin.info.objective;
  EXPECT_LT(miqp.max_violation(bonmin.x), 1e-6);
  return ours;
}

// A neighbour in lane 0 at constant acceleration from (s, v).
NeighbourTrajectory in_lane(const MpcParams& p, const char* id, double s, double v, double a) {
  NeighbourTrajectory nb;
  nb.id = id;
  for (int k = 0; k <= p.horizon_steps; ++k) {
    const double t = k * p.dt_s;
    nb.s_m.push_back(s + v * t + 0.5 * a * t * t);
    nb.l_lane.push_back(0.0);
  }
  return nb;
}

// The worst shortfall (m) of the plan's gap to neighbour j over the horizon,
// on the side the ego is on: 0 when (11b)-(11c) hold without slack.
double intrusion(const MpcProblem& pb, const std::vector<State>& x, int j) {
  const NeighbourTrajectory& nb = pb.neighbours[static_cast<size_t>(j)];
  double worst = 0.0;
  for (int k = 1; k <= pb.params.horizon_steps; ++k) {
    const double ahead = nb.s_m[k] + collision_reach(pb, j, k, GapSide::kAhead) - x[k](kS);
    const double behind = x[k](kS) - (nb.s_m[k] - collision_reach(pb, j, k, GapSide::kBehind));
    worst = std::max(worst, std::min(ahead, behind));
  }
  return worst;
}

// A neighbour of one_lane_pair: where it starts relative to the ego, its
// speed and its constant acceleration.
struct InLane {
  double ds_m, v_mps, a_mps2;
};

// One lane, T = 5: the ego at v0 with preference v_ref between a leader and
// a follower (in_lane's constant-acceleration trajectories).
MpcProblem one_lane_pair(double v0_mps, double v_ref_mps, InLane leader, InLane follower) {
  MpcProblem pb;
  pb.params.horizon_steps = 5;
  pb.params.num_lanes = 1;
  pb.x0 << 0.0, v0_mps, 0.0, 0.0, 0.0;
  pb.v_ref_mps = v_ref_mps;
  pb.s_ref_m = default_terminal_reference(pb.x0, pb.v_ref_mps, pb.params);
  pb.neighbours.push_back(in_lane(pb.params, "leader", leader.ds_m, leader.v_mps, leader.a_mps2));
  pb.neighbours.push_back(in_lane(pb.params, "follower", follower.ds_m, follower.v_mps, follower.a_mps2));
  return pb;
}

// One lane, T = 5, the ego at 10 m/s, its preference. A leader 6 m ahead
// (centre to centre; (11b) wants 8 m) pulls away at 3 m/s^2: no plan keeps
// its gap over the first steps, so its slack is unavoidable (about 1.7 m).
// A follower 12 m behind closes in at 13 m/s: keeping its gap from k = 4 on
// asks the ego to speed up, which tracking charges a little for. With one
// slack over both neighbours the follower could be let in by as much as the
// leader's unavoidable slack, for free; with one slack per neighbour the
// follower's gap costs its own slack, and holds.
TEST(planner_branch_and_bound, AnUnavoidableViolationDoesNotLicenseAnotherOne) {
  MpcProblem pb = one_lane_pair(10.0, 10.0, {6.0, 10.0, 3.0}, {-12.0, 13.0, 0.0});
  const MpcSolution sol = solve_three_ways(pb);
  ASSERT_EQ(sol.slacks.collision.size(), 2u);
  EXPECT_GT(sol.slacks.collision[0], 1.0);  // the leader's gap is out of reach
  EXPECT_NEAR(intrusion(pb, sol.states, 0), sol.slacks.collision[0], 1e-6);
  EXPECT_LT(sol.slacks.collision[1], 1e-9);  // the follower's is kept
  EXPECT_LT(intrusion(pb, sol.states, 1), 1e-6);
  // Each slack is its neighbour's infinity norm: evaluating the plan gives
  // the same slacks and the same objective.
  const FixedControlEvaluation ev = evaluate_fixed_controls(pb, sol.u_a, sol.u_l);
  ASSERT_TRUE(ev.admissible);
  EXPECT_NEAR(ev.slacks.collision[0], sol.slacks.collision[0], 1e-6);
  EXPECT_NEAR(ev.slacks.collision[1], 0.0, 1e-6);
  EXPECT_NEAR(ev.cost, sol.info.objective, 1e-7 * sol.info.objective);
}

// One lane, no neighbours, a preference far above v_max, so that only the
// speed bound holds the plan down.
MpcProblem eager(double v0_mps) {
  MpcProblem pb;
  pb.params.horizon_steps = 8;
  pb.params.num_lanes = 1;
  pb.x0 << 0.0, v0_mps, 0.0, 0.0, 0.0;
  pb.v_ref_mps = 25.0;
  pb.s_ref_m = default_terminal_reference(pb.x0, pb.v_ref_mps, pb.params);
  return pb;
}

// A measured speed 1 m/s over v_max: the lag (6) keeps the car above v_max
// for a step or two whatever it commands, so the bound gives way there (a
// plan exists), and only there: as soon as full braking would be under
// v_max, so is the plan. With a soft bound priced as an infinity norm the
// unavoidable excess was a licence to keep it over the whole horizon.
TEST(planner_branch_and_bound, AMeasuredSpeedOverTheMaximumIsShedAsFastAsBrakingAllows) {
  const MpcProblem pb = eager(18.0);
  const MpcParams& p = pb.params;
  const int T = p.horizon_steps;
  const std::vector<State> braking = simulate(pb, std::vector<double>(T, p.u_a_min_mps2), std::vector<int>(T, 0));
  ASSERT_GT(braking[1](kV), p.v_max_mps) << "the excess must be unavoidable at k = 1";
  ASSERT_LT(braking[T](kV), p.v_max_mps);
  SpeedBounds bounds;
  speed_bounds(pb, discretize_zoh(p.model, p.dt_s), &bounds);
  const MpcSolution sol = solve_three_ways(pb);
  ASSERT_EQ(sol.states.size(), static_cast<size_t>(T + 1));
  int capped = 0;
  for (int k = 1; k <= T; ++k) {
    const double v = sol.states[k](kV), v_brake = braking[k](kV);
    EXPECT_NEAR(bounds.upper[k], std::max(p.v_max_mps, v_brake), 1e-12) << "k " << k;
    EXPECT_LE(v, std::max(p.v_max_mps, v_brake) + 1e-6) << "k " << k;
    if (v_brake <= p.v_max_mps) {
      EXPECT_LE(v, p.v_max_mps + 1e-6) << "k " << k;
      ++capped;
    }
  }
  EXPECT_GT(capped, 0);
  const FixedControlEvaluation ev = evaluate_fixed_controls(pb, sol.u_a, sol.u_l);
  ASSERT_TRUE(ev.admissible);
  EXPECT_NEAR(ev.cost, sol.info.objective, 1e-7 * sol.info.objective);
}

TEST(planner_branch_and_bound, APlanFromWithinTheBoundsNeverExceedsTheMaximum) {
  const MpcProblem pb = eager(15.0);
  const MpcSolution sol = solve_three_ways(pb);
  double fastest = 0.0;
  for (const State& x : sol.states) fastest = std::max(fastest, x(kV));
  EXPECT_LE(fastest, pb.params.v_max_mps + 1e-6);
  EXPECT_GT(fastest, pb.params.v_max_mps - 0.1) << "the bound, not the tracking, must be what holds the speed";
}

// A leader at a constant 10 m/s, the ego behind it at the same speed but
// wanting 15, (11b)'s reach plus 10 m back: with a time gap of 1 s that is
// exactly the gap the row asks for, so the plan holds it (steady state); with
// the distance gap alone it closes in.
TEST(planner_branch_and_bound, ATimeGapKeepsTheFollowerBackByItsOwnSpeed) {
  auto solve = [](double tau) {
    MpcProblem pb;
    pb.params.horizon_steps = 20;
    pb.params.num_lanes = 1;
    pb.x0 << 0.0, 10.0, 0.0, 0.0, 0.0;
    pb.v_ref_mps = 15.0;
    pb.s_ref_m = default_terminal_reference(pb.x0, pb.v_ref_mps, pb.params);
    pb.neighbours.push_back(in_lane(pb.params, "leader", 0.0, 10.0, 0.0));
    const double reach = collision_reach(pb, 0, 0, GapSide::kBehind);
    for (double& s : pb.neighbours[0].s_m) s += reach + 10.0;
    pb.neighbours[0].follow_time_gap_s = tau;
    const MpcSolution sol = BranchAndBoundSolver().solve(pb);
    EXPECT_EQ(sol.info.status, SolveStatus::kOptimal);
    return std::pair{pb, sol};
  };
  const auto [pb, sol] = solve(1.0);
  const int T = pb.params.horizon_steps;
  const double reach = collision_reach(pb, 0, T, GapSide::kBehind);
  for (int k = 1; k <= T; ++k) {
    const double gap = pb.neighbours[0].s_m[k] - sol.states[k](kS), v = sol.states[k](kV);
    EXPECT_GE(gap, reach + 1.0 * v - 1e-6) << "k " << k;
    EXPECT_NEAR(v, 10.0, 0.05) << "k " << k;  // it cannot go faster without losing the gap it needs
    EXPECT_NEAR(gap, reach + 10.0, 0.05) << "k " << k;
  }
  EXPECT_LT(sol.slacks.collision[0], 1e-9);
  const FixedControlEvaluation ev = evaluate_fixed_controls(pb, sol.u_a, sol.u_l);
  ASSERT_TRUE(ev.admissible);
  EXPECT_NEAR(ev.cost, sol.info.objective, 1e-7 * sol.info.objective);
  // Without it the ego closes to the distance gap.
  const auto [pb0, sol0] = solve(0.0);
  EXPECT_LT(pb0.neighbours[0].s_m[T] - sol0.states[T](kS), reach + 1.0);
}

// The time gap in every formulation: the B&B's rows, the Big-M MIQP that the
// enumeration and Bonmin solve, and the flip bounds that prune the B&B. One
// lane, T = 5: a leader 20 m ahead at 10 m/s, whose 1 s time gap the ego at
// 12 m/s already misses, and a follower 15 m behind at 14 m/s, whose time
// gap would bind only with the ego behind it; then a random scene with a
// gap on both neighbours.
TEST(planner_branch_and_bound, EverySolverKeepsTheSameTimeGap) {
  MpcProblem pb = one_lane_pair(12.0, 14.0, {20.0, 10.0, 0.0}, {-15.0, 14.0, 0.0});
  const MpcSolution without = solve_three_ways(pb);
  for (NeighbourTrajectory& nb : pb.neighbours) nb.follow_time_gap_s = 1.0;
  const MpcSolution with_gap = solve_three_ways(pb);
  EXPECT_GT(with_gap.info.objective, without.info.objective + 1e-3) << "the time gap must matter here";
  std::mt19937_64 rng(31);
  MpcParams p;
  p.horizon_steps = 3;
  MpcProblem random = random_scenario_problem(rng, p);
  random.neighbours.resize(2);
  for (NeighbourTrajectory& nb : random.neighbours) nb.follow_time_gap_s = 1.5;
  solve_three_ways(random);
}

}  // namespace
}  // namespace gnep::planner
