#include "gnep/planner/gnep_planner.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace gnep::planner {
namespace {

VehicleObservation cav(const std::string& id, double s, double l, double v, double pref) {
  VehicleObservation o;
  o.id = id;
  o.s_m = s;
  o.l_lane = l;
  o.speed_mps = v;
  o.is_cav = true;
  o.speed_preference_mps = pref;
  return o;
}

std::vector<VehicleObservation> paper_start() {
  std::vector<VehicleObservation> v = {cav("cav1", 0, 0, 0, 17), cav("cav2", 15, 0, 0, 14),
                                       cav("cav3", 30, 0, 0, 11), cav("cav4", 45, 0, 0, 8)};
  VehicleObservation iv;
  iv.id = "iv";
  iv.s_m = 200;
  iv.speed_mps = 5;
  v.push_back(iv);
  return v;
}

TEST(planner_gnep_planner, PlansEveryCavWithAFullIntention) {
  GnepPlanner planner;
  const PlanningStepResult r = planner.plan(0.0, paper_start());
  ASSERT_EQ(r.plans.size(), 4u);
  const int T = planner.options().mpc.horizon_steps;
  for (const CavPlan& p : r.plans) {
    EXPECT_EQ(p.solve.status, SolveStatus::Optimal) << p.id;
    EXPECT_FALSE(p.fallback);
    ASSERT_EQ(p.intention.states.size(), static_cast<size_t>(T) + 1);
    ASSERT_EQ(p.intention.controls.size(), static_cast<size_t>(T));
    EXPECT_EQ(p.u_a_mps2, p.intention.controls[0](kUa));
    EXPECT_GT(p.u_a_mps2, 0.0) << p.id;  // everyone starts from rest
  }
  EXPECT_TRUE(r.nash_gap.computed);
  EXPECT_EQ(r.nash_gap.per_cav.size(), 4u);
}

TEST(planner_gnep_planner, NashGapVanishesAgainstTheSameIntentions) {
  // The last CAV to plan saw every final intention: re-solving it changes
  // nothing. With vehicles far apart nobody constrains anybody: all zero.
  GnepPlanner planner;
  std::vector<VehicleObservation> v = paper_start();
  for (int n = 0; n < 5; ++n) {
    const PlanningStepResult r = planner.plan(0.1 * n, v);
    EXPECT_LT(r.nash_gap.per_cav.back(), 1e-6 * std::max(1.0, r.plans.back().solve.objective));
    for (auto& x : v)
      if (x.is_cav) {
        const auto& p = *std::find_if(r.plans.begin(), r.plans.end(), [&](auto& q) { return q.id == x.id; });
        x = advance_ideal(x, p, planner.options().mpc.model, 0.1);
      }
  }
  GnepPlanner apart;
  const std::vector<VehicleObservation> far = {cav("a", 0, 0, 10, 10), cav("b", 500, 1, 10, 12),
                                               cav("c", 1000, 0, 5, 8)};
  const PlanningStepResult r = apart.plan(0.0, far);
  EXPECT_LT(r.nash_gap.max, 1e-9);
}

TEST(planner_gnep_planner, LatencyHidesThisStepsPosts) {
  GnepOptions o;
  o.channel.latency_steps = 1;
  GnepPlanner planner(o);
  planner.plan(0.0, paper_start());
  EXPECT_FALSE(planner.board().latest("cav2", "cav1", 0).has_value());
  EXPECT_TRUE(planner.board().latest("cav2", "cav1", 1).has_value());
}

TEST(planner_gnep_planner, IteratedBestResponseRunsRoundsUntilTheGapCloses) {
  GnepOptions o;
  o.best_response_iterations = 4;
  GnepPlanner planner(o);
  const PlanningStepResult r = planner.plan(0.0, paper_start());
  EXPECT_GE(r.nash_gap.rounds, 1);
  EXPECT_LE(r.nash_gap.rounds, 4);
  if (r.nash_gap.rounds < 4) {
    EXPECT_LE(r.nash_gap.max, o.nash_gap_tolerance);
  }
}

TEST(planner_gnep_planner, RejectsBadInput) {
  GnepPlanner planner;
  std::vector<VehicleObservation> v = paper_start();
  v.push_back(v[0]);
  EXPECT_THROW(planner.plan(0.0, v), std::invalid_argument);
  v = paper_start();
  v[1].speed_preference_mps = 0.0;
  EXPECT_THROW(planner.plan(0.0, v), std::invalid_argument);
}

TEST(planner_gnep_planner, CallbackSeesEverySolve) {
  GnepOptions o;
  int solves = 0;
  o.on_solve = [&](const MpcProblem& pb, const MpcSolution&) {
    ++solves;
    // The other three CAVs always; the IV (200 m) once within range.
    EXPECT_GE(pb.neighbours.size(), 3u);
  };
  GnepPlanner planner(o);
  planner.plan(0.0, paper_start());
  EXPECT_EQ(solves, 4);
}

TEST(planner_gnep_planner, IdealPlantAdvancesWithTheModel) {
  VehicleObservation v = cav("a", 10, 0, 8, 10);
  CavPlan plan;
  plan.u_a_mps2 = 1.0;
  plan.u_l = 1;
  const ModelParams m;
  const VehicleObservation w = advance_ideal(v, plan, m, 0.1);
  const State x = propagate_ideal(m, to_state(v), 1.0, 1.0, 0.1);
  EXPECT_EQ(w.s_m, x(kS));
  EXPECT_EQ(w.l_lane, x(kL));
  EXPECT_EQ(w.lateral_rate_lane_ps, x(kLdot));
  EXPECT_EQ(w.id, "a");
}

}  // namespace
}  // namespace gnep::planner
