// What the two NMPC backends share: the time shift of a previous solution,
// the rollout through the prediction model, the cost (18a).
#include "nmpc_backend.h"

#include <vector>

#include <gtest/gtest.h>

namespace gnep::tracker::nmpc_detail {
namespace {

TEST(TrackerNmpcBackend, ShiftInterpolatesAndHoldsTheLastBlock) {
  // Three blocks of two values, stride 3 (one value in between untouched).
  const std::vector<double> source = {1, 10, -1, 2, 20, -1, 4, 40, -1};
  std::vector<double> target(source.size(), 0.0);
  shift_blocks(source.data(), target.data(), 0, 3, 2, 3, 0.0);
  EXPECT_EQ(target, (std::vector<double>{1, 10, 0, 2, 20, 0, 4, 40, 0}));
  shift_blocks(source.data(), target.data(), 0, 3, 2, 3, 0.5);
  EXPECT_EQ(target, (std::vector<double>{1.5, 15, 0, 3, 30, 0, 4, 40, 0}));
  shift_blocks(source.data(), target.data(), 0, 3, 2, 3, 5.0);
  EXPECT_EQ(target, (std::vector<double>{4, 40, 0, 4, 40, 0, 4, 40, 0}));
}

TEST(TrackerNmpcBackend, RollOutChainsTheModelsSteps) {
  NmpcOptions options;
  options.horizon_steps = 3;
  const StateVector x0 = (StateVector() << 1.0, 2.0, 0.1, 12.0, 0.05).finished();
  const std::vector<double> u = {0.5, 0.1, -1.0, -0.2, 0.0, 0.3};
  std::vector<StateVector> states;
  roll_out(options, x0, u.data(), states);
  ASSERT_EQ(states.size(), 4u);
  StateVector x = x0;
  for (int i = 0; i < 3; ++i) {
    x = euler_step(x, ControlVector(u[2 * i], u[2 * i + 1]), 0.5 * options.wheelbase_m, lookahead_time_s(options),
                   options.step_s);
    EXPECT_EQ(states[i + 1], x);
  }
  EXPECT_EQ(states[0], x0);
}

// (18a): zero on the reference with zero controls and slacks; each term
// weighted as stated, the last state by the terminal weight.
TEST(TrackerNmpcBackend, TrackingCostWeighsEachTerm) {
  NmpcOptions options;
  options.horizon_steps = 2;
  std::vector<StateVector> states(3, StateVector::Zero());
  const std::vector<StateVector> targets = states;
  std::vector<double> u(4, 0.0);
  EXPECT_EQ(tracking_cost(options, states, u.data(), targets, 0.0, 0.0), 0.0);
  states[1](kY) = 1.0;  // stage weight on y
  states[2](kY) = 1.0;  // terminal weight on y
  u[3] = 2.0;           // steering rate of u_1
  const NmpcWeights& w = options.weights;
  const double expected =
      w.state(kY) + w.terminal(kY) + 4.0 * w.control(1) + w.steering_slack * 0.01 + w.acceleration_slack * 0.04;
  EXPECT_NEAR(tracking_cost(options, states, u.data(), targets, 0.1, 0.2), expected, 1e-9);
}

}  // namespace
}  // namespace gnep::tracker::nmpc_detail
