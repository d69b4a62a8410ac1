// Putting a scenario's vehicles into a real SUMO (embedded libsumo; each TEST
// is its own process).
#include "gnep/cosim/loop/scenario_spawn.h"

#include <gtest/gtest.h>

#include "gnep/core/input_error.h"
#include "gnep/cosim/loop/sumo_launch.h"
#include "test_support.h"

namespace gnep::cosim {
namespace {

struct Loaded {
  Scenario scenario = load_scenario(default_scenario_file());
  std::unique_ptr<SumoConnection> sumo;
  std::unique_ptr<RoadFrame> road;
  explicit Loaded(const std::string& name) {
    sumo = start_embedded_sumo(sumo_args(scenario, 1, testing::fresh_temp_dir(name) / "sumo.log"));
    road = std::make_unique<RoadFrame>(*sumo, scenario.road_edge, scenario.road_origin_m);
  }
};

TEST(ScenarioSpawn, TheColumnStartsAtItsSpacingWithTheEgoRearmostAndTheImpedingVehicleAhead) {
  Loaded l("spawn_column");
  Scenario& sc = l.scenario;
  sc.speed_preferences_mps = {16.0, 13.0, 9.0};
  sc.cav_spacing_m = 20.0;
  TrafficReader reader(*l.sumo, *l.road);
  const ControlSetup setup = spawn_scenario(*l.sumo, *l.road, sc, /*controller_takes_over=*/true, 7, reader);
  ASSERT_EQ(setup.cavs.size(), 3u);
  EXPECT_EQ(setup.ego_id, setup.cavs.front().id);
  EXPECT_EQ(setup.seed, 7u);
  EXPECT_EQ(setup.step_length_s, sc.step_length_s);
  const TrafficSnapshot snap = reader.read();
  for (std::size_t i = 0; i < setup.cavs.size(); ++i) {
    const CavSpec& c = setup.cavs[i];
    EXPECT_EQ(c.speed_preference_mps, sc.speed_preferences_mps[i]);
    const VehicleState* v = snap.find(c.id);
    ASSERT_NE(v, nullptr) << c.id;
    EXPECT_EQ(v->role, VehicleRole::kCav);
    // Centres at i x spacing (from rest, one step moves them by millimetres).
    EXPECT_NEAR(v->pose.s_m, i * sc.cav_spacing_m, 0.05) << c.id;
    EXPECT_NEAR(v->pose.l_lanes, sc.cav_start_lane, 1e-6) << c.id;
    EXPECT_NEAR(c.end_s_m, i * sc.cav_spacing_m + sc.travel_distance_m, 1e-9) << c.id;
  }
  ASSERT_TRUE(sc.impeding.enabled);
  int impeding = 0;
  for (const VehicleState& v : snap.vehicles) {
    if (v.role != VehicleRole::kImpeding) continue;
    ++impeding;
    EXPECT_NEAR(v.pose.s_m, sc.impeding.start_m, sc.impeding.start_speed_mps * sc.step_length_s + 0.05);
    EXPECT_NEAR(v.pose.l_lanes, sc.impeding.lane, 1e-6);
  }
  EXPECT_EQ(impeding, 1);
  EXPECT_EQ(snap.vehicles.size(), 4u);
}

void expect_field_error(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    FAIL() << "expected an error naming " << field;
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + field + "'"), std::string::npos) << e.what();
  }
}

TEST(ScenarioSpawn, AScenarioThatLeavesTheRoadIsRefusedNamingTheField) {
  Loaded l("spawn_fits");
  const double cav_length = l.sumo->type_length_m(l.scenario.cav_type_id);
  EXPECT_NO_THROW(check_fits_road(l.scenario, *l.road, cav_length));
  Scenario far = l.scenario;
  far.travel_distance_m = l.road->length_m() + 1.0;
  expect_field_error([&] { check_fits_road(far, *l.road, cav_length); }, "travel_distance_m");
  Scenario iv = l.scenario;
  iv.impeding.start_m = l.road->length_m();
  expect_field_error([&] { check_fits_road(iv, *l.road, cav_length); }, "impeding_vehicle.start_m");
  Scenario fast = l.scenario;
  fast.cav_start_speed_mps = 100.0;
  expect_field_error([&] { check_against_net(fast, *l.sumo); }, "cav_start_speed_mps");
  EXPECT_NO_THROW(check_against_net(l.scenario, *l.sumo));
}

}  // namespace
}  // namespace gnep::cosim
