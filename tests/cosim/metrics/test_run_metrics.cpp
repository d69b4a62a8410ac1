#include "gnep/cosim/metrics/run_metrics.h"

#include <gtest/gtest.h>

namespace gnep::cosim {
namespace {

VehicleState vehicle(const std::string& id, double s, double l, double v, double a = 0.0) {
  VehicleState state;
  state.id = id;
  state.role = id == "iv" ? VehicleRole::kImpeding : VehicleRole::kCav;
  state.pose = {s, l};
  state.speed_mps = v;
  state.accel_mps2 = a;
  state.length_m = 5.0;
  state.width_m = 1.8;
  state.sumo_fuel_mg_per_s = 1000.0;  // 1 g/s
  return state;
}

TrafficSnapshot at(double t, std::vector<VehicleState> vehicles) { return {t, std::move(vehicles)}; }

class RunMetricsTest : public ::testing::Test {
 protected:
  RunMetricsTest() : metrics({{"cav1", 10.0, 20.0}}, FuelModelParams{}, 3.2) {}
  RunMetrics metrics;
};

TEST_F(RunMetricsTest, TravelTimeIsInterpolatedAtTheEndPosition) {
  metrics.start(at(0.1, {vehicle("cav1", 0.0, 0.0, 10.0)}));
  metrics.record_step(at(1.1, {vehicle("cav1", 10.0, 0.0, 10.0)}), 1.0, {});
  EXPECT_FALSE(metrics.all_reached_end());
  metrics.record_step(at(2.1, {vehicle("cav1", 25.0, 0.0, 10.0)}), 1.0, {});
  // Crossed s = 20 two thirds into the second step: 1 + 2/3 s after the start.
  const CavMetrics& m = metrics.cavs().at("cav1");
  EXPECT_TRUE(m.reached_end);
  EXPECT_NEAR(m.travel_time_s, 1.0 + 2.0 / 3.0, 1e-12);
  // SUMO's 1 g/s over 1 + 2/3 s.
  EXPECT_NEAR(m.energy_sumo_g, 1.0 + 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.energy_g, (1.0 + 2.0 / 3.0) * fuel_rate_g_per_s(FuelModelParams{}, 10.0, 0.0), 1e-12);
  EXPECT_TRUE(metrics.all_reached_end());
}

TEST_F(RunMetricsTest, NothingIsAddedAfterTheEnd) {
  metrics.start(at(0.0, {vehicle("cav1", 19.0, 0.0, 10.0)}));
  metrics.record_step(at(0.1, {vehicle("cav1", 20.0, 0.0, 10.0)}), 0.1, {});
  const double energy = metrics.cavs().at("cav1").energy_g;
  metrics.record_step(at(0.2, {vehicle("cav1", 21.0, 0.0, 10.0, 2.0)}), 0.1, {});
  EXPECT_DOUBLE_EQ(metrics.cavs().at("cav1").energy_g, energy);
}

TEST_F(RunMetricsTest, MinGapCountsOnlyLaterallyOverlappingVehicles) {
  metrics.start(at(0.0, {vehicle("cav1", 0.0, 0.0, 5.0)}));
  // iv 8 m ahead in the same lane: gap 3 m; cav2 alongside in the left lane.
  metrics.record_step(at(0.1, {vehicle("cav1", 0.5, 0.0, 5.0), vehicle("iv", 8.5, 0.0, 5.0),
                               vehicle("cav2", 1.0, 1.0, 5.0)}),
                      0.1, {});
  EXPECT_DOUBLE_EQ(metrics.cavs().at("cav1").min_gap_m, 3.0);
}

TEST_F(RunMetricsTest, CollisionIsCountedOncePerContact) {
  metrics.start(at(0.0, {vehicle("cav1", 0.0, 0.0, 5.0)}));
  const std::vector<SumoCollision> sumo = {{"cav1", "iv", "collision"}};
  for (int i = 1; i <= 3; ++i) {  // three steps of the same contact
    metrics.record_step(at(0.1 * i, {vehicle("cav1", 0.0, 0.0, 5.0), vehicle("iv", 4.0, 0.0, 5.0)}), 0.1, sumo);
  }
  metrics.record_step(at(0.4, {vehicle("cav1", 0.0, 0.0, 5.0), vehicle("iv", 20.0, 0.0, 5.0)}), 0.1, {});
  metrics.record_step(at(0.5, {vehicle("cav1", 0.0, 0.0, 5.0), vehicle("iv", 4.0, 0.0, 5.0)}), 0.1, {});
  EXPECT_EQ(metrics.collision_count("sumo"), 1);
  EXPECT_EQ(metrics.collision_count("geometric"), 2);
}

}  // namespace
}  // namespace gnep::cosim
