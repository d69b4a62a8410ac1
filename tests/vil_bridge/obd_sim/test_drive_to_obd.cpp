#include "gnep/vil/obd_sim/drive_to_obd.h"

#include <gtest/gtest.h>

#include "gnep/vil/obd/fuel_meter.h"

namespace gnep::vil::obd_sim {
namespace {

// The values of cosim's FuelModelParams defaults, written out by hand.
FuelModelInputs model() {
  FuelModelInputs m;
  m.p0_g_per_s = 0.371;
  m.p1_g_s2_per_m2 = 0.127;
  m.beta_per_m = 0.5 * 1.2 * 0.34 * 2.6 / 1750.0;
  m.rolling_resistance = 0.012;
  m.u_max_mps2 = 4.0;
  m.gravity_mps2 = 9.81;
  return m;
}

TEST(DriveToObd, ModelFuelRateIs17) {
  const FuelModelInputs m = model();
  // v = 15 m/s, a = 0.5: u_t = 0.5 + beta 225 + 0.11772
  const double u_t = 0.5 + m.beta_per_m * 225.0 + 0.012 * 9.81;
  EXPECT_NEAR(model_fuel_rate_g_per_s(15.0, 0.5, m), 0.371 + 0.127 * u_t * 15.0, 1e-12);
  EXPECT_NEAR(model_fuel_rate_g_per_s(0.0, 0.0, m), 0.371, 1e-12);  // standstill: u_t = C_rr g > 0
  EXPECT_EQ(model_fuel_rate_g_per_s(15.0, -1.0, m), 0.0);           // braking
  EXPECT_NEAR(model_fuel_rate_g_per_s(10.0, 9.0, m), 0.371 + 0.127 * 4.0 * 10.0, 1e-12);  // saturated at u_max
}

// The stream makes the meter's (19) give back (17): MAF / 14.64 while
// fuelled, a cut-off while (17) burns nothing above 10 mph, MAF 0 below.
TEST(DriveToObd, StreamMeasuresAs17UnderTheMetersRule) {
  const FuelModelInputs m = model();
  const obd::ObdFuelParams meter;
  const ObdStreamParams stream;
  ASSERT_LT(stream.overrun_load_pct, meter.dfco_load_max_pct - 2 * 100.0 / 255.0);
  ASSERT_GT(stream.fuelled_load_min_pct, meter.dfco_load_max_pct + 2 * 100.0 / 255.0);
  ASSERT_EQ(stream.stoich_afr, meter.stoich_afr);
  struct Case {
    double v, a;
  };
  for (const Case c : {Case{0.0, 0.0}, Case{3.0, 1.0}, Case{15.0, 0.5}, Case{15.0, -1.0}, Case{4.0, -1.0},
                       Case{4.5, -1.0}, Case{17.0, 0.0}, Case{10.0, 9.0}}) {
    const EngineState e = engine_state_from_drive(c.v, c.a, m);
    const bool cut = e.load_pct <= meter.dfco_load_max_pct && e.speed_kmh / 3.6 > meter.dfco_min_speed_mps;
    const double measured = cut ? 0.0 : e.maf_g_per_s / (meter.stoich_afr * e.lambda_commanded);
    EXPECT_NEAR(measured, model_fuel_rate_g_per_s(c.v, c.a, m), 1e-12) << "v " << c.v << " a " << c.a;
  }
  // Overrun above 10 mph shows airflow: only (19) makes it zero.
  EXPECT_GT(engine_state_from_drive(15.0, -1.0, m).maf_g_per_s, 0.0);
  // 4.5 m/s is above 10 mph, but PID 0x0D says 16 km/h: below, so MAF is 0.
  EXPECT_EQ(engine_state_from_drive(4.5, -1.0, m).speed_kmh, 16.0);
  EXPECT_EQ(engine_state_from_drive(4.5, -1.0, m).maf_g_per_s, 0.0);
}

}  // namespace
}  // namespace gnep::vil::obd_sim
