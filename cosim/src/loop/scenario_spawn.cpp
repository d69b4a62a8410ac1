#include "gnep/cosim/loop/scenario_spawn.h"

#include <algorithm>
#include <set>
#include <sstream>

#include "gnep/core/input_error.h"

namespace gnep::cosim {
namespace {

constexpr const char* kRouteId = "scenario_route";

double cav_start_s(const Scenario& scenario, std::size_t index) {
  return static_cast<double>(index) * scenario.cav_spacing_m;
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

std::string metres(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

VehicleTypeFacts known_type(const Scenario& scenario, SumoConnection& sumo, const std::string& field,
                            const std::string& type_id) {
  const std::optional<VehicleTypeFacts> type = sumo.vehicle_type(type_id);
  if (!type) {
    throw core::field_error(where(scenario), field, "a vehicle type defined in additional_files", "'" + type_id + "'");
  }
  return *type;
}

// SUMO refuses a departure faster than the type's maxSpeed or the lane's
// speed limit ("Departure speed too high").
void check_start_speed(const Scenario& scenario, SumoConnection& sumo, const std::string& field, double speed_mps,
                       const std::string& type_id, const VehicleTypeFacts& type, int lane) {
  const double lane_limit = sumo.lane_max_speed_mps(scenario.road_edge, lane);
  const double limit = std::min(type.max_speed_mps, lane_limit);
  if (speed_mps <= limit) return;
  throw core::field_error(where(scenario), field,
                          "at most " + metres(limit) + " m/s (maxSpeed of vehicle type '" + type_id + "' " +
                              metres(type.max_speed_mps) + " m/s, speed limit of lane " + std::to_string(lane) +
                              " of edge '" + scenario.road_edge + "' " + metres(lane_limit) + " m/s)",
                          metres(speed_mps) + " m/s");
}

}  // namespace

void check_against_net(const Scenario& scenario, SumoConnection& sumo) {
  if (!sumo.has_edge(scenario.road_edge)) {
    throw core::field_error(where(scenario), "road_edge", "an edge of net_file " + scenario.net_file.string(),
                            "'" + scenario.road_edge + "'");
  }
  const VehicleTypeFacts cav = known_type(scenario, sumo, "cav_type", scenario.cav_type_id);
  const VehicleTypeFacts iv = known_type(scenario, sumo, "impeding_vehicle.type", scenario.impeding.type_id);
  check_start_speed(scenario, sumo, "cav_start_speed_mps", scenario.cav_start_speed_mps, scenario.cav_type_id, cav,
                    scenario.cav_start_lane);
  check_start_speed(scenario, sumo, "impeding_vehicle.start_speed_mps", scenario.impeding.start_speed_mps,
                    scenario.impeding.type_id, iv, scenario.impeding.lane);
  // SUMO inserts a CAV only with its secure gap to the CAV ahead: minGap at
  // standstill, plus the headway tau at the common start speed (the Krauss
  // model's secure gap when leader and follower move equally fast). A moving
  // column exactly at that gap is refused, so kMovingMargin_m is added then.
  // Measured with `cav` (seed 1): at rest 7.5 m inserts; the threshold lies
  // in (17.466, 17.53] m at 10 m/s (step 0.1 s and 0.01 s alike) and in
  // (24.447, 24.511] m at 17 m/s, i.e. at 7.5 m + tau v.
  constexpr double kMovingMargin_m = 0.05;
  const double v0 = scenario.cav_start_speed_mps;
  const double needed = cav.length_m + cav.min_gap_m + v0 * cav.tau_s + (v0 > 0.0 ? kMovingMargin_m : 0.0);
  if (scenario.speed_preferences_mps.size() > 1 && scenario.cav_spacing_m < needed) {
    throw core::field_error(where(scenario), "cav_spacing_m",
                            "at least " + metres(needed) + " m centre to centre (vehicle type '" +
                                scenario.cav_type_id + "': length " + metres(cav.length_m) + " m + minGap " +
                                metres(cav.min_gap_m) + " m + tau " + metres(cav.tau_s) +
                                " s x cav_start_speed_mps" + (v0 > 0.0 ? " + 0.05 m" : "") + ")",
                            metres(scenario.cav_spacing_m) + " m");
  }
}

void check_fits_road(const Scenario& scenario, const RoadFrame& road, double cav_length_m) {
  const std::size_t n = scenario.speed_preferences_mps.size();
  check_on_road(scenario, road, "cav_spacing_m", cav_start_s(scenario, n - 1), cav_length_m / 2);
  check_on_road(scenario, road, "travel_distance_m",
                cav_start_s(scenario, n - 1) + scenario.travel_distance_m, cav_length_m / 2);
  check_on_road(scenario, road, "impeding_vehicle.start_m", scenario.impeding.start_m, cav_length_m / 2);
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
  for (std::size_t i = 0; i < scenario.speed_preferences_mps.size(); ++i) {
    const double s = cav_start_s(scenario, i);
    const std::string id = cav_id(i);
    sumo.add_vehicle(id, kRouteId, scenario.cav_type_id, scenario.cav_start_lane,
                     s + scenario.road_origin_m + cav_length / 2, scenario.cav_start_speed_mps);
    setup.cavs.push_back({id, scenario.speed_preferences_mps[i], s + scenario.travel_distance_m});
  }
  setup.ego_id = setup.cavs.front().id;
  sumo.add_vehicle(kImpedingVehicleId, kRouteId, scenario.impeding.type_id, scenario.impeding.lane,
                   scenario.impeding.start_m + scenario.road_origin_m + iv_length / 2,
                   scenario.impeding.start_speed_mps);
  sumo.step();

  const std::vector<std::string> present = sumo.vehicle_ids();
  const std::set<std::string> departed(present.begin(), present.end());
  for (const auto& cav : setup.cavs) {
    if (!departed.count(cav.id)) {
      throw core::InputError(where(scenario) + ": SUMO did not insert " + cav.id +
                             ": its start position is blocked (check cav_spacing_m, cav_start_speed_mps and "
                             "impeding_vehicle.start_m)");
    }
    reader.track(cav.id, VehicleRole::kCav);
    if (controller_takes_over) {
      sumo.take_over(cav.id);
    } else {
      sumo.set_max_speed(cav.id, cav.speed_preference_mps);
    }
  }
  if (!departed.count(kImpedingVehicleId)) {
    throw core::InputError(where(scenario) +
                           ": SUMO did not insert the impeding vehicle: its start position is blocked (check "
                           "impeding_vehicle.start_m and impeding_vehicle.start_speed_mps)");
  }
  reader.track(kImpedingVehicleId, VehicleRole::kImpeding);
  sumo.set_max_speed(kImpedingVehicleId, scenario.impeding.max_speed_mps);
  // The paper's impeding vehicle keeps to its lane.
  sumo.set_lane_change_mode(kImpedingVehicleId, 0);
  return setup;
}

}  // namespace gnep::cosim
