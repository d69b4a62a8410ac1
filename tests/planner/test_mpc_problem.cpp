#include "gnep/planner/mpc_problem.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

namespace gnep::planner {
namespace {

MpcProblem cruising(int T) {
  MpcProblem pb;
  pb.params.horizon_steps = T;
  pb.x0 = (State() << 0.0, 10.0, 0.0, 0.0, 0.0).finished();
  pb.v_ref_mps = 10.0;
  pb.s_ref_m = default_terminal_reference(pb.x0, 10.0, pb.params);
  return pb;
}

TEST(planner_mpc_problem, CruisingAtTheReferenceCostsNothing) {
  const MpcProblem pb = cruising(4);
  EXPECT_DOUBLE_EQ(pb.s_ref_m, 16.0);
  const auto ev = evaluate_fixed_controls(pb, std::vector<double>(4, 0.0), std::vector<int>(4, 0));
  ASSERT_TRUE(ev.admissible);
  EXPECT_NEAR(ev.cost, 0.0, 1e-18);
}

TEST(planner_mpc_problem, TrackingCostByHand) {
  // One step, u_a = 1, u_l = 0 from rest: cost = q1 (0-2)^2 + q2 (0 + 1) + terminal terms.
  MpcProblem pb = cruising(1);
  pb.x0(kV) = 0.0;
  pb.v_ref_mps = 2.0;
  pb.s_ref_m = 0.0;
  const std::vector<State> x = simulate(pb, {1.0}, {0});
  const CostWeights& q = pb.params.weights;
  const double expected = q.speed * 4.0 + q.accel * 1.0 + q.terminal_position * x[1](kS) * x[1](kS) +
                          q.terminal_speed * (x[1](kV) - 2.0) * (x[1](kV) - 2.0) +
                          q.terminal_accel * x[1](kA) * x[1](kA);
  EXPECT_NEAR(tracking_cost(pb, x, {1.0}, {0}), expected, 1e-12);
}

TEST(planner_mpc_problem, AdmissibleLaneChangeNeedsASettledVehicle) {
  MpcProblem pb = cruising(6);
  EXPECT_TRUE(lane_sequence_admissible(pb, {1, 1, 1, 1, 1, 1}));   // change now
  EXPECT_FALSE(lane_sequence_admissible(pb, {1, 0, 0, 0, 0, 0}));  // and back at once: (9b)
  EXPECT_FALSE(lane_sequence_admissible(pb, {0, 2, 0, 0, 0, 0}));  // no lane 2
  // Back once settled within delta_l of lane 1, and not one step earlier:
  // the first step k with l_k >= 1 - delta_l under the model (the identified
  // defaults take 10 steps; the step count is read off the model here).
  pb.params.horizon_steps = 16;
  const std::vector<State> x = simulate(pb, std::vector<double>(16, 0.0), std::vector<int>(16, 1));
  int settled = 1;
  while (settled < 15 && x[settled](kL) < 1.0 - pb.params.lane_tolerance) ++settled;
  ASSERT_LT(settled, 15);
  auto back_at = [](int k) {
    std::vector<int> u(16, 1);
    std::fill(u.begin() + k, u.end(), 0);
    return u;
  };
  EXPECT_TRUE(lane_sequence_admissible(pb, back_at(settled)));
  EXPECT_FALSE(lane_sequence_admissible(pb, back_at(settled - 1)));
  pb.x0(kL) = 0.5;  // mid-change towards lane 0: no new change yet
  EXPECT_FALSE(lane_sequence_admissible(pb, std::vector<int>(16, 1)));
}

TEST(planner_mpc_problem, LaneChangeBelowMinimumSpeedNeedsSlack) {
  MpcProblem pb = cruising(3);
  pb.x0(kV) = 1.0;
  pb.v_ref_mps = 1.0;
  pb.s_ref_m = default_terminal_reference(pb.x0, 1.0, pb.params);
  const auto ev = evaluate_fixed_controls(pb, {0.0, 0.0, 0.0}, {1, 1, 1});
  ASSERT_TRUE(ev.admissible);
  const MpcParams& p = pb.params;
  EXPECT_NEAR(ev.slacks.lane_speed, p.lane_change_min_speed_mps * (1 - p.lane_change_speed_tolerance) - 1.0, 1e-12);
}

TEST(planner_mpc_problem, CollisionSlackIsTheSmallerIntrusion) {
  MpcProblem pb = cruising(2);
  NeighbourTrajectory nb;
  nb.id = "lead";
  // 10 m ahead at 10 m/s, same lane: needs L + d = 5 + 3 = 8 m, has 10 m.
  nb.s_m = {10.0, 14.0, 18.0};
  nb.l_lane = {0.0, 0.0, 0.0};
  pb.neighbours.push_back(nb);
  auto ev = evaluate_fixed_controls(pb, {0.0, 0.0}, {0, 0});
  ASSERT_EQ(ev.slacks.collision.size(), 1u);
  EXPECT_DOUBLE_EQ(ev.slacks.collision[0], 0.0);
  pb.neighbours[0].s_m = {7.0, 11.0, 14.0};  // 7 m then 6 m: intrusions 1 m and 2 m
  ev = evaluate_fixed_controls(pb, {0.0, 0.0}, {0, 0});
  EXPECT_NEAR(ev.slacks.collision[0], 2.0, 1e-12);
  pb.neighbours[0].l_lane = {1.0, 1.0, 1.0};  // other lane: no overlap
  ev = evaluate_fixed_controls(pb, {0.0, 0.0}, {0, 0});
  EXPECT_DOUBLE_EQ(ev.slacks.collision[0], 0.0);
}

TEST(planner_mpc_problem, ExtraGapWidensTheCollisionReachOfItsStepAndSide) {
  MpcProblem pb = cruising(2);
  NeighbourTrajectory nb;
  nb.id = "lead";
  nb.s_m = {10.0, 14.0, 18.0};  // 10 m ahead: L + d = 8 m is met with 2 m to spare
  nb.l_lane = {0.0, 0.0, 0.0};
  nb.extra_gap_behind_m = {0.0, 1.5, 2.5};  // (16a): 10 m needs 9.5 m at k = 1 and 10.5 m at k = 2
  pb.neighbours.push_back(nb);
  EXPECT_DOUBLE_EQ(collision_reach(pb, 0, 0, GapSide::kBehind), 8.0);
  EXPECT_DOUBLE_EQ(collision_reach(pb, 0, 1, GapSide::kBehind), 9.5);
  EXPECT_DOUBLE_EQ(collision_reach(pb, 0, 2, GapSide::kBehind), 10.5);
  EXPECT_DOUBLE_EQ(collision_reach(pb, 0, 2, GapSide::kAhead), 8.0);  // the other side is untouched
  const auto ev = evaluate_fixed_controls(pb, {0.0, 0.0}, {0, 0});
  EXPECT_NEAR(ev.slacks.collision[0], 0.5, 1e-12);
  // The same gap on the side the ego is not on changes nothing.
  std::swap(pb.neighbours[0].extra_gap_behind_m, pb.neighbours[0].extra_gap_ahead_m);
  EXPECT_DOUBLE_EQ(collision_reach(pb, 0, 2, GapSide::kBehind), 8.0);
  EXPECT_DOUBLE_EQ(collision_reach(pb, 0, 2, GapSide::kAhead), 10.5);
  EXPECT_DOUBLE_EQ(evaluate_fixed_controls(pb, {0.0, 0.0}, {0, 0}).slacks.collision[0], 0.0);
}

TEST(planner_mpc_problem, ValidateChecksTheExtraGap) {
  MpcProblem pb = cruising(2);
  NeighbourTrajectory nb;
  nb.s_m = {10.0, 14.0, 18.0};
  nb.l_lane = {0.0, 0.0, 0.0};
  nb.extra_gap_behind_m = {0.0, 1.0};  // T+1 = 3 expected
  pb.neighbours.push_back(nb);
  EXPECT_THROW(validate(pb), std::invalid_argument);
  pb.neighbours[0].extra_gap_behind_m = {0.0, 1.0, 2.0};
  pb.neighbours[0].extra_gap_ahead_m = {0.0, -1.0, 0.0};  // would loosen (11c)
  try {
    validate(pb);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("neighbours[0].extra_gap_ahead_m"), std::string::npos);
  }
  pb.neighbours[0].extra_gap_ahead_m = {0.0, 1.0, 2.0};
  EXPECT_NO_THROW(validate(pb));
}

TEST(planner_mpc_problem, ValidateNamesTheField) {
  MpcProblem pb = cruising(3);
  NeighbourTrajectory nb;
  nb.s_m = {1.0};
  nb.l_lane = {0.0};
  pb.neighbours.push_back(nb);
  try {
    validate(pb);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("neighbours[0].s_m"), std::string::npos) << e.what();
  }
}

