// The classic search (bnb-classic) against the enumeration oracle on the
// Big-M MIQP, which shares none of its code, and its limits and warm start.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "gnep/planner/branch_and_bound.h"
#include "gnep/planner/enumeration_oracle.h"
#include "gnep/planner/instance_generator.h"
#include "gnep/planner/miqp.h"

namespace gnep::planner {
namespace {

double scaled(double a, double b) { return std::abs(a - b) / std::max({1.0, std::abs(a), std::abs(b)}); }

// A T = 20 instance on which the search needs more than a handful of nodes.
MpcProblem searched_instance() {
  std::mt19937_64 rng(17);
  for (;;) {
    const MpcProblem pb = random_scenario_problem(rng, MpcParams{});
    if (ClassicBranchAndBoundSolver().solve(pb).info.nodes > 40) return pb;
  }
}

TEST(planner_branch_and_bound_classic, MatchesEnumerationOfTheBigMMiqp) {
  std::mt19937_64 rng(15);
  ClassicBranchAndBoundSolver classic;
  int solved = 0;
  while (solved < 30) {
    MpcParams p;
    p.horizon_steps = 3 + solved % 4;
    RandomInstanceOptions o;
    o.num_neighbours = 1 + solved % 4;
    const MpcProblem pb = random_scenario_problem(rng, p, o);
    // Ambiguous lateral decisions and huge trees are the oracle's limits, not ours.
    if (lateral_decision_margin(pb) < 1e-4 || enumeration_leaf_count(pb) > 2048) continue;
    const MpcSolution ours = classic.solve(pb);
    const MiqpResult oracle = solve_by_enumeration(build_big_m_miqp(pb));
    ASSERT_EQ(ours.info.status, SolveStatus::kOptimal) << "instance " << solved;
    ASSERT_EQ(oracle.info.status, SolveStatus::kOptimal) << "instance " << solved;
    EXPECT_LT(scaled(ours.info.objective, oracle.info.objective), 1e-6)
        << "instance " << solved << ": classic " << ours.info.objective << ", enumeration " << oracle.info.objective;
    ++solved;
  }
}

TEST(planner_branch_and_bound_classic, TheSolutionIsAdmissibleAndCostsWhatItReports) {
  std::mt19937_64 rng(16);
  for (int i = 0; i < 15; ++i) {
    const MpcProblem pb = random_scenario_problem(rng, MpcParams{});
    const MpcSolution s = ClassicBranchAndBoundSolver().solve(pb);
    ASSERT_EQ(s.info.status, SolveStatus::kOptimal) << "instance " << i;
    ASSERT_TRUE(lane_sequence_admissible(pb, s.u_l));
    for (double u : s.u_a) {
      EXPECT_GE(u, pb.params.u_a_min_mps2 - 1e-9);
      EXPECT_LE(u, pb.params.u_a_max_mps2 + 1e-9);
    }
    const FixedControlEvaluation ev = evaluate_fixed_controls(pb, s.u_a, s.u_l);
    ASSERT_TRUE(ev.admissible);
    EXPECT_NEAR(ev.cost, s.info.objective, 1e-7 * std::max(1.0, s.info.objective)) << "instance " << i;
    const std::vector<State> x = simulate(pb, s.u_a, s.u_l);
    ASSERT_EQ(s.states.size(), x.size());
    for (size_t k = 0; k < x.size(); ++k) EXPECT_EQ(s.states[k], x[k]);
    EXPECT_LE(s.info.bound, s.info.objective + 1e-9 * std::max(1.0, s.info.objective));
  }
}

TEST(planner_branch_and_bound_classic, ANodeLimitKeepsTheIncumbentAndAValidBound) {
  const MpcProblem pb = searched_instance();
  const MpcSolution full = ClassicBranchAndBoundSolver().solve(pb);
  ASSERT_EQ(full.info.status, SolveStatus::kOptimal);
  SolverOptions s;
  s.node_limit = 10;
  const MpcSolution cut = ClassicBranchAndBoundSolver(s).solve(pb);
  ASSERT_TRUE(cut.info.status == SolveStatus::kNodeLimitWithIncumbent ||
              cut.info.status == SolveStatus::kNodeLimitNoIncumbent)
      << to_string(cut.info.status);
  EXPECT_LE(cut.info.nodes, 10);
  EXPECT_LE(cut.info.bound, full.info.objective + 1e-6 * std::max(1.0, full.info.objective));
  if (cut.info.status == SolveStatus::kNodeLimitWithIncumbent) {
    EXPECT_GE(cut.info.objective, full.info.objective - 1e-9 * std::max(1.0, full.info.objective));
    EXPECT_GE(cut.info.gap, 0.0);
    EXPECT_NEAR(cut.info.gap, (cut.info.objective - cut.info.bound) / std::max(1.0, cut.info.objective), 1e-12);
    EXPECT_TRUE(evaluate_fixed_controls(pb, cut.u_a, cut.u_l).admissible);
  } else {
    EXPECT_TRUE(cut.u_a.empty());
  }
}

TEST(planner_branch_and_bound_classic, ATimeLimitOfZeroGivesNoIncumbent) {
  SolverOptions s;
  s.time_limit_s = 0.0;
  const MpcSolution sol = ClassicBranchAndBoundSolver(s).solve(searched_instance());
  EXPECT_EQ(sol.info.status, SolveStatus::kTimeLimitNoIncumbent);
  EXPECT_TRUE(sol.u_a.empty());
}

TEST(planner_branch_and_bound_classic, AWarmStartFromTheOptimumKeepsItWithNoMoreWork) {
  const MpcProblem pb = searched_instance();
  const MpcSolution cold = ClassicBranchAndBoundSolver().solve(pb);
  ASSERT_EQ(cold.info.status, SolveStatus::kOptimal);
  WarmStart w;
  w.u_l = cold.u_l;
  for (const auto& nb : pb.neighbours) w.neighbour_ids.push_back(nb.id);
  w.sides = cold.sides;
  const MpcSolution warm = ClassicBranchAndBoundSolver().solve(pb, &w);
  ASSERT_EQ(warm.info.status, SolveStatus::kOptimal);
  EXPECT_NEAR(warm.info.objective, cold.info.objective, 1e-9 * std::max(1.0, cold.info.objective));
  EXPECT_LE(warm.info.nodes, cold.info.nodes);
}

TEST(planner_branch_and_bound_classic, AMalformedProblemIsRefusedNamingTheField) {
  std::mt19937_64 rng(18);
  MpcProblem pb = random_scenario_problem(rng, MpcParams{});
  pb.neighbours[0].s_m.pop_back();
  const MpcSolution s = ClassicBranchAndBoundSolver().solve(pb);
  EXPECT_EQ(s.info.status, SolveStatus::kInvalidProblem);
  EXPECT_NE(s.info.message.find("neighbours[0].s_m"), std::string::npos) << s.info.message;
  EXPECT_TRUE(s.u_a.empty());
}

TEST(planner_branch_and_bound_classic, NoAdmissibleLaneSequenceIsInfeasible) {
  // Two and a half lanes left of the last command: (9a) refuses every command.
  MpcProblem pb;
  pb.params.horizon_steps = 5;
  pb.x0 << 0.0, 10.0, 0.0, 2.5, 0.0;
  pb.v_ref_mps = 10.0;
  pb.s_ref_m = default_terminal_reference(pb.x0, pb.v_ref_mps, pb.params);
  const MpcSolution s = ClassicBranchAndBoundSolver().solve(pb);
  EXPECT_EQ(s.info.status, SolveStatus::kInfeasible) << to_string(s.info.status) << ": " << s.info.message;
  EXPECT_FALSE(s.info.message.empty());
  EXPECT_TRUE(s.u_a.empty());
}

}  // namespace
}  // namespace gnep::planner
