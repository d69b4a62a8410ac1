#include "gnep/cosim/loop/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include "gnep/core/input_error.h"
#include "gnep/planner/gnep_planner.h"
#include "scenario_fields.h"

#ifndef GNEP_DATA_DIR
#error "GNEP_DATA_DIR must name the sumo_nets folder"
#endif

namespace gnep::cosim {
namespace {

void read_impeding(const FieldReader& r, const YAML::Node& node, const std::string& prefix, ImpedingVehicleSpec& iv) {
  r.each_field(
      node, prefix,
      {
          {"enabled", [&](auto& n, auto& f) { iv.enabled = r.boolean(n, f); }},
          {"start_m", [&](auto& n, auto& f) { iv.start_m = r.number(n, f, -1000.0, 10000.0, "m"); }},
          {"max_speed_mps", [&](auto& n, auto& f) { iv.max_speed_mps = r.number(n, f, 0.1, 40.0, "m/s"); }},
          {"start_speed_mps", [&](auto& n, auto& f) { iv.start_speed_mps = r.number(n, f, 0.0, 40.0, "m/s"); }},
          {"lane", [&](auto& n, auto& f) { iv.lane = r.integer(n, f, 0, 1); }},
          {"type", [&](auto& n, auto& f) { iv.type_id = r.text(n, f); }},
      });
}

void read_fuel(const FieldReader& r, const YAML::Node& node, const std::string& prefix, FuelModelParams& fuel) {
  r.each_field(
      node, prefix,
      {
          {"p0_g_per_s", [&](auto& n, auto& f) { fuel.p0_g_per_s = r.number(n, f, 0.0, 10.0, "g/s"); }},
          {"p1_g_s2_per_m2", [&](auto& n, auto& f) { fuel.p1_g_s2_per_m2 = r.number(n, f, 0.0, 10.0, "g s^2/m^2"); }},
          {"beta_per_m", [&](auto& n, auto& f) { fuel.beta_per_m = r.number(n, f, 0.0, 0.01, "1/m"); }},
          {"rolling_resistance", [&](auto& n, auto& f) { fuel.rolling_resistance = r.number(n, f, 0.0, 0.1, ""); }},
          {"u_max_mps2", [&](auto& n, auto& f) { fuel.u_max_mps2 = r.number(n, f, 0.1, 20.0, "m/s^2"); }},
      });
}

void read_planner(const FieldReader& r, const YAML::Node& node, const std::string& prefix, MpcOverrides& m) {
  r.each_field(
      node, prefix,
      {
          {"horizon_steps", [&](auto& n, auto& f) { m.horizon_steps = r.integer(n, f, 1, 100); }},
          {"lane_weight", [&](auto& n, auto& f) { m.lane_weight = r.number(n, f, 0.0, 1e4, "per lane^2"); }},
          {"chance_alpha", [&](auto& n, auto& f) { m.chance_alpha = r.number(n, f, 0.5, 0.999999, ""); }},
          {"chance_error_scale", [&](auto& n, auto& f) { m.chance_error_scale = r.number(n, f, 0.0, 100.0, ""); }},
          {"gne_iterations",
           [&](auto& n, auto& f) {
             m.gne_rounds =
                 n.IsScalar() && n.Scalar() == "auto" ? planner::kAutoBestResponseRounds : r.integer(n, f, 1, 100);
           }},
      });
}

std::vector<double> read_speed_preferences(const FieldReader& r, const YAML::Node& node, const std::string& field) {
  if (!node.IsSequence() || node.size() < 1 || node.size() > static_cast<std::size_t>(kMaxCavs)) {
    throw r.error(node, field, "a list of 1 to " + std::to_string(kMaxCavs) + " speeds in m/s, CAV 1 (the ego) first");
  }
  std::vector<double> speeds;
  for (std::size_t i = 0; i < node.size(); ++i) {
    speeds.push_back(r.number(node[i], field + "[" + std::to_string(i) + "]", 1.0, 40.0, "m/s"));
  }
  return speeds;
}

void read_step_length(const FieldReader& r, const YAML::Node& node, const std::string& field, double& step) {
  step = r.number(node, field, 0.01, 0.1, "s");
  // The planner runs at 10 Hz, so a whole number of SUMO steps must fill 0.1 s.
  const double steps_per_plan = 0.1 / step;
  if (std::abs(steps_per_plan - std::round(steps_per_plan)) > 1e-9) {
    throw r.error(node, field, "a step that divides 0.1 s (0.1, 0.05, 0.025, 0.02 or 0.01)");
  }
}

Scenario parse(const FieldReader& r, const YAML::Node& root, const std::filesystem::path& file) {
  Scenario s;
  s.source_file = file;
  s.name = file.stem().string();
  bool has_net = false;
  r.each_field(
      root, "",
      {
          {"name", [&](auto& n, auto& f) { s.name = r.text(n, f); }},
          {"description", [&](auto& n, auto& f) { r.prose(n, f); }},
          {"net_file",
           [&](auto& n, auto& f) {
             s.net_file = r.existing_file(n, f);
             has_net = true;
           }},
          {"additional_files",
           [&](auto& n, auto& f) {
             // The vehicle types cav_type and impeding_vehicle.type name come from
             // these files: a run without any cannot spawn its vehicles.
             const std::string expected = "a list of one or more file names (the vehicle types)";
             if (!n.IsSequence()) throw r.error(n, f, expected);
             if (n.size() == 0) throw core::field_error(r.where(n), f, expected, "an empty list");
             for (std::size_t i = 0; i < n.size(); ++i) {
               s.additional_files.push_back(r.existing_file(n[i], f + "[" + std::to_string(i) + "]"));
             }
           }},
          {"road_edge", [&](auto& n, auto& f) { s.road_edge = r.text(n, f); }},
          {"road_origin_m", [&](auto& n, auto& f) { s.road_origin_m = r.number(n, f, 0.0, 10000.0, "m"); }},
          {"speed_preferences_mps",
           [&](auto& n, auto& f) { s.speed_preferences_mps = read_speed_preferences(r, n, f); }},
          {"cav_spacing_m", [&](auto& n, auto& f) { s.cav_spacing_m = r.number(n, f, 6.0, 500.0, "m"); }},
          {"cav_start_speed_mps", [&](auto& n, auto& f) { s.cav_start_speed_mps = r.number(n, f, 0.0, 40.0, "m/s"); }},
          {"cav_start_lane", [&](auto& n, auto& f) { s.cav_start_lane = r.integer(n, f, 0, 1); }},
          {"cav_type", [&](auto& n, auto& f) { s.cav_type_id = r.text(n, f); }},
          {"travel_distance_m", [&](auto& n, auto& f) { s.travel_distance_m = r.number(n, f, 1.0, 10000.0, "m"); }},
          {"impeding_vehicle", [&](auto& n, auto& f) { read_impeding(r, n, f, s.impeding); }},
          {"traffic", [&](auto& n, auto& f) { read_traffic(r, n, f, s.traffic); }},
          {"step_length_s", [&](auto& n, auto& f) { read_step_length(r, n, f, s.step_length_s); }},
          {"max_time_s", [&](auto& n, auto& f) { s.max_time_s = r.number(n, f, 1.0, 36000.0, "s"); }},
          {"fuel_model", [&](auto& n, auto& f) { read_fuel(r, n, f, s.fuel); }},
          {"planner", [&](auto& n, auto& f) { read_planner(r, n, f, s.planner); }},
      });
  if (!has_net) throw core::field_error(file.string(), "net_file", "the SUMO net to load", "nothing (field missing)");
  return s;
}

// A YAML double-quoted scalar: names, types and paths are free text
// (a name "a: b", a path with '#' or a leading '['), which written plain
// reads back as something else or not at all (found by
// tests/fuzz/fuzz_scenario.cpp). Control characters cannot occur in what
// load_scenario accepted, but are escaped anyway so that the file stays
// one field per line.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (b < 0x20 || b == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", b);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& file) {
  std::string why = "not found";
  if (!is_file(file, &why)) {
    throw core::InputError(printable(file.string()) + ": scenario file " +
                           (why == "not found" ? why : "cannot be opened (" + why + ")"));
  }
  // The run records the file's name in summary.json, which must be UTF-8.
  if (!valid_utf8(file.string()))
    throw core::InputError(printable(file.string()) + ": scenario file name is not valid UTF-8");
  FieldReader reader(file);
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw core::InputError(file.string() + ":" + std::to_string(e.mark.line + 1) +
                           ": not valid YAML: " + printable(e.msg));
  }
  if (!root.IsDefined() || root.IsNull()) throw core::InputError(file.string() + ": scenario file is empty");
  return parse(reader, root, file);
}

