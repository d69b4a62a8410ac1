#include "gnep/planner/vehicle_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

namespace gnep::planner {
namespace {

// Classic RK4 on the continuous model (8) under held inputs.
State rk4(const ModelParams& p, State x, const Control& u, double dt, int substeps) {
  const LinearModel c = continuous_model(p);
  auto f = [&](const State& s) -> State { return c.A * s + c.B * u; };
  const double h = dt / substeps;
  for (int i = 0; i < substeps; ++i) {
    const State k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

TEST(planner_vehicle_model, ContinuousMatrixMatchesEquation8) {
  ModelParams p;
  p.tau_s = 0.4;
  p.omega_n_radps = 2.0;
  p.zeta = 0.8;
  p.lateral_gain = 1.0;
  const LinearModel c = continuous_model(p);
  EXPECT_DOUBLE_EQ(c.A(kS, kV), 1.0);
  EXPECT_DOUBLE_EQ(c.A(kV, kA), 1.0);
  EXPECT_DOUBLE_EQ(c.A(kA, kA), -2.5);
  EXPECT_DOUBLE_EQ(c.A(kL, kLdot), 1.0);
  EXPECT_DOUBLE_EQ(c.A(kLdot, kL), -4.0);
  EXPECT_DOUBLE_EQ(c.A(kLdot, kLdot), -3.2);
  EXPECT_DOUBLE_EQ(c.B(kA, kUa), 2.5);
  EXPECT_DOUBLE_EQ(c.B(kLdot, kUl), 4.0);
  EXPECT_EQ((c.A.array() != 0).count(), 6);
  EXPECT_EQ((c.B.array() != 0).count(), 2);
}

// discretize_zoh keeps its last results: each (params, dt) must still get its
// own model, through repeats, changes of any one field and evictions.
TEST(planner_vehicle_model, RepeatedDiscretisationsAnswerTheirOwnParameters) {
  std::vector<std::pair<ModelParams, double>> cases;
  for (int i = 0; i < 12; ++i) {  // more than the memo holds
    ModelParams p;
    if (i % 4 == 1) p.tau_s = 0.3 + 0.05 * i;
    if (i % 4 == 2) p.zeta = 0.7 + 0.1 * i;
    if (i % 4 == 3) p.omega_n_radps = 1.5 + 0.2 * i;
    if (i == 8) p.lateral_gain = 0.9;
    cases.push_back({p, 0.1 * (1 + i % 4)});
  }
  const State x0 = (State() << 3.0, 9.0, 0.4, 0.2, -0.1).finished();
  const Control u(-1.0, 1.0);
  for (int round = 0; round < 3; ++round)
    for (const auto& [p, dt] : cases) {
      const LinearModel d = discretize_zoh(p, dt);
      const State expected = rk4(p, x0, u, dt, 400);
      EXPECT_LT((d.A * x0 + d.B * u - expected).cwiseAbs().maxCoeff(), 1e-9) << "round " << round << " dt " << dt;
    }
}

TEST(planner_vehicle_model, ZeroOrderHoldMatchesRk4) {
  ModelParams p;
  const LinearModel d = discretize_zoh(p, 0.4);
  const State x0 = (State() << 12.0, 8.0, -0.7, 0.3, 0.2).finished();
  const Control u(1.5, 1.0);
  const State zoh = d.A * x0 + d.B * u;
  const State ref = rk4(p, x0, u, 0.4, 400);
  EXPECT_LT((zoh - ref).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(planner_vehicle_model, ZeroOrderHoldOverManyStepsMatchesRk4) {
  ModelParams p;
  p.zeta = 0.7;  // underdamped lateral mode too
  const LinearModel d = discretize_zoh(p, 0.4);
  State x = (State() << 0.0, 3.0, 0.0, 0.0, 0.0).finished(), y = x;
  for (int k = 0; k < 25; ++k) {
    const Control u(std::sin(0.3 * k), k < 10 ? 1.0 : 0.0);
    x = d.A * x + d.B * u;
    y = rk4(p, y, u, 0.4, 200);
  }
  EXPECT_LT((x - y).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(planner_vehicle_model, SteadyStatesAreTheCommandedLaneAndAcceleration) {
  ModelParams p;
  const LinearModel d = discretize_zoh(p, 0.4);
  State x = State::Zero();
  for (int k = 0; k < 200; ++k) x = d.A * x + d.B * Control(1.0, 1.0);
  EXPECT_NEAR(x(kA), 1.0, 1e-9);
  EXPECT_NEAR(x(kL), 1.0, 1e-9);
  EXPECT_NEAR(x(kLdot), 0.0, 1e-9);
}

TEST(planner_vehicle_model, IdealPlantComposesExactly) {
  // Four 0.1 s ideal-plant steps equal one 0.4 s ZOH step.
  ModelParams p;
  const State x0 = (State() << 5.0, 10.0, 0.5, 0.0, 0.0).finished();
  State x = x0;
  for (int i = 0; i < 4; ++i) x = propagate_ideal(p, x, -1.0, 1.0, 0.1);
  const LinearModel d = discretize_zoh(p, 0.4);
  EXPECT_LT((x - (d.A * x0 + d.B * Control(-1.0, 1.0))).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace gnep::planner
