#include "gnep/cosim/loop/traffic_insertion.h"

namespace gnep::cosim {

void warm_up_traffic(SumoConnection& sumo, const Scenario& scenario) {
  // Round-off in SUMO's clock must not add a step.
  while (sumo.time_s() < scenario.traffic.warmup_s - 1e-9) sumo.step();
}

int clear_stretch(SumoConnection& sumo, double road_origin_m, RoadStretch stretch) {
  int removed = 0;
  for (const std::string& id : sumo.vehicle_ids()) {
    const double front_s = sumo.lane_position_m(id) - road_origin_m;
    const double rear_s = front_s - sumo.vehicle_length_m(id);
    if (front_s < stretch.from_s_m || rear_s > stretch.to_s_m) continue;
    sumo.remove_vehicle(id);
    ++removed;
  }
  return removed;
}

void track_present_traffic(SumoConnection& sumo, TrafficReader& reader) {
  for (const std::string& id : sumo.vehicle_ids()) {
    if (!reader.is_tracked(id)) reader.track(id, VehicleRole::kTraffic);
  }
}

}  // namespace gnep::cosim
