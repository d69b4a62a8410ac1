#include "gnep/planner/instance_generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace gnep::planner {
namespace {

// The count of admissible lane sequences, by its definition: every command
// sequence filtered by lane_sequence_admissible.
int admissible_count(const MpcProblem& pb) {
  const int T = pb.params.horizon_steps, n = pb.params.num_lanes;
  int count = 0;
  std::vector<int> u(T, 0);
  for (;;) {
    count += lane_sequence_admissible(pb, u);
    int i = 0;
    while (i < T && ++u[i] == n) u[i++] = 0;
    if (i == T) return count;
  }
}

TEST(planner_instance_generator, TheSameSeedGivesTheSameInstance) {
  std::mt19937_64 a(3), b(3), c(4);
  const MpcProblem x = random_scenario_problem(a, MpcParams{});
  const MpcProblem y = random_scenario_problem(b, MpcParams{});
  const MpcProblem z = random_scenario_problem(c, MpcParams{});
  EXPECT_EQ(x.x0, y.x0);
  ASSERT_EQ(x.neighbours.size(), y.neighbours.size());
  for (size_t j = 0; j < x.neighbours.size(); ++j) {
    EXPECT_EQ(x.neighbours[j].s_m, y.neighbours[j].s_m);
    EXPECT_EQ(x.neighbours[j].l_lane, y.neighbours[j].l_lane);
  }
  EXPECT_NE(x.x0, z.x0);
}

TEST(planner_instance_generator, InstancesAreValidAndInThePapersSetting) {
  std::mt19937_64 rng(5);
  std::set<double> preferences;
  int changing = 0, others = 0;
  for (int i = 0; i < 200; ++i) {
    MpcParams p;
    p.horizon_steps = 1 + i % 25;
    RandomInstanceOptions o;
    o.num_neighbours = i % 6;
    const MpcProblem pb = random_scenario_problem(rng, p, o);
    EXPECT_NO_THROW(validate(pb)) << "instance " << i;
    EXPECT_EQ(pb.params.horizon_steps, p.horizon_steps);
    ASSERT_EQ(static_cast<int>(pb.neighbours.size()), o.num_neighbours);
    EXPECT_GE(pb.x0(kV), 0.0);
    EXPECT_LE(pb.x0(kV), 17.0);
    preferences.insert(pb.v_ref_mps);
    EXPECT_DOUBLE_EQ(pb.s_ref_m, default_terminal_reference(pb.x0, pb.v_ref_mps, pb.params));
    for (size_t j = 0; j < pb.neighbours.size(); ++j) {
      const NeighbourTrajectory& nb = pb.neighbours[j];
      ASSERT_EQ(nb.s_m.size(), static_cast<size_t>(p.horizon_steps) + 1);
      for (size_t k = 1; k < nb.s_m.size(); ++k) {
        EXPECT_GE(nb.s_m[k], nb.s_m[k - 1]) << "a neighbour reversing";
        EXPECT_LE(nb.s_m[k] - nb.s_m[k - 1], 17.0 * p.dt_s + 1e-9) << "a neighbour above 17 m/s";
      }
      if (j == 0) {  // the impeding vehicle: ahead on the right lane at 5 m/s
        EXPECT_GT(nb.s_m[0], pb.x0(kS));
        for (double l : nb.l_lane) EXPECT_NEAR(l, 0.0, 1e-12);
        EXPECT_NEAR(nb.s_m.back() - nb.s_m[0], 5.0 * p.dt_s * p.horizon_steps, 1e-9);
      } else {
        ++others;
        changing += std::abs(nb.l_lane.back() - nb.l_lane.front()) > 1e-6;
      }
    }
  }
  EXPECT_EQ(preferences, (std::set<double>{8.0, 11.0, 14.0, 17.0}));
  // Some neighbours change lanes, most do not (probability 0.3).
  EXPECT_GT(changing, 0);
  EXPECT_LT(changing, others);
}

TEST(planner_instance_generator, TheLeafCountIsTheSequenceCountTimesTwoPerOverlap) {
  std::mt19937_64 rng(6);
  for (int i = 0; i < 20; ++i) {
    MpcParams p;
    p.horizon_steps = 2 + i % 6;
    RandomInstanceOptions none;
    none.num_neighbours = 0;
    const MpcProblem alone = random_scenario_problem(rng, p, none);
    // No neighbour: one leaf per admissible sequence.
    EXPECT_EQ(enumeration_leaf_count(alone), admissible_count(alone)) << "instance " << i;
    // One neighbour beside the ego for the whole horizon, in the lane it holds:
    // every step k = 1..T of every sequence that stays overlaps it.
    MpcProblem beside = alone;
    NeighbourTrajectory nb;
    nb.id = "beside";
    const std::vector<State> x = simulate(alone, std::vector<double>(p.horizon_steps, 0.0),
                                          std::vector<int>(p.horizon_steps, alone.previous_lane_command));
    for (const State& s : x) {
      nb.s_m.push_back(s(kS) + 100.0);
      nb.l_lane.push_back(s(kL));
    }
    beside.neighbours = {nb};
    EXPECT_GE(enumeration_leaf_count(beside), std::pow(2.0, p.horizon_steps)) << "instance " << i;
  }
}

TEST(planner_instance_generator, TheLateralMarginIsTheDistanceToTheNearestDecision) {
  MpcProblem pb;
  pb.params.horizon_steps = 1;
  pb.previous_lane_command = 0;
  // Settled in lane 0: with one step, (9) is decided for u = 0 and u = 1 at
  // l_0; the nearest bound is (9a) for u = 1: 1 + delta_l - (1 + l_0 - 0).
  for (double l0 : {0.0, 0.03, -0.05}) {
    pb.x0 << 0.0, 10.0, 0.0, l0, 0.0;
    const double delta = pb.params.lane_tolerance;
    EXPECT_NEAR(lateral_decision_margin(pb), std::abs(delta - l0), 1e-12) << "l0 " << l0;
  }
  // A neighbour whose band edge passes within 0.01 lane of the ego's l_1.
  pb.x0 << 0.0, 10.0, 0.0, 0.0, 0.0;
  NeighbourTrajectory nb;
  nb.id = "edge";
  nb.s_m = {50.0, 54.0};
  nb.l_lane = {0.0, 0.0};
  pb.neighbours = {nb};
  const double band = obstacle_geometry(pb, 0).half_band_lane;
  pb.neighbours[0].l_lane[1] = band + 0.01;
  // l_1 is 0 for u = 0 (at rest in lane 0), so its distance to the edge is 0.01;
  // for u = 1 the lane moves towards the neighbour within one step.
  EXPECT_LE(lateral_decision_margin(pb), 0.01 + 1e-12);
}

TEST(planner_instance_generator, TruncatingTheHorizonCutsTrajectoriesAndMovesTheTerminalReference) {
  std::mt19937_64 rng(7);
  MpcProblem pb = random_scenario_problem(rng, MpcParams{});
  pb.neighbours[0].extra_gap_behind_m.assign(pb.params.horizon_steps + 1, 0.5);
  for (int T : {1, 5, 19}) {
    const MpcProblem t = truncate_horizon(pb, T);
    EXPECT_EQ(t.params.horizon_steps, T);
    EXPECT_NO_THROW(validate(t)) << "T " << T;
    ASSERT_EQ(t.neighbours.size(), pb.neighbours.size());
    for (size_t j = 0; j < pb.neighbours.size(); ++j) {
      const auto& a = pb.neighbours[j];
      const auto& b = t.neighbours[j];
      EXPECT_EQ(b.s_m, std::vector<double>(a.s_m.begin(), a.s_m.begin() + T + 1));
      EXPECT_EQ(b.l_lane, std::vector<double>(a.l_lane.begin(), a.l_lane.begin() + T + 1));
      EXPECT_EQ(b.extra_gap_behind_m.size(), a.extra_gap_behind_m.empty() ? 0u : T + 1u);
      EXPECT_TRUE(b.extra_gap_ahead_m.empty());
    }
    EXPECT_EQ(t.x0, pb.x0);
    EXPECT_DOUBLE_EQ(t.s_ref_m, default_terminal_reference(t.x0, t.v_ref_mps, t.params));
    EXPECT_LT(t.s_ref_m, pb.s_ref_m + 1e-9) << "a shorter horizon reaches less far";
  }
}

TEST(planner_instance_generator, ThePaperScenarioRunsOneResultPerStepAndKeepsItsGaps) {
  PaperScenarioOptions o;
  o.duration_s = 1.0;  // ten plant steps: the loop, not the study
  const PaperScenarioRun run = run_paper_scenario(o);
  ASSERT_EQ(run.steps.size(), 10u);
  for (const PlanningStepResult& r : run.steps) EXPECT_EQ(r.plans.size(), 4u);
  // From rest the ego (CAV 1, rearmost at s = 0) moves forward, less than 17 m/s allows.
  EXPECT_GT(run.ego_final_s_m, 0.0);
  EXPECT_LT(run.ego_final_s_m, 17.0 * o.duration_s);
  // No collision: the bumper-to-bumper gap of every overlapping pair stays open.
  EXPECT_GT(run.min_gap_m, 0.0);
  EXPECT_LT(run.min_gap_m, o.iv_start_m) << "no laterally overlapping pair was measured";
}

}  // namespace
}  // namespace gnep::planner