std::string scenario_to_yaml(const Scenario& s) {
  std::ostringstream y;
  y.precision(17);  // doubles survive the round trip exactly
  auto list = [&](const auto& items) {
    y << "[";
    for (std::size_t i = 0; i < items.size(); ++i) y << (i ? ", " : "") << items[i];
    y << "]\n";
  };
  y << "name: " << quoted(s.name) << "\n";
  y << "net_file: " << quoted(std::filesystem::absolute(s.net_file).string()) << "\n";
  std::vector<std::string> additional;
  for (const auto& f : s.additional_files) additional.push_back(quoted(std::filesystem::absolute(f).string()));
  y << "additional_files: ";
  list(additional);
  y << "road_edge: " << quoted(s.road_edge) << "\n"
    << "road_origin_m: " << s.road_origin_m << "\n"
    << "speed_preferences_mps: ";
  list(s.speed_preferences_mps);
  y << "cav_spacing_m: " << s.cav_spacing_m << "\n"
    << "cav_start_speed_mps: " << s.cav_start_speed_mps << "\n"
    << "cav_start_lane: " << s.cav_start_lane << "\n"
    << "cav_type: " << quoted(s.cav_type_id) << "\n"
    << "travel_distance_m: " << s.travel_distance_m << "\n"
    << "impeding_vehicle:\n"
    << "  enabled: " << (s.impeding.enabled ? "true" : "false") << "\n"
    << "  start_m: " << s.impeding.start_m << "\n"
    << "  max_speed_mps: " << s.impeding.max_speed_mps << "\n"
    << "  start_speed_mps: " << s.impeding.start_speed_mps << "\n"
    << "  lane: " << s.impeding.lane << "\n"
    << "  type: " << quoted(s.impeding.type_id) << "\n"
    << traffic_to_yaml(s.traffic) << "step_length_s: " << s.step_length_s << "\n"
    << "max_time_s: " << s.max_time_s << "\n"
    << "fuel_model:\n"
    << "  p0_g_per_s: " << s.fuel.p0_g_per_s << "\n"
    << "  p1_g_s2_per_m2: " << s.fuel.p1_g_s2_per_m2 << "\n"
    << "  beta_per_m: " << s.fuel.beta_per_m << "\n"
    << "  rolling_resistance: " << s.fuel.rolling_resistance << "\n"
    << "  u_max_mps2: " << s.fuel.u_max_mps2 << "\n";
  const MpcOverrides& m = s.planner;
  std::ostringstream planner;
  planner.precision(17);
  if (m.horizon_steps) planner << "  horizon_steps: " << *m.horizon_steps << "\n";
  if (m.lane_weight) planner << "  lane_weight: " << *m.lane_weight << "\n";
  if (m.chance_alpha) planner << "  chance_alpha: " << *m.chance_alpha << "\n";
  if (m.chance_error_scale) planner << "  chance_error_scale: " << *m.chance_error_scale << "\n";
  if (m.gne_rounds) planner << "  gne_iterations: " << *m.gne_rounds << "\n";
  if (!planner.str().empty()) y << "planner:\n" << planner.str();
  return y.str();
}

std::filesystem::path default_scenario_file() {
  return std::filesystem::path(GNEP_DATA_DIR) / "scenarios" / "paper_1.yaml";
}

std::filesystem::path default_mixed_scenario_file() {
  return std::filesystem::path(GNEP_DATA_DIR) / "scenarios" / "mixed_16.yaml";
}

std::string cav_id(std::size_t index) { return "cav" + std::to_string(index + 1); }

}  // namespace gnep::cosim
