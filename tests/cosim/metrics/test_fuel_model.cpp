#include "gnep/cosim/metrics/fuel_model.h"

#include <gtest/gtest.h>

namespace gnep::cosim {
namespace {

FuelModelParams round_params() {
  FuelModelParams p;  // round numbers so the hand computation is easy to follow
  p.beta_per_m = 0.001;
  p.rolling_resistance = 0.01;
  p.gravity_mps2 = 10.0;
  p.u_max_mps2 = 3.0;
  return p;
}

TEST(FuelModel, TractiveAccelerationAddsDragAndRolling) {
  // u_t = a + beta v^2 + C_rr g = 0.5 + 0.001 * 100 + 0.01 * 10 = 0.7
  EXPECT_DOUBLE_EQ(tractive_acceleration(round_params(), 10.0, 0.5), 0.7);
}

TEST(FuelModel, RateMatchesHandComputationWhileTractionIsPositive) {
  // p0 + p1 u_t v = 0.371 + 0.127 * 0.7 * 10 = 1.26
  EXPECT_NEAR(fuel_rate_g_per_s(round_params(), 10.0, 0.5), 1.26, 1e-12);
}

TEST(FuelModel, IdlingAtRestBurnsOnlyP0) {
  // v = 0: u_t = C_rr g > 0, so the vehicle is in T1 and burns p0.
  EXPECT_DOUBLE_EQ(fuel_rate_g_per_s(round_params(), 0.0, 0.0), 0.371);
}

TEST(FuelModel, BrakingIsFuelCutOff) {
  // u_t = -2 + 0.1 + 0.1 < 0: outside T1.
  EXPECT_DOUBLE_EQ(fuel_rate_g_per_s(round_params(), 10.0, -2.0), 0.0);
}

TEST(FuelModel, DemandAboveUmaxIsSaturated) {
  // u_t = 5 + 0.1 + 0.1 = 5.2 > u_max = 3: rate p0 + p1 * 3 * 10.
  EXPECT_NEAR(fuel_rate_g_per_s(round_params(), 10.0, 5.0), 0.371 + 0.127 * 3.0 * 10.0, 1e-12);
}

TEST(FuelModel, IntegratorSumsRateTimesStep) {
  // 2 s cruising at 10 m/s (u_t = 0.2, rate 0.371 + 0.254 = 0.625 g/s),
  // then 1 s braking (0 g/s): 1.25 g by hand.
  FuelIntegrator integrator(round_params());
  for (int i = 0; i < 20; ++i) integrator.add_sample(10.0, 0.0, 0.1);
  for (int i = 0; i < 10; ++i) integrator.add_sample(10.0, -3.0, 0.1);
  EXPECT_NEAR(integrator.total_g(), 1.25, 1e-12);
}

TEST(FuelModel, DefaultsAreThePapersP0AndP1) {
  const FuelModelParams p;
  EXPECT_DOUBLE_EQ(p.p0_g_per_s, 0.371);
  EXPECT_DOUBLE_EQ(p.p1_g_s2_per_m2, 0.127);
}

}  // namespace
}  // namespace gnep::cosim
