// One implementation of SumoConnection for both of SUMO's C++ client libraries.
// libsumo and libtraci declare the same classes in the namespace that
// LIBSUMO_NAMESPACE names (libsumo or libtraci), chosen by whether LIBTRACI is
// defined before <libsumo/libsumo.h> is included. This file is included once
// by sumo_connection_libsumo.cpp and once by sumo_connection_traci.cpp; each
// defines BACKEND_CLASS and BACKEND_NAME first. Types shared by both libraries
// (TraCIPosition, TraCIException, the constants) live in namespace libsumo.
#include <algorithm>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "gnep/cosim/sumo/sumo_connection.h"

namespace gnep::cosim {
namespace {

namespace api = LIBSUMO_NAMESPACE;

// TraCI errors become std::runtime_error so callers need no SUMO headers.
template <typename Fn>
auto guarded(const char* what, Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const libsumo::TraCIException& e) {
    throw std::runtime_error(std::string("SUMO (") + what + "): " + e.what());
  } catch (const libsumo::FatalTraCIError& e) {
    throw std::runtime_error(std::string("SUMO connection lost (") + what + "): " + e.what());
  }
}

const std::vector<int>& subscribed_variables() {
  static const std::vector<int> variables = {
      libsumo::VAR_POSITION,     libsumo::VAR_ANGLE,        libsumo::VAR_SPEED,
      libsumo::VAR_ACCELERATION, libsumo::VAR_LANE_INDEX,   libsumo::VAR_LANEPOSITION,
      libsumo::VAR_ROAD_ID,      libsumo::VAR_FUELCONSUMPTION};
  return variables;
}

template <typename T>
const T& result_as(const libsumo::TraCIResults& results, int variable, const std::string& vehicle) {
  auto it = results.find(variable);
  const T* value = it == results.end() ? nullptr : dynamic_cast<const T*>(it->second.get());
  if (value == nullptr) {
    throw std::runtime_error("SUMO: subscription of vehicle '" + vehicle + "' lacks variable " +
                             std::to_string(variable));
  }
  return *value;
}

class BACKEND_CLASS final : public SumoConnection {
 public:
  ~BACKEND_CLASS() override { close(); }

  std::string backend_name() const override { return BACKEND_NAME; }
  std::string sumo_version() override {
    return guarded("getVersion", [] { return api::Simulation::getVersion().second; });
  }
  void step() override {
    guarded("step", [] { api::Simulation::step(); });
  }
  double time_s() override {
    return guarded("getTime", [] { return api::Simulation::getTime(); });
  }
  void close() override {
    if (!open_) return;
    open_ = false;
    try {
      api::Simulation::close();
    } catch (...) {
      // Closing a connection that SUMO already dropped is not an error worth
      // reporting over the one that caused it.
    }
  }

  bool has_edge(const std::string& edge_id) override {
    return guarded("Edge::getIDList", [&] {
      for (const auto& id : api::Edge::getIDList()) {
        if (id == edge_id) return true;
      }
      return false;
    });
  }
  double lane_length_m(const std::string& edge_id, int lane_index) override {
    return guarded("Lane::getLength", [&] {
      return api::Lane::getLength(edge_id + "_" + std::to_string(lane_index));
    });
  }
  void add_route(const std::string& route_id, const std::vector<std::string>& edges) override {
    guarded("Route::add", [&] { api::Route::add(route_id, edges); });
  }
  void add_vehicle(const std::string& vehicle_id, const std::string& route_id,
                   const std::string& type_id, int lane_index, double front_pos_m,
                   double speed_mps) override {
    guarded("Vehicle::add", [&] {
      api::Vehicle::add(vehicle_id, route_id, type_id, "now", std::to_string(lane_index),
                        std::to_string(front_pos_m), std::to_string(speed_mps));
    });
  }
  std::vector<std::string> vehicle_ids() override {
    return guarded("Vehicle::getIDList", [] { return api::Vehicle::getIDList(); });
  }
  std::vector<std::string> departed_ids() override {
    return guarded("Simulation::getDepartedIDList", [] { return api::Simulation::getDepartedIDList(); });
  }
  double lane_position_m(const std::string& id) override {
    return guarded("Vehicle::getLanePosition", [&] { return api::Vehicle::getLanePosition(id); });
  }
  void subscribe_vehicle(const std::string& vehicle_id) override {
    guarded("Vehicle::subscribe",
            [&] { api::Vehicle::subscribe(vehicle_id, subscribed_variables()); });
    subscribed_.insert(vehicle_id);
  }
  SumoVehicleReading read_vehicle(const std::string& id) override {
    const libsumo::TraCIResults results =
        guarded("Vehicle::getSubscriptionResults", [&] { return api::Vehicle::getSubscriptionResults(id); });
    SumoVehicleReading reading;
    const auto& position = result_as<libsumo::TraCIPosition>(results, libsumo::VAR_POSITION, id);
    reading.front = {position.x, position.y};
    reading.angle_deg = result_as<libsumo::TraCIDouble>(results, libsumo::VAR_ANGLE, id).value;
    reading.speed_mps = result_as<libsumo::TraCIDouble>(results, libsumo::VAR_SPEED, id).value;
    reading.accel_mps2 = result_as<libsumo::TraCIDouble>(results, libsumo::VAR_ACCELERATION, id).value;
    reading.lane_index = result_as<libsumo::TraCIInt>(results, libsumo::VAR_LANE_INDEX, id).value;
    reading.lane_pos_m = result_as<libsumo::TraCIDouble>(results, libsumo::VAR_LANEPOSITION, id).value;
    reading.edge_id = result_as<libsumo::TraCIString>(results, libsumo::VAR_ROAD_ID, id).value;
    reading.fuel_mg_per_s = result_as<libsumo::TraCIDouble>(results, libsumo::VAR_FUELCONSUMPTION, id).value;
    return reading;
  }
  double vehicle_length_m(const std::string& id) override {
    return guarded("Vehicle::getLength", [&] { return api::Vehicle::getLength(id); });
  }
  double vehicle_width_m(const std::string& id) override {
    return guarded("Vehicle::getWidth", [&] { return api::Vehicle::getWidth(id); });
  }
  double vehicle_dawdle_band_mps2(const std::string& id) override {
    return guarded("Vehicle::getImperfection",
                   [&] { return std::max(0.0, api::Vehicle::getImperfection(id)) * api::Vehicle::getAccel(id); });
  }
  double type_length_m(const std::string& type_id) override {
    return guarded("VehicleType::getLength", [&] { return api::VehicleType::getLength(type_id); });
  }
  std::optional<VehicleTypeFacts> vehicle_type(const std::string& type_id) override {
    return guarded("VehicleType", [&]() -> std::optional<VehicleTypeFacts> {
      const std::vector<std::string> ids = api::VehicleType::getIDList();
      if (std::find(ids.begin(), ids.end(), type_id) == ids.end()) return std::nullopt;
      return VehicleTypeFacts{api::VehicleType::getLength(type_id), api::VehicleType::getMinGap(type_id),
                              api::VehicleType::getMaxSpeed(type_id), api::VehicleType::getTau(type_id)};
    });
  }
  double lane_max_speed_mps(const std::string& edge_id, int lane_index) override {
    return guarded("Lane::getMaxSpeed",
                   [&] { return api::Lane::getMaxSpeed(edge_id + "_" + std::to_string(lane_index)); });
  }

