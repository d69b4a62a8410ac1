#include "gnep/cosim/sumo/traffic_snapshot.h"

#include <cmath>
#include <set>

#include "gnep/core/angle.h"

namespace gnep::cosim {

const char* role_name(VehicleRole role) {
  switch (role) {
    case VehicleRole::kCav:
      return "cav";
    case VehicleRole::kImpeding:
      return "impeding";
    case VehicleRole::kTraffic:
      return "traffic";
  }
  return "traffic";
}

const VehicleState* TrafficSnapshot::find(const std::string& id) const {
  for (const auto& vehicle : vehicles) {
    if (vehicle.id == id) return &vehicle;
  }
  return nullptr;
}

void TrafficReader::track(const std::string& id, VehicleRole role) {
  sumo_.subscribe_vehicle(id);
  const double dawdle = role == VehicleRole::kCav ? 0.0 : sumo_.vehicle_dawdle_band_mps2(id);
  tracked_[id] = {role, sumo_.vehicle_length_m(id), sumo_.vehicle_width_m(id), dawdle};
}

int TrafficReader::track_departed() {
  int added = 0;
  for (const std::string& id : sumo_.departed_ids()) {
    if (tracked_.count(id)) continue;
    track(id, VehicleRole::kTraffic);
    ++added;
  }
  return added;
}

double TrafficReader::lane_width_m(double s_m) const { return road_.lane_width_m(s_m); }

VehicleState TrafficReader::to_state(const std::string& id, const Tracked& tracked,
                                     const SumoVehicleReading& reading) const {
  VehicleState state;
  state.id = id;
  state.role = tracked.role;
  state.length_m = tracked.length_m;
  state.width_m = tracked.width_m;
  state.dawdle_band_mps2 = tracked.dawdle_band_mps2;
  const double heading = sumo_angle_to_heading_rad(reading.angle_deg);
  // SUMO reports the front bumper; the planner's s is the centre.
  state.centre = {reading.front.x_m - 0.5 * tracked.length_m * std::cos(heading),
                  reading.front.y_m - 0.5 * tracked.length_m * std::sin(heading)};
  state.pose = road_.to_road(state.centre);
  state.heading_rel_road_rad = core::wrap_rad_closed(heading - road_.heading_rad(state.pose.s_m));
  state.speed_mps = reading.speed_mps;
  state.accel_mps2 = reading.accel_mps2;
  state.lateral_rate_lanes_per_s =
      reading.speed_mps * std::sin(state.heading_rel_road_rad) / lane_width_m(state.pose.s_m);
  state.lane_index = reading.lane_index;
  state.sumo_fuel_mg_per_s = reading.fuel_mg_per_s;
  return state;
}

TrafficSnapshot TrafficReader::read() {
  TrafficSnapshot snapshot;
  snapshot.time_s = sumo_.time_s();
  const std::vector<std::string> present = sumo_.vehicle_ids();
  const std::set<std::string> in_net(present.begin(), present.end());
  for (auto it = tracked_.begin(); it != tracked_.end();) {
    if (in_net.count(it->first) == 0) {
      // Gone for good (arrived or removed): with traffic, the tracked set
      // would otherwise grow with every vehicle the run ever saw.
      it = tracked_.erase(it);
      continue;
    }
    snapshot.vehicles.push_back(to_state(it->first, it->second, sumo_.read_vehicle(it->first)));
    ++it;
  }
  return snapshot;
}

}  // namespace gnep::cosim
