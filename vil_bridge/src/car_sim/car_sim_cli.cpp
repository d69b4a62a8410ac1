#include "gnep/vil/car_sim/car_sim_cli.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>

#include "gnep/core/input_error.h"
#include "gnep/vil/pose_measurement.h"

namespace gnep::vil::car_sim {
namespace {

constexpr const char* kWhere = "command line";

struct Option {
  const char* name;
  const char* value_name;  // nullptr: a flag
  const char* help;
};

const std::vector<Option>& options() {
  static const std::vector<Option> list = {
      {"--poses-to", "udp://ADDR:PORT", "where the bridge listens for poses (required)"},
      {"--commands-on", "udp://ADDR:PORT", "where the car listens for the bridge's commands (required)"},
      {"--key-file", "FILE", "the shared key, hexadecimal, >= 32 bytes (required; see PROTOCOL.md)"},
      {"--sender-id", "N", "the car's sender id in the pose messages (default 1)"},
      {"--seed", "N", "seed of the plant's process noise (default 1)"},
      {"--pose-rate-hz", "R", "poses per second, in (0, 100] (default 20)"},
      {"--road-origin", "X,Y", "net x, y (m) of the right lane's centre at road s = 0 (default 20,-4.8)"},
      {"--road-heading-deg", "D", "direction of the road, degrees counter-clockwise from +x (default 0)"},
      {"--lane-width", "M", "lane width in metres (default 3.2)"},
      {"--idle-timeout", "S", "stop after S seconds without a valid command once started (default 5)"},
      {"--max-time", "S", "stop after S seconds in all (default 600)"},
      {"--obd-pty", "PATH", "emulate the car's ELM327 OBD-II adapter on a pty linked at PATH (MAF, lambda,\n"
                            "load, speed, rpm from the car's (17) fuel; gnep-cosim vil --obd PATH reads it)"},
      {"--fuel-log", "FILE", "the car's own drive and (17) fuel, CSV on the monotonic clock\n"
                             "(time_s,speed_mps,accel_mps2,fuel_rate_g_per_s,fuel_g)"},
      {"--help", nullptr, "this text"},
  };
  return list;
}

std::string quoted(const std::string& text) { return "'" + text + "'"; }

std::optional<double> to_double(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  return value;
}

// A number in (lo, hi] (lo_open) or [lo, hi].
double number(const std::string& option, const std::string& text, double lo, double hi, bool lo_open) {
  auto fmt = [](double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  const std::string expected =
      "a number in " + std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]";
  const std::optional<double> value = to_double(text);
  if (!value || (lo_open ? *value <= lo : *value < lo) || *value > hi) {
    throw core::field_error(kWhere, option, expected, quoted(text));
  }
  return *value;
}

unsigned long long whole_number(const std::string& option, const std::string& text, unsigned long long hi) {
  const std::string expected = "a whole number in [0, " + std::to_string(hi) + "]";
  if (text.empty() || !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    throw core::field_error(kWhere, option, expected, quoted(text));
  }
  errno = 0;
  const unsigned long long value = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE || value > hi) throw core::field_error(kWhere, option, expected, quoted(text));
  return value;
}

tracker::CartesianPoint point(const std::string& option, const std::string& text) {
  const std::string expected = "X,Y: two numbers (net x and y in metres, each within +-1e7) separated by a comma";
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos) throw core::field_error(kWhere, option, expected, quoted(text));
  const std::optional<double> x = to_double(text.substr(0, comma));
  const std::optional<double> y = to_double(text.substr(comma + 1));
  if (!x || !y || std::abs(*x) > kMaxAbsNetCoordinate_m || std::abs(*y) > kMaxAbsNetCoordinate_m) {
    throw core::field_error(kWhere, option, expected, quoted(text));
  }
  return {*x, *y};
}

}  // namespace

