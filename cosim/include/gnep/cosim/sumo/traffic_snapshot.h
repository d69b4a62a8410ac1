#pragma once
// Every vehicle's state at one instant, in the road frame, read from SUMO.
// Planners see the traffic only through this.
#include <map>
#include <string>
#include <vector>

#include "gnep/cosim/sumo/road_frame.h"
#include "gnep/cosim/sumo/sumo_connection.h"

namespace gnep::cosim {

enum class VehicleRole { kCav, kImpeding, kTraffic };
const char* role_name(VehicleRole role);

struct VehicleState {
  std::string id;
  VehicleRole role = VehicleRole::kTraffic;
  RoadPose pose;  // of the vehicle's centre
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  double heading_rel_road_rad = 0.0;  // yaw minus road direction, CCW positive
  double lateral_rate_lanes_per_s = 0.0;
  double length_m = 0.0;
  double width_m = 0.0;
  // SumoConnection::vehicle_dawdle_band_mps2 (0 for a vehicle SUMO does not
  // drive: the CAVs, whose plants move them).
  double dawdle_band_mps2 = 0.0;
  PointXY centre;
  int lane_index = 0;
  double sumo_fuel_mg_per_s = 0.0;
};

struct TrafficSnapshot {
  double time_s = 0.0;
  std::vector<VehicleState> vehicles;

  const VehicleState* find(const std::string& id) const;
};

// Reads the subscribed vehicles. Vehicles that have left the net are skipped
// and forgotten.
class TrafficReader {
 public:
  TrafficReader(SumoConnection& sumo, const RoadFrame& road) : sumo_(sumo), road_(road) {}

  // Subscribes to a departed vehicle and remembers its role and size.
  void track(const std::string& id, VehicleRole role);
  // Tracks every vehicle SUMO inserted in the last step that nobody tracks
  // yet, as background traffic. Returns how many.
  int track_departed();
  bool is_tracked(const std::string& id) const { return tracked_.count(id) > 0; }
  TrafficSnapshot read();
  double lane_width_m(double s_m) const;

 private:
  struct Tracked {
    VehicleRole role;
    double length_m;
    double width_m;
    double dawdle_band_mps2;
  };
  VehicleState to_state(const std::string& id, const Tracked& tracked, const SumoVehicleReading& reading) const;

  SumoConnection& sumo_;
  const RoadFrame& road_;
  std::map<std::string, Tracked> tracked_;
};

}  // namespace gnep::cosim
