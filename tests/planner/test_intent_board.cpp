#include "gnep/planner/intent_board.h"

#include <gtest/gtest.h>

namespace gnep::planner {
namespace {

Intention plan_of(const std::string& id, double t, double speed) {
  Intention in;
  in.vehicle_id = id;
  in.plan_time_s = t;
  State x = (State() << 0.0, speed, 0.0, 0.0, 0.0).finished();
  const LinearModel d = discretize_zoh(ModelParams{}, in.dt_s);
  for (int k = 0; k < 5; ++k) {
    in.states.push_back(x);
    in.controls.push_back(Control(0.5, 1.0));
    x = d.A * x + d.B * in.controls.back();
  }
  in.states.push_back(x);
  return in;
}

TEST(planner_intent_board, IdealChannelDeliversAtOnce) {
  IntentBoard board;
  EXPECT_EQ(board.latest("b", "a", 0), nullptr);
  board.post(plan_of("a", 0.0, 10.0), 0, {"b", "c"});
  ASSERT_NE(board.latest("b", "a", 0), nullptr);
  EXPECT_NE(board.latest("c", "a", 0), nullptr);
  EXPECT_EQ(board.latest("a", "b", 0), nullptr);
  board.post(plan_of("a", 0.1, 12.0), 1, {"b"});
  EXPECT_EQ(board.latest("b", "a", 1)->plan_time_s, 0.1);  // the newest
}

TEST(planner_intent_board, PostSkipsItsSenderAndSharesOneCopy) {
  IntentBoard board;
  board.post(plan_of("a", 0.0, 10.0), 0, {"a", "b", "c"});
  EXPECT_EQ(board.latest("a", "a", 0), nullptr);
  EXPECT_EQ(board.packets_sent(), 2);
  const auto to_b = board.latest("b", "a", 0), to_c = board.latest("c", "a", 0);
  ASSERT_NE(to_b, nullptr);
  EXPECT_EQ(to_b.get(), to_c.get());
  EXPECT_EQ(to_b->states.back(), plan_of("a", 0.0, 10.0).states.back());
}

TEST(planner_intent_board, LatencyDelaysDelivery) {
  V2vChannelOptions o;
  o.latency_steps = 2;
  IntentBoard board(o);
  board.post(plan_of("a", 0.0, 10.0), 0, {"b"});
  board.post(plan_of("a", 0.1, 11.0), 1, {"b"});
  EXPECT_EQ(board.latest("b", "a", 1), nullptr);
  EXPECT_EQ(board.latest("b", "a", 2)->plan_time_s, 0.0);
  EXPECT_EQ(board.latest("b", "a", 3)->plan_time_s, 0.1);
}

TEST(planner_intent_board, LossIsSeededAndAtTheGivenRate) {
  V2vChannelOptions o;
  o.loss_probability = 0.3;
  o.seed = 42;
  IntentBoard a(o), b(o);
  int delivered_a = 0;
  for (int step = 0; step < 4000; ++step) {
    a.post(plan_of("x", step * 0.1, 5.0), step, {"r"});
    b.post(plan_of("x", step * 0.1, 5.0), step, {"r"});
    const auto got_a = a.latest("r", "x", step), got_b = b.latest("r", "x", step);
    ASSERT_EQ(got_a != nullptr, got_b != nullptr);
    if (got_a) {
      EXPECT_EQ(got_a->plan_time_s, got_b->plan_time_s);
    }
    delivered_a += got_a && got_a->plan_time_s == step * 0.1;
  }
  EXPECT_NEAR(delivered_a / 4000.0, 0.7, 0.03);
  EXPECT_NEAR(a.packets_lost() / static_cast<double>(a.packets_sent()), 0.3, 0.03);
  o.loss_probability = 1.0;
  IntentBoard dead(o);
  dead.post(plan_of("x", 0.0, 5.0), 0, {"r"});
  EXPECT_EQ(dead.latest("r", "x", 5), nullptr);
}

TEST(planner_intent_board, ShiftedIntentionFollowsThePlanExactly) {
  const Intention in = plan_of("a", 2.0, 8.0);
  const ModelParams model;
  // 0.1 s after the plan was made, samples fall between the plan's own.
  const NeighbourTrajectory nb = shift_intention(in, model, 2.1, 0.4, 5);
  ASSERT_EQ(nb.s_m.size(), 6u);
  for (int k = 0; k < 4; ++k) {
    const State exact = propagate_ideal(model, in.states[k], 0.5, 1.0, 0.1);
    EXPECT_NEAR(nb.s_m[k], exact(kS), 1e-9);
    EXPECT_NEAR(nb.l_lane[k], exact(kL), 1e-9);
  }
  // Past the end of the plan (2 s): constant speed from its last state.
  const State& last = in.states.back();
  EXPECT_NEAR(nb.s_m[5], last(kS) + last(kV) * 0.1, 1e-9);
  EXPECT_EQ(nb.l_lane[5], last(kL));
}

}  // namespace
}  // namespace gnep::planner