TEST(planner_mpc_problem, ValidateRejectsValuesOutsideThePhysicalRanges) {
  const double huge = 1e308, nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* field;
    std::function<void(MpcProblem&)> spoil;
  };
  const std::vector<Case> cases = {
      {"params.dt_s", [&](MpcProblem& pb) { pb.params.dt_s = huge; }},
      {"params.lane_width_m", [&](MpcProblem& pb) { pb.params.lane_width_m = 1e-300; }},
      {"params.num_lanes", [&](MpcProblem& pb) { pb.params.num_lanes = 2147483647; }},
      {"params.horizon_steps", [&](MpcProblem& pb) { pb.params.horizon_steps = limits::kMaxHorizonSteps + 1; }},
      {"params.weights.speed", [&](MpcProblem& pb) { pb.params.weights.speed = huge; }},
      {"params.weights.terminal_position", [&](MpcProblem& pb) { pb.params.weights.terminal_position = nan; }},
      {"params.slack_weights.collision", [&](MpcProblem& pb) { pb.params.slack_weights.collision = -1.0; }},
      {"params.model.tau_s", [&](MpcProblem& pb) { pb.params.model.tau_s = huge; }},
      {"params.v_max_mps", [&](MpcProblem& pb) { pb.params.v_max_mps = huge; }},
      {"params.u_a_min_mps2", [&](MpcProblem& pb) { pb.params.u_a_min_mps2 = -huge; }},
      {"params.gap_margin_m", [&](MpcProblem& pb) { pb.params.gap_margin_m = nan; }},
      {"params.reference_lane", [&](MpcProblem& pb) { pb.params.reference_lane = 5.0; }},
      {"v_ref_mps", [&](MpcProblem& pb) { pb.v_ref_mps = huge; }},
      {"s_ref_m", [&](MpcProblem& pb) { pb.s_ref_m = -huge; }},
      {"x0[1] (v)", [&](MpcProblem& pb) { pb.x0(kV) = huge; }},
      {"ego_width_m", [&](MpcProblem& pb) { pb.ego_width_m = huge; }},
      {"neighbours[0].s_m[1]", [&](MpcProblem& pb) { pb.neighbours[0].s_m[1] = huge; }},
      {"neighbours[0].l_lane[2]", [&](MpcProblem& pb) { pb.neighbours[0].l_lane[2] = nan; }},
      {"neighbours[0].length_m", [&](MpcProblem& pb) { pb.neighbours[0].length_m = huge; }},
  };
  for (const Case& c : cases) {
    MpcProblem pb = cruising(2);
    NeighbourTrajectory nb;
    nb.id = "nb";
    nb.length_m = 5.0;
    nb.width_m = 1.8;
    nb.s_m = {10.0, 14.0, 18.0};
    nb.l_lane = {0.0, 0.0, 0.0};
    pb.neighbours.push_back(nb);
    ASSERT_NO_THROW(validate(pb));
    c.spoil(pb);
    try {
      validate(pb);
      ADD_FAILURE() << c.field << " accepted";
    } catch (const ProblemError& e) {
      EXPECT_EQ(e.field(), c.field) << e.what();
    }
  }
}

}  // namespace
}  // namespace gnep::planner
