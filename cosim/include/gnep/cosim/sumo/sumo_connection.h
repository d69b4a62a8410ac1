#pragma once
// The part of SUMO's TraCI API that cosim uses, behind one interface with two
// implementations compiled from the same source (sumo_connection_backend.inc):
// libsumo (SUMO embedded in this process, the default) and libtraci (SUMO in
// another process over TraCI: sumo-gui, or a SUMO shared with other clients).
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gnep/core/point_xy.h"

namespace gnep::cosim {

using core::PointXY;

struct SumoRoadPosition {
  std::string edge_id;
  double lane_pos_m = 0.0;
  int lane_index = 0;
};

// One vehicle as SUMO reports it (through a subscription). SUMO's position is
// the centre of the front bumper; its angle is the navigational heading in
// degrees (0 = north, clockwise).
struct SumoVehicleReading {
  PointXY front;
  double angle_deg = 0.0;
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  int lane_index = 0;
  double lane_pos_m = 0.0;
  std::string edge_id;
  double fuel_mg_per_s = 0.0;
};

struct SumoCollision {
  std::string collider;
  std::string victim;
  std::string type;
};

// What a scenario's spawn depends on in a vehicle type of the loaded files.
struct VehicleTypeFacts {
  double length_m = 0.0;
  double min_gap_m = 0.0;      // SUMO's minGap: the standstill gap it keeps
  double max_speed_mps = 0.0;  // no vehicle of the type departs faster
  double tau_s = 0.0;          // the car-following headway time
};

class SumoConnection {
 public:
  virtual ~SumoConnection() = default;

  virtual std::string backend_name() const = 0;
  virtual std::string sumo_version() = 0;
  virtual void step() = 0;
  virtual double time_s() = 0;
  virtual void close() = 0;

  virtual bool has_edge(const std::string& edge_id) = 0;
  virtual double lane_length_m(const std::string& edge_id, int lane_index) = 0;
  virtual void add_route(const std::string& route_id, const std::vector<std::string>& edges) = 0;
  virtual void add_vehicle(const std::string& vehicle_id, const std::string& route_id, const std::string& type_id,
                           int lane_index, double front_pos_m, double speed_mps) = 0;
  virtual std::vector<std::string> vehicle_ids() = 0;
  // The vehicles that entered the net during the last step (SUMO's own
  // insertions, flows included).
  virtual std::vector<std::string> departed_ids() = 0;
  virtual double lane_position_m(const std::string& vehicle_id) = 0;  // of the front bumper
  // Subscribes to what read_vehicle returns; call once after the vehicle departed.
  virtual void subscribe_vehicle(const std::string& vehicle_id) = 0;
  virtual SumoVehicleReading read_vehicle(const std::string& vehicle_id) = 0;
  virtual double vehicle_length_m(const std::string& vehicle_id) = 0;
  virtual double vehicle_width_m(const std::string& vehicle_id) = 0;
  // sigma * accel of the vehicle's type (SUMO's driver imperfection times its
  // maximum acceleration): how far Krauss's dawdling can move one step's
  // acceleration (each step it takes up to sigma * accel * dt off the speed,
  // and regains it the next). 0 for a model that does not dawdle: SUMO
  // reports a negative imperfection for those (its IDM, whatever the type's
  // sigma).
  virtual double vehicle_dawdle_band_mps2(const std::string& vehicle_id) = 0;
  virtual double type_length_m(const std::string& type_id) = 0;
  // Empty when the loaded files define no such type.
  virtual std::optional<VehicleTypeFacts> vehicle_type(const std::string& type_id) = 0;
  virtual double lane_max_speed_mps(const std::string& edge_id, int lane_index) = 0;

  virtual void set_max_speed(const std::string& vehicle_id, double speed_mps) = 0;
  // Turns SUMO's car following and lane changing off (speed mode 0, lane change
  // mode 0): the vehicle moves only where move_to_xy puts it.
  virtual void take_over(const std::string& vehicle_id) = 0;
  virtual void set_lane_change_mode(const std::string& vehicle_id, int mode) = 0;
  // Places the front bumper at `front` with heading angle_deg (SUMO convention)
  // and the given speed, mapped onto the road (keepRoute=2: any lane of the net).
  virtual void move_to_xy(const std::string& vehicle_id, PointXY front, double angle_deg, double speed_mps) = 0;

  // Takes a vehicle out of the simulation, as SUMO does at the end of its route.
  virtual void remove_vehicle(const std::string& vehicle_id) = 0;

  virtual SumoRoadPosition convert_road(PointXY point) = 0;
  virtual PointXY convert_2d(const std::string& edge_id, double lane_pos_m, int lane_index) = 0;
  // Geo (lon, lat in degrees) <-> net coordinates, through the net's projection.
  virtual PointXY geo_to_xy(double lon_deg, double lat_deg) = 0;
  virtual std::pair<double, double> xy_to_geo(PointXY point) = 0;

  virtual std::vector<SumoCollision> collisions_this_step() = 0;
};

// SUMO's command line arguments (without the program name).
using SumoArgs = std::vector<std::string>;

// Embedded SUMO. libsumo holds one simulation per process: a second call while
// one is open throws.
std::unique_ptr<SumoConnection> start_embedded_sumo(const SumoArgs& args);
// Starts `program` (sumo or sumo-gui) as a separate process and connects over TraCI.
std::unique_ptr<SumoConnection> start_traci_sumo(const std::string& program, const SumoArgs& args);
// Joins a SUMO that is already running (started with --remote-port and
// --num-clients); `order` is this client's place among the clients.
std::unique_ptr<SumoConnection> join_traci_sumo(const std::string& host, int port, int order);

}  // namespace gnep::cosim
