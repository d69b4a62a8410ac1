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
    column.push_back(
        {cav_id(i), true, scenario.cav_start_lane, cav_start_s(scenario, i), scenario.speed_preferences_mps[i]});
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
  check_start_speed(scenario, sumo, "cav_start_speed_mps", scenario.cav_start_speed_mps, scenario.cav_type_id, cav,
                    scenario.cav_start_lane);
  if (scenario.impeding.enabled) {
    const VehicleTypeFacts iv = known_type(scenario, sumo, "impeding_vehicle.type", scenario.impeding.type_id);
    check_start_speed(scenario, sumo, "impeding_vehicle.start_speed_mps", scenario.impeding.start_speed_mps,
                      scenario.impeding.type_id, iv, scenario.impeding.lane);
  }
  // The flows come from the run's traffic.rou.xml, which only a SUMO the run
  // starts loads; a SUMO joined with --traci must have loaded it itself, or
  // the run would go on without traffic (or fail on the pattern's first human).
  for (std::size_t i = 0; i < scenario.traffic.flows.size(); ++i) {
    if (sumo.vehicle_type(traffic_type_id(i))) continue;
    throw core::field_error(where(scenario), "traffic.flows[" + std::to_string(i) + "]",
                            "its vehicle type '" + traffic_type_id(i) +
                                "' in SUMO: a SUMO joined with --traci must load the run's traffic.rou.xml "
                                "(--route-files; see the README, Running scenarios)",
                            "no such type");
  }
  // The mixed insertion pattern places its vehicles on alternating lanes
  // with its own spacing; cav_spacing_m is the single-lane CAV column's.
  if (scenario.traffic.mixed_insertion.enabled()) return;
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
                                metres(cav.min_gap_m) + " m + tau " + metres(cav.tau_s) + " s x cav_start_speed_mps" +
                                (v0 > 0.0 ? " + 0.05 m" : "") + ")",
                            metres(scenario.cav_spacing_m) + " m");
  }
}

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
    const std::string type = v.cav ? scenario.cav_type_id : human_type_for_lane(scenario.traffic, v.lane);
    const double length = v.cav ? cav_length : sumo.type_length_m(type);
    sumo.add_vehicle(v.id, kRouteId, type, v.lane, v.s_m + scenario.road_origin_m + length / 2,
                     scenario_start_speed_mps(scenario));
    if (v.cav) {
      setup.cavs.push_back({v.id, v.speed_preference_mps, v.s_m + scenario.travel_distance_m});
    } else {
      setup.inserted_humans.push_back(v.id);
    }
  }
  if (!setup.cavs.empty()) setup.ego_id = setup.cavs.front().id;
  if (scenario.impeding.enabled) {
    sumo.add_vehicle(kImpedingVehicleId, kRouteId, scenario.impeding.type_id, scenario.impeding.lane,
                     scenario.impeding.start_m + scenario.road_origin_m + iv_length / 2,
                     scenario.impeding.start_speed_mps);
  }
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
  for (const PatternVehicle& v : vehicles) {
    if (!v.cav && !departed.count(v.id))
      throw std::runtime_error("SUMO did not insert " + v.id + " (start position blocked?)");
  }
  if (scenario.impeding.enabled) {
    if (!departed.count(kImpedingVehicleId)) {
      throw core::InputError(where(scenario) +
                             ": SUMO did not insert the impeding vehicle: its start position is blocked (check "
                             "impeding_vehicle.start_m and impeding_vehicle.start_speed_mps)");
    }
    reader.track(kImpedingVehicleId, VehicleRole::kImpeding);
    sumo.set_max_speed(kImpedingVehicleId, scenario.impeding.max_speed_mps);
    // The paper's impeding vehicle keeps to its lane.
    sumo.set_lane_change_mode(kImpedingVehicleId, 0);
  }
  track_present_traffic(sumo, reader);
  return setup;
}

}  // namespace gnep::cosim
