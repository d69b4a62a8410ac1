#include "gnep/planner/lane_change_guard.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gnep/planner/branch_and_bound.h"
#include "gnep/planner/miqp.h"
#include "gnep/planner/miqp_io.h"

namespace gnep::planner {
namespace {

// A MIQP recorded in the mixed_16 scenario on main (gnep, seed 7, CAV cav9 at
// t = 170.9 s, 3.8 m behind the human hv8 in lane 0, which (13a) predicts to
// brake at b_0 from a one-step dawdle; the human hv7 6.9 m behind in lane 1 at
// 15 m/s). The README beside it says how it was recorded.
MpcProblem recorded() {
  return *read_instance(GNEP_SOURCE_DIR "/tests/planner/data/lane_change_guard/mixed16_seed7_cav9_t170.9.json").mpc;
}

int neighbour_index(const MpcProblem& pb, const std::string& id) {
  for (size_t j = 0; j < pb.neighbours.size(); ++j)
    if (pb.neighbours[j].id == id) return static_cast<int>(j);
  ADD_FAILURE() << "no neighbour " << id;
  return -1;
}

// The worst shortfall (m) of the plan's gap to neighbour j over the steps of
// lateral overlap, on the side the ego is on: 0 when (11) holds without slack.
double intrusion(const MpcProblem& pb, const MpcSolution& sol, int j) {
  const ObstacleGeometry g = obstacle_geometry(pb, j);
  const NeighbourTrajectory& nb = pb.neighbours[static_cast<size_t>(j)];
  double worst = 0.0;
  for (int k = 1; k <= pb.params.horizon_steps; ++k) {
    const double s = sol.states[static_cast<size_t>(k)](kS), l = sol.states[static_cast<size_t>(k)](kL);
    if (std::abs(l - nb.l_lane[static_cast<size_t>(k)]) > g.half_band_lane) continue;
    const double ahead = nb.s_m[static_cast<size_t>(k)] + collision_reach(pb, j, k, GapSide::kAhead) - s;
    const double behind = s - (nb.s_m[static_cast<size_t>(k)] - collision_reach(pb, j, k, GapSide::kBehind));
    worst = std::max(worst, std::min(ahead, behind));
  }
  return worst;
}

// Recorded when (5a) had one collision slack for all neighbours: the
// predicted braking of hv8 and the margin ahead of the trailing human hv6 make
// the gaps in lane 0 unkeepable, so the optimum needed the slack, and the one
// infinity norm then let it cut in ahead of hv7 in lane 1, short of hv7's gap
// by more than a metre, at no extra cost (that plan led to the run's contact).
// With one slack per neighbour the cut-in has its own price: the optimum
// keeps the lane and pays only for the gaps it cannot keep.
TEST(planner_lane_change_guard, WithOneSlackPerNeighbourTheRecordedOptimumNoLongerCutsIn) {
  const MpcProblem pb = recorded();
  ASSERT_EQ(pb.previous_lane_command, 0);
  BranchAndBoundSolver bnb;
  const MpcSolution sol = bnb.solve(pb, nullptr);
  ASSERT_EQ(sol.info.status, SolveStatus::kOptimal);
  EXPECT_EQ(sol.u_l.front(), 0);
  const int hv7 = neighbour_index(pb, "hv7");
  EXPECT_EQ(intrusion(pb, sol, hv7), 0.0);
  EXPECT_LT(sol.slacks.collision[static_cast<size_t>(hv7)], 1e-9);
  EXPECT_GT(sol.slacks.largest_collision(), 1.0);  // a gap in lane 0 is still out of reach
  EXPECT_FALSE(starts_lane_change_on_slack(pb, sol, {}));
}

// Without hv7 the lane change is clear of lane 1's vehicles, and the optimum
// starts it while a slack is in use (a few millimetres behind hv8, the
// vehicle it leaves): the guard keeps the lane instead.
TEST(planner_lane_change_guard, TheGuardKeepsTheLaneWhenALaneChangeStartsOnASlack) {
  MpcProblem pb = recorded();
  pb.neighbours.erase(pb.neighbours.begin() + neighbour_index(pb, "hv7"));
  BranchAndBoundSolver bnb;
  LaneChangeGuardOptions off;
  off.enabled = false;
  const GuardedSolution raw = solve_guarded(bnb, pb, nullptr, off);
  EXPECT_FALSE(raw.lane_held);
  ASSERT_EQ(raw.solution.u_l.front(), 1);
  EXPECT_GT(raw.solution.slacks.largest_collision(), LaneChangeGuardOptions{}.slack_tolerance_m);
  EXPECT_TRUE(starts_lane_change_on_slack(pb, raw.solution, {}));
  const GuardedSolution g = solve_guarded(bnb, pb, nullptr, {});
  ASSERT_TRUE(g.lane_held);
  EXPECT_EQ(g.solution.info.status, SolveStatus::kOptimal);
  for (int u : g.solution.u_l) EXPECT_EQ(u, 0);
  EXPECT_GE(g.solution.info.objective, raw.solution.info.objective);
}

// hold_lane is honoured alike by the structured B&B (its lane tree) and the
// Big-M MIQP, the specification (every lane command's bounds are the held
// lane), and the held optimum costs at least the free one.
TEST(planner_lane_change_guard, TheSearchAndTheMiqpBothHoldTheLane) {
  MpcProblem held = recorded();
  const double free_optimum = BranchAndBoundSolver().solve(held, nullptr).info.objective;
  held.hold_lane = true;
  const MpcSolution a = BranchAndBoundSolver().solve(held, nullptr);
  ASSERT_EQ(a.info.status, SolveStatus::kOptimal);
  EXPECT_GE(a.info.objective, free_optimum);
  for (int u : a.u_l) EXPECT_EQ(u, 0);
  BigMLayout layout;
  const Miqp miqp = build_big_m_miqp(held, &layout);
  for (int k = 0; k < held.params.horizon_steps; ++k) {
    EXPECT_EQ(miqp.var_lower[layout.lane_command(k)], held.previous_lane_command) << "k " << k;
    EXPECT_EQ(miqp.var_upper[layout.lane_command(k)], held.previous_lane_command) << "k " << k;
  }
  // A held problem rejects a lane change as inadmissible.
  std::vector<int> change(a.u_l.size(), 1);
  EXPECT_FALSE(evaluate_fixed_controls(held, a.u_a, change).admissible);
  EXPECT_TRUE(evaluate_fixed_controls(held, a.u_a, a.u_l).admissible);
}

TEST(planner_lane_change_guard, OnlyALaneChangeStartingOnTheSlackCounts) {
  MpcProblem pb;
  pb.previous_lane_command = 0;
  MpcSolution sol;
  sol.info.status = SolveStatus::kOptimal;
  sol.u_l = {1, 1, 1};
  sol.slacks.collision = {0.0, 0.0};
  EXPECT_FALSE(starts_lane_change_on_slack(pb, sol, {}));  // no slack
  sol.slacks.collision = {0.0, 0.5};                       // any neighbour's
  EXPECT_TRUE(starts_lane_change_on_slack(pb, sol, {}));
  sol.u_l = {0, 1, 1};  // a change later in the horizon: decided at a later step
  EXPECT_FALSE(starts_lane_change_on_slack(pb, sol, {}));
  sol.u_l = {1, 1, 1};
  sol.info.status = SolveStatus::kInfeasible;
  EXPECT_FALSE(starts_lane_change_on_slack(pb, sol, {}));
}

TEST(planner_lane_change_guard, HoldLaneSurvivesTheInstanceFile) {
  MpcProblem pb = recorded();
  pb.hold_lane = true;
  const MiqpInstance back = instance_from_json(instance_to_json(make_instance(pb)));
  ASSERT_TRUE(back.mpc.has_value());
  EXPECT_TRUE(back.mpc->hold_lane);
  EXPECT_FALSE(instance_from_json(instance_to_json(make_instance(recorded()))).mpc->hold_lane);
}

}  // namespace
}  // namespace gnep::planner