std::string car_sim_usage() {
  std::string out =
      "usage: gnep-car-sim --poses-to udp://ADDR:PORT --commands-on udp://ADDR:PORT --key-file FILE [options]\n\n"
      "The car emulator of the vehicle-in-the-loop bridge: a simulated car (kinematic model (20), noise)\n"
      "driven by the car-side lane-change logic and NMPC, sending its pose to the bridge over UDP and\n"
      "taking the bridge's commands (vil_bridge/PROTOCOL.md). It sends nothing until the first command;\n"
      "it stops by itself once commands stop coming (--idle-timeout), after --max-time, or on\n"
      "SIGINT/SIGTERM, and prints a one-line summary. Exit status 0; 2 for bad options or files.\n\n"
      "options:\n";
  for (const Option& o : options()) {
    std::string left = std::string("  ") + o.name + (o.value_name ? std::string(" ") + o.value_name : "");
    if (left.size() < 34) left.resize(34, ' ');
    else left += "\n" + std::string(34, ' ');
    std::string help = o.help;
    for (std::size_t at = help.find('\n'); at != std::string::npos; at = help.find('\n', at + 1)) {
      help.insert(at + 1, std::string(34, ' '));
    }
    out += left + help + "\n";
  }
  return out;
}

CarSimCommandLine parse_car_sim_command_line(const std::vector<std::string>& args) {
  std::map<std::string, std::string> given;
  CarSimCommandLine out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto spec = std::find_if(options().begin(), options().end(), [&](const Option& o) { return arg == o.name; });
    if (spec == options().end()) {
      throw core::InputError(std::string(kWhere) + ": unknown option " + quoted(arg) + " (see gnep-car-sim --help)");
    }
    if (spec->value_name == nullptr) {
      out.help = true;
      continue;
    }
    if (i + 1 >= args.size()) {
      throw core::field_error(kWhere, arg, std::string("a value ") + spec->value_name, "nothing");
    }
    if (!given.emplace(arg, args[i + 1]).second) {
      throw core::field_error(kWhere, arg, "the option once", "it twice");
    }
    ++i;
  }
  if (out.help) return out;

  CarSimConfig& c = out.config;
  for (const char* required : {"--poses-to", "--commands-on", "--key-file"}) {
    if (!given.count(required)) {
      const auto& spec = *std::find_if(options().begin(), options().end(),
                                       [&](const Option& o) { return std::string(required) == o.name; });
      throw core::field_error(kWhere, required, std::string(spec.value_name) + ", " + spec.help, "nothing");
    }
  }
  c.poses_to = parse_udp_address(given["--poses-to"], "command line (--poses-to)");
  c.commands_on = parse_udp_address(given["--commands-on"], "command line (--commands-on)");
  c.key_file = given["--key-file"];
  if (c.key_file.empty()) throw core::field_error(kWhere, "--key-file", "a file name", "''");
  auto has = [&](const char* name) { return given.count(name) > 0; };
  if (has("--sender-id")) {
    c.sender_id = static_cast<std::uint32_t>(
        whole_number("--sender-id", given["--sender-id"], std::numeric_limits<std::uint32_t>::max()));
  }
  if (has("--seed")) {
    c.seed = whole_number("--seed", given["--seed"], std::numeric_limits<std::uint64_t>::max());
  }
  if (has("--pose-rate-hz")) c.pose_rate_hz = number("--pose-rate-hz", given["--pose-rate-hz"], 0.0, 100.0, true);
  if (has("--road-origin")) c.road.origin = point("--road-origin", given["--road-origin"]);
  if (has("--road-heading-deg")) {
    c.road.heading_deg = number("--road-heading-deg", given["--road-heading-deg"], -360.0, 360.0, false);
  }
  if (has("--lane-width")) c.road.lane_width_m = number("--lane-width", given["--lane-width"], 0.0, 10.0, true);
  if (has("--idle-timeout")) c.idle_timeout_s = number("--idle-timeout", given["--idle-timeout"], 0.0, 86400.0, true);
  if (has("--max-time")) c.max_time_s = number("--max-time", given["--max-time"], 0.0, 1e6, true);
  for (auto [option, target] : {std::pair{"--obd-pty", &c.obd_pty}, std::pair{"--fuel-log", &c.fuel_log}}) {
    if (!has(option)) continue;
    *target = given[option];
    if (target->empty()) throw core::field_error(kWhere, option, "a file name", "''");
  }
  return out;
}

}  // namespace gnep::vil::car_sim
