#include "gnep/cosim/loop/scenario_traffic.h"

#include <cmath>
#include <set>
#include <sstream>

#include "gnep/cosim/loop/insertion_pattern.h"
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
  r.each_field(node, prefix,
               {
                   {"lane", [&](auto& n, auto& f) { flow.lane = r.integer(n, f, 0, 1); }},
                   {"vehicles_per_hour",
                    [&](auto& n, auto& f) {
                      flow.vehicles_per_hour = r.number(n, f, 1.0, 3600.0, "vehicles/h");
                      has_rate = true;
                    }},
                   {"period_s",
                    [&](auto& n, auto& f) {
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

void read_cav_speed(const FieldReader& r, const YAML::Node& node, const std::string& prefix, CavSpeedDistribution& d) {
  r.each_field(node, prefix,
               {
                   {"mean_mps", [&](auto& n, auto& f) { d.mean_mps = r.number(n, f, 1.0, 40.0, "m/s"); }},
                   {"dev_mps", [&](auto& n, auto& f) { d.dev_mps = r.number(n, f, 0.0, 20.0, "m/s"); }},
                   {"min_mps", [&](auto& n, auto& f) { d.min_mps = r.number(n, f, 1.0, 40.0, "m/s"); }},
                   {"max_mps", [&](auto& n, auto& f) { d.max_mps = r.number(n, f, 1.0, 40.0, "m/s"); }},
               });
  if (d.min_mps > d.max_mps) throw r.error(node, prefix, "min_mps <= max_mps");
}

void read_mixed(const FieldReader& r, const YAML::Node& node, const std::string& prefix, MixedInsertionSpec& m) {
  bool has_cavs = false, has_penetration = false;
  r.each_field(node, prefix,
               {
                   {"cavs",
                    [&](auto& n, auto& f) {
                      m.cavs = r.integer(n, f, 0, kMaxCavs);
                      has_cavs = true;
                    }},
                   {"cav_penetration",
                    [&](auto& n, auto& f) {
                      m.cav_penetration = r.number(n, f, 0.0, 1.0, "");
                      has_penetration = true;
                    }},
                   {"vehicles", [&](auto& n, auto& f) { m.vehicles = r.integer(n, f, 1, kMaxPatternVehicles); }},
                   // Below a vehicle length per lane (2 x spacing) the slots would overlap.
                   {"spacing_m", [&](auto& n, auto& f) { m.spacing_m = r.number(n, f, 3.0, 500.0, "m"); }},
                   {"speed_mps", [&](auto& n, auto& f) { m.speed_mps = r.number(n, f, 0.0, 40.0, "m/s"); }},
                   {"cav_speed", [&](auto& n, auto& f) { read_cav_speed(r, n, f, m.cav_speed); }},
               });
  if (m.vehicles == 0) {
    // Without the slot count the CAVs and their share define it.
    if (m.cavs == 0) throw r.error(node, prefix + ".cavs", "the number of CAVs, at least 1 (or vehicles)");
    if (m.cav_penetration < 0.01) throw r.error(node, prefix + ".cav_penetration", "a number in [0.01, 1] with cavs");
    return;
  }
  if (has_cavs && has_penetration) throw r.error(node, prefix, "cavs or cav_penetration with vehicles, not both");
  if (!has_cavs) m.cavs = static_cast<int>(std::lround(m.cav_penetration * m.vehicles));
  if (m.cavs > m.vehicles)
    throw r.error(node, prefix + ".cavs", "at most vehicles (" + std::to_string(m.vehicles) + ")");
  if (m.cavs > kMaxCavs)
    throw r.error(node, prefix + ".cav_penetration", "at most " + std::to_string(kMaxCavs) + " CAVs");
  m.cav_penetration = static_cast<double>(m.cavs) / m.vehicles;
}

}  // namespace

const char* to_string(CarFollowingModel model) { return model == CarFollowingModel::kIdm ? "IDM" : "Krauss"; }

void read_traffic(const FieldReader& r, const YAML::Node& node, const std::string& prefix, TrafficSpec& traffic) {
  r.each_field(node, prefix,
               {
                   {"mixed_insertion", [&](auto& n, auto& f) { read_mixed(r, n, f, traffic.mixed_insertion); }},
                   {"warmup_s", [&](auto& n, auto& f) { traffic.warmup_s = r.number(n, f, 0.0, 3600.0, "s"); }},
                   {"flows",
                    [&](auto& n, auto& f) {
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
  // The pattern's humans are of the flows' vehicle types.
  if (traffic.mixed_insertion.enabled() && !traffic.enabled()) {
    throw r.error(node, prefix + ".flows", "flows for the humans of mixed_insertion (field missing)");
  }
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
  if (const MixedInsertionSpec& m = traffic.mixed_insertion; m.enabled()) {
    y << "  mixed_insertion:\n"
      << "    cavs: " << m.cavs << "\n";
    // With the slot count the share follows from it; written, it would be a
    // second definition of the CAVs.
    if (m.vehicles > 0) {
      y << "    vehicles: " << m.vehicles << "\n";
    } else {
      y << "    cav_penetration: " << m.cav_penetration << "\n";
    }
    y << "    spacing_m: " << m.spacing_m << "\n"
      << "    speed_mps: " << m.speed_mps << "\n"
      << "    cav_speed: {mean_mps: " << m.cav_speed.mean_mps << ", dev_mps: " << m.cav_speed.dev_mps
      << ", min_mps: " << m.cav_speed.min_mps << ", max_mps: " << m.cav_speed.max_mps << "}\n";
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
  nlohmann::json mixed = nullptr;
  if (const MixedInsertionSpec& m = traffic.mixed_insertion; m.enabled()) {
    mixed = {{"cavs", m.cavs},
             {"cav_penetration", m.cav_penetration},
             {"vehicles", pattern_size(m)},
             {"spacing_m", m.spacing_m},
             {"speed_mps", m.speed_mps},
             {"cav_speed",
              {{"mean_mps", m.cav_speed.mean_mps},
               {"dev_mps", m.cav_speed.dev_mps},
               {"min_mps", m.cav_speed.min_mps},
               {"max_mps", m.cav_speed.max_mps}}}};
  }
  return {{"warmup_s", traffic.warmup_s}, {"flows", flows}, {"mixed_insertion", mixed}};
}

std::string traffic_type_id(std::size_t flow_index) { return "human" + std::to_string(flow_index); }

std::string human_type_for_lane(const TrafficSpec& traffic, int lane) {
  for (std::size_t i = 0; i < traffic.flows.size(); ++i) {
    if (traffic.flows[i].lane == lane) return traffic_type_id(i);
  }
  return traffic_type_id(0);
}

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
    x << "    <flow id=\"flow" << i << "\" type=\"" << traffic_type_id(i)
      << "\" route=\"traffic_route\" begin=\"0\" end=\"" << end_time_s << "\" vehsPerHour=\"" << f.vehicles_per_hour
      << "\" departLane=\"" << f.lane << "\" departPos=\"base\" departSpeed=\"" << f.depart_speed << "\"/>\n";
  }
  x << "</routes>\n";
  return x.str();
}

}  // namespace gnep::cosim
