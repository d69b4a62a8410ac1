#include "gnep/planner/enumeration_oracle.h"

#include <gtest/gtest.h>

#include "hand_miqp.h"

namespace gnep::planner {
namespace {

using testing::hand_miqp;

TEST(planner_enumeration_oracle, SolvesHandCase) {
  // z = 0: y = 3 forces x <= 0 -> (0, 3): 0.09 + 0.16 = 0.25; y = 2, x = 0.3: 0.36.
  // z = 1: y = 3, x = 0.3: 0.16 + 1. Optimum 0.25.
  const MiqpResult r = solve_by_enumeration(hand_miqp());
  ASSERT_EQ(r.info.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.info.objective, 0.25, 1e-12);
  EXPECT_NEAR(r.x[0], 0.0, 1e-9);
  EXPECT_EQ(r.x[1], 3.0);
  EXPECT_EQ(r.x[2], 0.0);
  EXPECT_EQ(r.info.nodes, 10);  // 5 values of y times 2 of z, all feasible
}

TEST(planner_enumeration_oracle, ProvesInfeasibility) {
  Miqp m = hand_miqp();
  const int r = m.add_row("impossible", 20.0, kInf);  // x + y >= 20 with x <= 10, y <= 4
  m.rows.push_back({r, 0, 1.0});
  m.rows.push_back({r, 1, 1.0});
  EXPECT_EQ(solve_by_enumeration(m).info.status, SolveStatus::kInfeasible);
}

TEST(planner_enumeration_oracle, ReportsTheLeafLimit) {
  SolverOptions s;
  s.node_limit = 3;
  const MiqpResult r = solve_by_enumeration(hand_miqp(), s);
  EXPECT_EQ(r.info.status, SolveStatus::kNodeLimitWithIncumbent);
  EXPECT_EQ(r.info.nodes, 3);
}

TEST(planner_enumeration_oracle, OneLeafOnItsOwnGivesThatLeafsOptimum) {
  const Miqp m = hand_miqp();
  const FixedIntegerQp leaf(m);
  // y = 3, z = 0: x <= 0 binds: (0 - 0.3)^2 + (3 - 2.6)^2 = 0.25.
  MiqpResult r = leaf.solve({99.0, 3.0, 0.0});  // the continuous entry is ignored
  ASSERT_EQ(r.info.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.info.objective, 0.25, 1e-12);
  EXPECT_NEAR(r.x[0], 0.0, 1e-9);
  // y = 2, z = 1: x = 0.3 is free: 0.36 + 1.
  r = leaf.solve({0.0, 2.0, 1.0});
  ASSERT_EQ(r.info.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.info.objective, 1.36, 1e-12);
  EXPECT_EQ(leaf.solve({0.0, 2.0}).info.status, SolveStatus::kInvalidProblem);
}

TEST(planner_enumeration_oracle, ALeafThatBreaksARowOfIntegersAloneIsInfeasible) {
  Miqp m = hand_miqp();
  const int r = m.add_row("y_plus_z", -kInf, 3.0);  // y + z <= 3: no continuous term
  m.rows.push_back({r, 1, 1.0});
  m.rows.push_back({r, 2, 1.0});
  const FixedIntegerQp leaf(m);
  EXPECT_EQ(leaf.solve({0.0, 3.0, 1.0}).info.status, SolveStatus::kInfeasible);
  EXPECT_EQ(leaf.solve({0.0, 3.0, 0.0}).info.status, SolveStatus::kOptimal);
}

}  // namespace
}  // namespace gnep::planner
