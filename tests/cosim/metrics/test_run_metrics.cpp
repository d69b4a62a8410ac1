#include "gnep/cosim/metrics/run_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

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
  metrics.record_step(
      at(0.1, {vehicle("cav1", 0.5, 0.0, 5.0), vehicle("iv", 8.5, 0.0, 5.0), vehicle("cav2", 1.0, 1.0, 5.0)}), 0.1, {});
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

namespace gnep::cosim {
namespace {

VehicleState human(const std::string& id, double s, double fuel_g_per_s) {
  VehicleState v = vehicle(id, s, 1.0, 10.0);
  v.role = VehicleRole::kTraffic;
  v.sumo_fuel_mg_per_s = 1000.0 * fuel_g_per_s;
  return v;
}

// Humans are measured over the travel distance from where they are first
// seen (at the start, or on entering later), by SUMO's energy only; one that
// starts too far on for the distance is counted, not measured. The groups
// count each vehicle that covered the distance once.
TEST_F(RunMetricsTest, HumansAndTheFlowWeightedGroups) {
  metrics.measure_traffic(20.0, 100.0);
  metrics.start(at(0.0, {vehicle("cav1", 0.0, 0.0, 10.0), human("h_start", 5.0, 2.0), human("h_far", 90.0, 1.0)}));
  metrics.record_step(at(1.0, {vehicle("cav1", 10.0, 0.0, 10.0), human("h_start", 15.0, 2.0), human("h_late", 0.0, 3.0),
                               human("h_far", 100.0, 1.0)}),
                      1.0, {});
  metrics.record_step(
      at(2.0, {vehicle("cav1", 20.0, 0.0, 10.0), human("h_start", 25.0, 2.0), human("h_late", 10.0, 3.0)}), 1.0, {});
  metrics.record_step(at(3.0, {vehicle("cav1", 30.0, 0.0, 10.0), human("h_late", 30.0, 3.0)}), 1.0, {});

  ASSERT_EQ(metrics.humans().size(), 2u);
  EXPECT_EQ(metrics.humans_not_measurable(), 1);  // h_far: 90 + 20 > 100
  const HumanMetrics& early = metrics.humans().at("h_start");
  EXPECT_TRUE(early.reached_end);  // 5 -> 25 crosses s = 25 at the end of the second step
  EXPECT_NEAR(early.travel_time_s, 2.0, 1e-12);
  EXPECT_NEAR(early.energy_sumo_g, 4.0, 1e-12);  // 2 g/s for 2 s
  const HumanMetrics& late = metrics.humans().at("h_late");
  EXPECT_DOUBLE_EQ(late.start_time_s, 1.0);
  EXPECT_TRUE(late.reached_end);  // 0 -> 10 -> 30: s = 20 halfway through its second step
  EXPECT_NEAR(late.travel_time_s, 1.5, 1e-12);
  EXPECT_NEAR(late.energy_sumo_g, 4.5, 1e-12);  // 3 g/s for 1.5 s

  const GroupFigures humans = metrics.group("humans");
  EXPECT_EQ(humans.vehicles, 2);
  EXPECT_EQ(humans.arrived, 2);
  EXPECT_NEAR(humans.travel_time_s_mean, 1.75, 1e-12);
  EXPECT_NEAR(humans.energy_sumo_g_mean, 4.25, 1e-12);
  EXPECT_NEAR(humans.energy_sumo_g_per_km, 8.5 / 0.040, 1e-9);
  EXPECT_TRUE(std::isnan(humans.energy_g_mean));  // no fuel model (17) for humans
  const GroupFigures cavs = metrics.group("cavs");
  EXPECT_EQ(cavs.arrived, 1);
  EXPECT_NEAR(cavs.travel_time_s_mean, 2.0, 1e-12);
  EXPECT_NEAR(cavs.energy_sumo_g_mean, 2.0, 1e-12);  // vehicle(): 1 g/s
  EXPECT_FALSE(std::isnan(cavs.energy_g_mean));
  const GroupFigures all = metrics.group("all");
  EXPECT_EQ(all.vehicles, 3);
  EXPECT_EQ(all.arrived, 3);
  EXPECT_NEAR(all.travel_time_s_mean, (2.0 + 1.5 + 2.0) / 3, 1e-12);
  EXPECT_NEAR(all.energy_sumo_g_mean, (4.0 + 4.5 + 2.0) / 3, 1e-12);
}

// The mixed pattern's humans keep the run going like CAVs; without CAVs
// (a 0 % penetration run) only they do.
TEST(RunMetricsWait, TheRunLastsUntilTheWaitedHumansArrive) {
  RunMetrics metrics({}, FuelModelParams{}, 3.2);
  metrics.measure_traffic(20.0, 100.0);
  metrics.wait_for({"hv1", "hv2"});
  metrics.start(at(0.0, {human("hv1", 0.0, 1.0), human("hv2", 10.0, 1.0), human("flow0.3", 30.0, 1.0)}));
  EXPECT_TRUE(metrics.all_reached_end());  // no CAVs
  EXPECT_FALSE(metrics.run_complete());
  metrics.record_step(at(1.0, {human("hv1", 10.0, 1.0), human("hv2", 30.0, 1.0), human("flow0.3", 40.0, 1.0)}), 1.0,
                      {});
  EXPECT_FALSE(metrics.run_complete());  // hv2 arrived, hv1 not yet
  metrics.record_step(at(2.0, {human("hv1", 20.0, 1.0), human("hv2", 40.0, 1.0)}), 1.0, {});
  EXPECT_TRUE(metrics.run_complete());  // flow0.3 is measured but not waited for
  EXPECT_FALSE(metrics.humans().at("flow0.3").reached_end);
  // One waited for that is never measured keeps the run to its time limit.
  RunMetrics never({}, FuelModelParams{}, 3.2);
  never.measure_traffic(20.0, 100.0);
  never.wait_for({"hv9"});
  never.start(at(0.0, {human("hv1", 0.0, 1.0)}));
  EXPECT_FALSE(never.run_complete());
}

TEST_F(RunMetricsTest, WithoutMeasureTrafficHumansAreNotMeasured) {
  metrics.start(at(0.0, {vehicle("cav1", 0.0, 0.0, 10.0), human("h", 5.0, 2.0)}));
  metrics.record_step(at(1.0, {vehicle("cav1", 10.0, 0.0, 10.0), human("h", 15.0, 2.0)}), 1.0, {});
  EXPECT_TRUE(metrics.humans().empty());
  EXPECT_EQ(metrics.group("humans").vehicles, 0);
  EXPECT_TRUE(std::isnan(metrics.group("humans").travel_time_s_mean));
}

}  // namespace
}  // namespace gnep::cosim
