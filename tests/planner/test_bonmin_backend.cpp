#include "gnep/planner/bonmin_backend.h"

#include <gtest/gtest.h>

#include <random>

#include "gnep/planner/branch_and_bound.h"
#include "gnep/planner/chance_constraints.h"
#include "gnep/planner/instance_generator.h"
#include "gnep/planner/miqp_io.h"
#include "hand_miqp.h"

namespace gnep::planner {
namespace {

TEST(planner_bonmin_backend, SolvesAHandMiqp) {
  // Optimum 0.25 at (0, 3, 0) (hand_miqp.h).
  const MiqpResult res = solve_with_bonmin(testing::hand_miqp());
  ASSERT_EQ(res.info.status, SolveStatus::kOptimal) << res.info.message;
  EXPECT_NEAR(res.info.objective, 0.25, 1e-7);
  EXPECT_NEAR(res.x[1], 3.0, 1e-9);
}

TEST(planner_bonmin_backend, AgreesWithBranchAndBoundOnAnMpc) {
  std::mt19937_64 rng(4);
  MpcParams p;
  p.horizon_steps = 4;
  RandomInstanceOptions o;
  o.num_neighbours = 2;
  MpcProblem pb = random_scenario_problem(rng, p, o);
  while (lateral_decision_margin(pb) < 1e-4) pb = random_scenario_problem(rng, p, o);
  const MiqpResult b = solve_with_bonmin(build_big_m_miqp(pb));
  const MpcSolution a = BranchAndBoundSolver().solve(pb);
  ASSERT_EQ(b.info.status, SolveStatus::kOptimal) << b.info.message;
  EXPECT_NEAR(a.info.objective, b.info.objective, 1e-6 * std::max(1.0, a.info.objective));
}

TEST(planner_bonmin_backend, AgreesWithBranchAndBoundWithAnExtraGap) {
  // The chance-constraint tightening (16) on every neighbour, in an instance
  // where it changes the optimum.
  std::mt19937_64 rng(4);
  MpcParams p;
  p.horizon_steps = 4;
  RandomInstanceOptions o;
  o.num_neighbours = 2;
  ChanceConstraintParams c;
  const PredictionErrorModel m{1.0, 1.0, 0.0};
  MpcProblem pb;
  MpcSolution a;
  for (int tries = 0; tries < 200; ++tries) {
    const MpcProblem plain = random_scenario_problem(rng, p, o);
    if (lateral_decision_margin(plain) < 1e-4) continue;
    pb = plain;
    for (auto& nb : pb.neighbours) nb.extra_gap_behind_m = nb.extra_gap_ahead_m = chance_constraint_gaps(c, m, p);
    a = BranchAndBoundSolver().solve(pb);
    const double without = BranchAndBoundSolver().solve(plain).info.objective;
    if (a.info.objective > without + 1e-3 * std::max(1.0, without)) break;
  }
  const MiqpResult b = solve_with_bonmin(build_big_m_miqp(pb));
  ASSERT_EQ(b.info.status, SolveStatus::kOptimal) << b.info.message;
  ASSERT_EQ(a.info.status, SolveStatus::kOptimal);
  EXPECT_NEAR(a.info.objective, b.info.objective, 1e-6 * std::max(1.0, a.info.objective));
}

TEST(planner_bonmin_backend, ReportsTheBoundItProvedNotItsObjective) {
  // A recorded instance (sub-scenario run, root relaxation integral): Bonmin
  // 1.8.9's Bab::bestBound() hands back the objective when the search ends
  // optimal. The bound its tree proved comes from relaxations solved with
  // bound_relax_factor 1e-8, so it lies strictly below the polished optimum,
  // and it must be a valid lower bound on the enumerated reference.
  const MiqpInstance inst = read_instance(GNEP_SOURCE_DIR "/tests/planner/data/run_003.json");
  ASSERT_TRUE(inst.reference_objective.has_value());
  const MiqpResult b = solve_with_bonmin(inst.miqp);
  ASSERT_EQ(b.info.status, SolveStatus::kOptimal) << b.info.message;
  const double ref = *inst.reference_objective;
  EXPECT_NEAR(b.info.objective, ref, 1e-6 * std::max(1.0, ref));
  EXPECT_LT(b.info.bound, b.info.objective);
  EXPECT_LE(b.info.bound, ref + 1e-9 * std::max(1.0, ref));
  EXPECT_NEAR(b.info.gap, (b.info.objective - b.info.bound) / std::max(1.0, b.info.objective), 1e-12);
}

TEST(planner_bonmin_backend, ReportsInfeasibility) {
  Miqp m;
  m.add_variable("y", VariableType::kBinary, 0, 1);
  m.hessian = {{0, 0, 1.0}};
  m.linear = {0.0};
  const int r = m.add_row("y>=2", 2.0, kInf);
  m.rows = {{r, 0, 1.0}};
  EXPECT_EQ(solve_with_bonmin(m).info.status, SolveStatus::kInfeasible);
}

}  // namespace
}  // namespace gnep::planner
