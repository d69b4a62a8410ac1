#include "gnep/cosim/loop/sumo_launch.h"

#include "gnep/core/input_error.h"

namespace gnep::cosim {

SumoEndpoint parse_traci_endpoint(const std::string& text) {
  const auto colon = text.rfind(':');
  const std::string expected = "HOST:PORT with PORT in [1, 65535]";
  if (colon == std::string::npos || colon == 0)
    throw core::field_error("command line", "--traci", expected, "'" + text + "'");
  SumoEndpoint endpoint;
  endpoint.mode = SumoMode::kJoin;
  endpoint.host = text.substr(0, colon);
  try {
    std::size_t used = 0;
    endpoint.port = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw core::field_error("command line", "--traci", expected, "'" + text + "'");
  }
  if (endpoint.port < 1 || endpoint.port > 65535)
    throw core::field_error("command line", "--traci", expected, "'" + text + "'");
  return endpoint;
}

SumoArgs sumo_args(const Scenario& scenario, std::uint64_t seed, const std::filesystem::path& log_file,
                   const std::filesystem::path& route_file) {
  SumoArgs args = {"--net-file", scenario.net_file.string()};
  if (!route_file.empty()) args.insert(args.end(), {"--route-files", route_file.string()});
  if (!scenario.additional_files.empty()) {
    std::string files;
    for (const auto& f : scenario.additional_files) files += (files.empty() ? "" : ",") + f.string();
    args.insert(args.end(), {"--additional-files", files});
  }
  args.insert(args.end(), {
                              "--step-length",
                              std::to_string(scenario.step_length_s),
                              "--seed",
                              std::to_string(seed),
                              "--no-step-log",
                              "true",
                              "--duration-log.disable",
                              "true",
                              // Physical contact only (not the car-following minGap), reported, not resolved.
                              "--collision.action",
                              "warn",
                              "--collision.mingap-factor",
                              "0",
                              "--collision.check-junctions",
                              "true",
                              // A stuck vehicle must stay stuck: teleporting it would fake a travel time.
                              "--time-to-teleport",
                              "-1",
                              "--error-log",
                              log_file.string(),
                              "--no-warnings",
                              "true",
                          });
  return args;
}

std::unique_ptr<SumoConnection> connect_sumo(const SumoEndpoint& endpoint, const SumoArgs& args) {
  switch (endpoint.mode) {
    case SumoMode::kEmbedded:
      return start_embedded_sumo(args);
    case SumoMode::kGui: {
      SumoArgs gui = args;
      // Start at once, close at the end, and pace to about real time (0.1 s
      // steps, 100 ms delay) so the run can be watched.
      gui.insert(gui.end(), {"--start", "true", "--quit-on-end", "true", "--delay", "100"});
      return start_traci_sumo("sumo-gui", gui);
    }
    case SumoMode::kJoin:
      return join_traci_sumo(endpoint.host, endpoint.port, endpoint.order);
  }
  throw std::logic_error("unknown SUMO mode");
}

}  // namespace gnep::cosim
