#include "gnep/cosim/loop/scenario_spawn.h"

#include <algorithm>
#include <set>
#include <sstream>

#include "gnep/core/input_error.h"
#include "gnep/cosim/loop/insertion_pattern.h"
#include "gnep/cosim/loop/traffic_insertion.h"

namespace gnep::cosim {
namespace {

constexpr const char* kRouteId = "scenario_route";

double cav_start_s(const Scenario& scenario, std::size_t index) {
  return static_cast<double>(index) * scenario.cav_spacing_m;
}

// The vehicles the scenario inserts besides the impeding vehicle, rear first:
// the paper's column of CAVs, or the mixed pattern of CAVs and humans.
std::vector<PatternVehicle> scenario_vehicles(const Scenario& scenario, unsigned long long seed) {
  if (scenario.traffic.mixed_insertion.enabled()) return insertion_pattern(scenario.traffic.mixed_insertion, 2, seed);
  std::vector<PatternVehicle> column;
  for (std::size_t i = 0; i < scenario.speed_preferences_mps.size(); ++i) {
    column.push_back({cav_id(i), true, scenario.cav_start_lane, cav_start_s(scenario, i),
                      scenario.speed_preferences_mps[i]});
  }
  return column;
}

double scenario_start_speed_mps(const Scenario& scenario) {
  return scenario.traffic.mixed_insertion.enabled() ? scenario.traffic.mixed_insertion.speed_mps
                                                    : scenario.cav_start_speed_mps;
}

// The rearmost vehicle starts at s = 0; where the foremost starts.
double last_start_s(const Scenario& scenario) {
  const MixedInsertionSpec& mixed = scenario.traffic.mixed_insertion;
  if (mixed.enabled()) return (pattern_size(mixed) - 1) * mixed.spacing_m;
  return cav_start_s(scenario, scenario.speed_preferences_mps.size() - 1);
}

std::string where(const Scenario& scenario) {
  return scenario.source_file.empty() ? std::string("scenario") : scenario.source_file.string();
}

void check_on_road(const Scenario& scenario, const RoadFrame& road, const std::string& field, double s_m,
                   double half_length_m) {
  const double lo = -scenario.road_origin_m + half_length_m;
  const double hi = road.length_m() - half_length_m;
  if (s_m < lo || s_m > hi) {
    std::ostringstream expected;
    expected << "a position that keeps the vehicle on edge '" << road.edge_id() << "', s in [" << lo << ", " << hi
             << "] m";
    std::ostringstream got;
    got << s_m << " m";
    throw core::field_error(where(scenario), field, expected.str(), got.str());
  }
}

// What the flows' vehicles must leave free for the scenario's own: from the
// road's start to the foremost inserted vehicle's front plus the gap SUMO's
// Krauss follower keeps at that speed (minGap 2.5 m + tau 1 s x speed, SUMO's
// defaults), so no flow vehicle sits on or just ahead of an inserted one.
RoadStretch insertion_stretch(const Scenario& scenario, double cav_length_m, double iv_length_m) {
  double front = last_start_s(scenario) + cav_length_m / 2;
  if (scenario.impeding.enabled) front = std::max(front, scenario.impeding.start_m + iv_length_m / 2);
  const double speed = std::max(scenario_start_speed_mps(scenario), scenario.impeding.start_speed_mps);
  return {-scenario.road_origin_m, front + 2.5 + 1.0 * speed};
}

}  // namespace

void check_fits_road(const Scenario& scenario, const RoadFrame& road, double cav_length_m) {
  const std::string spacing_field =
      scenario.traffic.mixed_insertion.enabled() ? "traffic.mixed_insertion.spacing_m" : "cav_spacing_m";
  check_on_road(scenario, road, spacing_field, last_start_s(scenario), cav_length_m / 2);
  check_on_road(scenario, road, "travel_distance_m", last_start_s(scenario) + scenario.travel_distance_m,
                cav_length_m / 2);
  if (scenario.impeding.enabled) {
    check_on_road(scenario, road, "impeding_vehicle.start_m", scenario.impeding.start_m, cav_length_m / 2);
  }
}

ControlSetup spawn_scenario(SumoConnection& sumo, const RoadFrame& road, const Scenario& scenario,
                            bool controller_takes_over, unsigned long long seed, TrafficReader& reader) {
  sumo.add_route(kRouteId, {road.edge_id()});
  const double cav_length = sumo.type_length_m(scenario.cav_type_id);
  const double iv_length = sumo.type_length_m(scenario.impeding.type_id);
  ControlSetup setup;
  setup.road = &road;
  setup.sumo = &sumo;
  setup.step_length_s = scenario.step_length_s;
  setup.seed = seed;
  setup.lane_width_m = reader.lane_width_m(0.0);
  if (scenario.traffic.enabled()) {
    warm_up_traffic(sumo, scenario);
    setup.traffic_cleared =
        clear_stretch(sumo, scenario.road_origin_m, insertion_stretch(scenario, cav_length, iv_length));
  }
  const std::vector<PatternVehicle> vehicles = scenario_vehicles(scenario, seed);
  for (const PatternVehicle& v : vehicles) {
    const std::string type =
        v.cav ? scenario.cav_type_id : human_type_for_lane(scenario.traffic, v.lane);
    const double length = v.cav ? cav_length : sumo.type_length_m(type);
    sumo.add_vehicle(v.id, kRouteId, type, v.lane, v.s_m + scenario.road_origin_m + length / 2,
                     scenario_start_speed_mps(scenario));
    if (v.cav) setup.cavs.push_back({v.id, v.speed_preference_mps, v.s_m + scenario.travel_distance_m});
  }
  setup.ego_id = setup.cavs.front().id;
  if (scenario.impeding.enabled) {
    sumo.add_vehicle(kImpedingVehicleId, kRouteId, scenario.impeding.type_id, scenario.impeding.lane,
                     scenario.impeding.start_m + scenario.road_origin_m + iv_length / 2,
                     scenario.impeding.start_speed_mps);
  }
  sumo.step();

  const std::vector<std::string> present = sumo.vehicle_ids();
  const std::set<std::string> departed(present.begin(), present.end());
  for (const auto& cav : setup.cavs) {
    if (!departed.count(cav.id)) throw std::runtime_error("SUMO did not insert " + cav.id + " (start position blocked?)");
    reader.track(cav.id, VehicleRole::kCav);
    if (controller_takes_over) {
      sumo.take_over(cav.id);
    } else {
      sumo.set_max_speed(cav.id, cav.speed_preference_mps);
    }
  }
  for (const PatternVehicle& v : vehicles) {
    if (!v.cav && !departed.count(v.id)) throw std::runtime_error("SUMO did not insert " + v.id + " (start position blocked?)");
  }
  if (scenario.impeding.enabled) {
    if (!departed.count(kImpedingVehicleId)) throw std::runtime_error("SUMO did not insert the impeding vehicle");
    reader.track(kImpedingVehicleId, VehicleRole::kImpeding);
    sumo.set_max_speed(kImpedingVehicleId, scenario.impeding.max_speed_mps);
    // The paper's impeding vehicle keeps to its lane.
    sumo.set_lane_change_mode(kImpedingVehicleId, 0);
  }
  track_present_traffic(sumo, reader);
  return setup;
}

}  // namespace gnep::cosim