  void set_max_speed(const std::string& id, double speed_mps) override {
    guarded("Vehicle::setMaxSpeed", [&] { api::Vehicle::setMaxSpeed(id, speed_mps); });
  }
  void take_over(const std::string& id) override {
    guarded("Vehicle::setSpeedMode", [&] {
      api::Vehicle::setSpeedMode(id, 0);
      api::Vehicle::setLaneChangeMode(id, 0);
    });
  }
  void set_lane_change_mode(const std::string& id, int mode) override {
    guarded("Vehicle::setLaneChangeMode", [&] { api::Vehicle::setLaneChangeMode(id, mode); });
  }
  void move_to_xy(const std::string& id, PointXY front, double angle_deg, double speed_mps) override {
    guarded("Vehicle::moveToXY", [&] {
      // setSpeed first: otherwise SUMO derives the speed from the displacement,
      // and its emission model would see that estimate instead of our state.
      api::Vehicle::setSpeed(id, speed_mps);
      api::Vehicle::moveToXY(id, "", -1, front.x_m, front.y_m, angle_deg, /*keepRoute=*/2);
    });
  }

  void remove_vehicle(const std::string& id) override {
    guarded("Vehicle::remove", [&] {
      // Its subscription would otherwise be served once more at the next step.
      // Only if it has one: over TraCI, unsubscribing a vehicle without one is
      // an error (libsumo ignores it), and the flow vehicles cleared after the
      // warm-up were never subscribed.
      if (subscribed_.erase(id) > 0) api::Vehicle::unsubscribe(id);
      api::Vehicle::remove(id, libsumo::REMOVE_ARRIVED);
    });
  }

  SumoRoadPosition convert_road(PointXY point) override {
    return guarded("Simulation::convertRoad", [&] {
      const libsumo::TraCIRoadPosition r = api::Simulation::convertRoad(point.x_m, point.y_m);
      return SumoRoadPosition{r.edgeID, r.pos, r.laneIndex};
    });
  }
  PointXY convert_2d(const std::string& edge_id, double lane_pos_m, int lane_index) override {
    return guarded("Simulation::convert2D", [&] {
      const libsumo::TraCIPosition p = api::Simulation::convert2D(edge_id, lane_pos_m, lane_index);
      return PointXY{p.x, p.y};
    });
  }
  PointXY geo_to_xy(double lon_deg, double lat_deg) override {
    return guarded("Simulation::convertGeo", [&] {
      const libsumo::TraCIPosition p = api::Simulation::convertGeo(lon_deg, lat_deg, /*fromGeo=*/true);
      return PointXY{p.x, p.y};
    });
  }
  std::pair<double, double> xy_to_geo(PointXY point) override {
    return guarded("Simulation::convertGeo", [&] {
      const libsumo::TraCIPosition p = api::Simulation::convertGeo(point.x_m, point.y_m, /*fromGeo=*/false);
      return std::make_pair(p.x, p.y);
    });
  }

  std::vector<SumoCollision> collisions_this_step() override {
    return guarded("Simulation::getCollisions", [] {
      std::vector<SumoCollision> out;
      for (const auto& c : api::Simulation::getCollisions()) {
        out.push_back({c.collider, c.victim, c.type});
      }
      return out;
    });
  }

 private:
  bool open_ = true;
  std::set<std::string> subscribed_;  // the vehicles subscribe_vehicle subscribed
};

}  // namespace
}  // namespace gnep::cosim
