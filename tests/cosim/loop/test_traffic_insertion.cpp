// The insertion of a scenario into background traffic, on a real SUMO
// (embedded libsumo; each TEST is its own process).
#include "gnep/cosim/loop/traffic_insertion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "gnep/cosim/loop/sumo_launch.h"
#include "test_support.h"

namespace gnep::cosim {
namespace {

struct Sumo {
  Scenario scenario = load_scenario(default_scenario_file());
  std::unique_ptr<SumoConnection> sumo;
  explicit Sumo(const std::string& name) {
    sumo = start_embedded_sumo(sumo_args(scenario, 1, testing::fresh_temp_dir(name) / "sumo.log"));
    sumo->add_route("r", {scenario.road_edge});
  }
  // A vehicle at rest whose front is at road-frame s (lane position - origin).
  void add(const std::string& id, int lane, double front_s) {
    sumo->add_vehicle(id, "r", scenario.cav_type_id, lane, front_s + scenario.road_origin_m, 0.0);
  }
  std::set<std::string> present() {
    const auto ids = sumo->vehicle_ids();
    return {ids.begin(), ids.end()};
  }
};

TEST(TrafficInsertion, ClearStretchRemovesExactlyTheVehiclesWhoseBodyOverlapsIt) {
  Sumo s("clear_stretch");
  const double length = s.sumo->type_length_m(s.scenario.cav_type_id);
  const RoadStretch stretch{100.0, 200.0};
  // 2 m either side of each boundary: far more than a car moves from rest in
  // the one step that inserts them.
  s.add("ahead_of_it", 0, stretch.to_s_m + length + 2.0);  // rear 2 m past the end
  s.add("rear_inside", 1, stretch.to_s_m + length - 2.0);  // rear 2 m inside
  s.add("middle", 0, 150.0);
  s.add("front_inside", 1, stretch.from_s_m + 2.0);  // front 2 m inside
  s.add("behind_it", 0, stretch.from_s_m - 2.0);     // front 2 m short of it
  s.sumo->step();
  ASSERT_EQ(s.present().size(), 5u) << "SUMO did not insert every vehicle";
  EXPECT_EQ(clear_stretch(*s.sumo, s.scenario.road_origin_m, stretch), 3);
  s.sumo->step();
  EXPECT_EQ(s.present(), (std::set<std::string>{"ahead_of_it", "behind_it"}));
  EXPECT_EQ(clear_stretch(*s.sumo, s.scenario.road_origin_m, stretch), 0);
}

TEST(TrafficInsertion, WarmUpStepsUntilTheWarmUpTime) {
  Sumo s("warm_up");
  s.scenario.traffic.warmup_s = 0.0;
  warm_up_traffic(*s.sumo, s.scenario);
  EXPECT_EQ(s.sumo->time_s(), 0.0);
  // Not a whole number of steps' worth of floating-point additions: no extra step.
  s.scenario.traffic.warmup_s = 3.0;
  warm_up_traffic(*s.sumo, s.scenario);
  EXPECT_NEAR(s.sumo->time_s(), 3.0, 1e-9);
  s.scenario.traffic.warmup_s = 3.05;  // mid-step: the step that passes it
  warm_up_traffic(*s.sumo, s.scenario);
  EXPECT_NEAR(s.sumo->time_s(), 3.1, 1e-9);
}

TEST(TrafficInsertion, EveryUntrackedVehicleIsTrackedAsTrafficAndTheTrackedKeepTheirRole) {
  Sumo s("track_present");
  const RoadFrame road(*s.sumo, s.scenario.road_edge, s.scenario.road_origin_m);
  TrafficReader reader(*s.sumo, road);
  s.add("cav1", 0, 50.0);
  s.add("flow0.0", 0, 120.0);
  s.add("flow1.0", 1, 200.0);
  s.sumo->step();
  reader.track("cav1", VehicleRole::kCav);
  track_present_traffic(*s.sumo, reader);
  track_present_traffic(*s.sumo, reader);  // twice: nobody tracked again
  const TrafficSnapshot snap = reader.read();
  ASSERT_EQ(snap.vehicles.size(), 3u);
  EXPECT_EQ(snap.find("cav1")->role, VehicleRole::kCav);
  EXPECT_EQ(snap.find("flow0.0")->role, VehicleRole::kTraffic);
  EXPECT_EQ(snap.find("flow1.0")->role, VehicleRole::kTraffic);
}

}  // namespace
}  // namespace gnep::cosim
