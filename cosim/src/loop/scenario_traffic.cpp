#include "gnep/cosim/loop/scenario_traffic.h"

#include <set>
#include <sstream>

#include "scenario_fields.h"

namespace gnep::cosim {
namespace {

// SUMO's defaults for a passenger car (SUMO docs, "Vehicle Type Parameter
// Defaults"), except length, width and emission class, which are the CAVs'
// (sumo_nets/two_lane/vtypes.add.xml), so that SUMO's energy figure of a
// human and of a CAV come from the same car.
constexpr const char* kHumanVehicleType =
    "vClass=\"passenger\" length=\"5.00\" width=\"1.80\" minGap=\"2.50\" accel=\"2.6\" decel=\"4.5\" "
    "emergencyDecel=\"9.0\" sigma=\"0.5\" emissionClass=\"HBEFA3/PC_G_EU4\" laneChangeModel=\"LC2013\"";

constexpr int kMaxFlows = 2;  // one per lane of the two-lane road

std::string read_depart_speed(const FieldReader& r, const YAML::Node& n, const std::string& field) {
  static const std::set<std::string> words = {"desired", "max", "avg", "random"};
  if (n.IsScalar() && words.count(n.Scalar())) return n.Scalar();
  const double mps = r.number(n, field, 0.0, 40.0, "m/s (or desired, max, avg, random)");
  std::ostringstream out;
  out.precision(17);
  out << mps;
  return out.str();
}

CarFollowingModel read_car_following(const FieldReader& r, const YAML::Node& n, const std::string& field) {
  if (n.IsScalar() && n.Scalar() == "krauss") return CarFollowingModel::kKrauss;
  if (n.IsScalar() && n.Scalar() == "idm") return CarFollowingModel::kIdm;
  throw r.error(n, field, "krauss or idm");
}

TrafficFlowSpec read_flow(const FieldReader& r, const YAML::Node& node, const std::string& prefix) {
  TrafficFlowSpec flow;
  bool has_rate = false, has_period = false;
  r.each_field(node, prefix, {
      {"lane", [&](auto& n, auto& f) { flow.lane = r.integer(n, f, 0, 1); }},
      {"vehicles_per_hour", [&](auto& n, auto& f) {
         flow.vehicles_per_hour = r.number(n, f, 1.0, 3600.0, "vehicles/h");
         has_rate = true;
       }},
      {"period_s", [&](auto& n, auto& f) {
         flow.vehicles_per_hour = 3600.0 / r.number(n, f, 1.0, 3600.0, "s");
         has_period = true;
       }},
      {"speed_factor", [&](auto& n, auto& f) { flow.speed_factor = r.number(n, f, 0.2, 2.0, ""); }},
      {"speed_dev", [&](auto& n, auto& f) { flow.speed_dev = r.number(n, f, 0.0, 1.0, ""); }},
      {"depart_speed", [&](auto& n, auto& f) { flow.depart_speed = read_depart_speed(r, n, f); }},
      {"car_following", [&](auto& n, auto& f) { flow.car_following = read_car_following(r, n, f); }},
  });
  if (has_rate && has_period) {
    throw r.error(node, prefix, "vehicles_per_hour or period_s, not both");
  }
  return flow;
}

}  // namespace

const char* to_string(CarFollowingModel model) {
  return model == CarFollowingModel::kIdm ? "IDM" : "Krauss";
}

void read_traffic(const FieldReader& r, const YAML::Node& node, const std::string& prefix, TrafficSpec& traffic) {
  r.each_field(node, prefix, {
      {"warmup_s", [&](auto& n, auto& f) { traffic.warmup_s = r.number(n, f, 0.0, 3600.0, "s"); }},
      {"flows", [&](auto& n, auto& f) {
         if (!n.IsSequence() || n.size() < 1 || n.size() > kMaxFlows) {
           throw r.error(n, f, "a list of 1 to " + std::to_string(kMaxFlows) + " flows, one per lane");
         }
         std::set<int> lanes;
         for (std::size_t i = 0; i < n.size(); ++i) {
           const std::string item = f + "[" + std::to_string(i) + "]";
           traffic.flows.push_back(read_flow(r, n[i], item));
           if (!lanes.insert(traffic.flows.back().lane).second) {
             throw r.error(n[i], item + ".lane", "a lane no other flow uses");
           }
         }
       }},
  });
}

std::string traffic_to_yaml(const TrafficSpec& traffic) {
  if (!traffic.enabled()) return "";
  std::ostringstream y;
  y.precision(17);
  y << "traffic:\n  warmup_s: " << traffic.warmup_s << "\n  flows:\n";
  for (const TrafficFlowSpec& f : traffic.flows) {
    y << "    - lane: " << f.lane << "\n"
      << "      vehicles_per_hour: " << f.vehicles_per_hour << "\n"
      << "      speed_factor: " << f.speed_factor << "\n"
      << "      speed_dev: " << f.speed_dev << "\n"
      << "      depart_speed: " << f.depart_speed << "\n"
      << "      car_following: " << (f.car_following == CarFollowingModel::kIdm ? "idm" : "krauss") << "\n";
  }
  return y.str();
}

nlohmann::json traffic_to_json(const TrafficSpec& traffic) {
  if (!traffic.enabled()) return nullptr;
  nlohmann::json flows = nlohmann::json::array();
  for (const TrafficFlowSpec& f : traffic.flows) {
    flows.push_back({{"lane", f.lane},
                     {"vehicles_per_hour", f.vehicles_per_hour},
                     {"speed_factor", f.speed_factor},
                     {"speed_dev", f.speed_dev},
                     {"depart_speed", f.depart_speed},
                     {"car_following", to_string(f.car_following)},
                     {"lane_change", "LC2013"}});
  }
  return {{"warmup_s", traffic.warmup_s}, {"flows", flows}};
}

std::string traffic_type_id(std::size_t flow_index) { return "human" + std::to_string(flow_index); }

std::string traffic_routes_xml(const TrafficSpec& traffic, const std::string& edge, double end_time_s) {
  std::ostringstream x;
  x.precision(12);  // SUMO reads what a person would write
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!-- Written by gnep-cosim from the scenario's traffic section. -->\n<routes>\n";
  for (std::size_t i = 0; i < traffic.flows.size(); ++i) {
    const TrafficFlowSpec& f = traffic.flows[i];
    x << "    <vType id=\"" << traffic_type_id(i) << "\" " << kHumanVehicleType << " carFollowModel=\""
      << to_string(f.car_following) << "\" speedFactor=\"" << f.speed_factor << "\" speedDev=\"" << f.speed_dev
      << "\" color=\"160,160,160\"/>\n";
  }
  x << "    <route id=\"traffic_route\" edges=\"" << edge << "\"/>\n";
  for (std::size_t i = 0; i < traffic.flows.size(); ++i) {
    const TrafficFlowSpec& f = traffic.flows[i];
    x << "    <flow id=\"flow" << i << "\" type=\"" << traffic_type_id(i) << "\" route=\"traffic_route\" begin=\"0\" end=\""
      << end_time_s << "\" vehsPerHour=\"" << f.vehicles_per_hour << "\" departLane=\"" << f.lane
      << "\" departPos=\"base\" departSpeed=\"" << f.depart_speed << "\"/>\n";
  }
  x << "</routes>\n";
  return x.str();
}

}  // namespace gnep::cosim
