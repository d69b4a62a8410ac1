#pragma once
// How a run reaches SUMO: embedded libsumo (default), sumo-gui over TraCI
// (--gui), or a SUMO already running that other TraCI clients share (--traci).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "gnep/cosim/loop/scenario.h"
#include "gnep/cosim/sumo/sumo_connection.h"

namespace gnep::cosim {

enum class SumoMode { kEmbedded, kGui, kJoin };

struct SumoEndpoint {
  SumoMode mode = SumoMode::kEmbedded;
  std::string host;
  int port = 0;
  int order = 1;  // place among the clients of a shared SUMO
};

// Parses "HOST:PORT"; throws core::InputError naming the option.
SumoEndpoint parse_traci_endpoint(const std::string& text);

// SUMO's options for a scenario. log_file receives SUMO's warnings and errors;
// route_file (empty: none) holds the background traffic's flows.
SumoArgs sumo_args(const Scenario& scenario, std::uint64_t seed, const std::filesystem::path& log_file,
                   const std::filesystem::path& route_file = {});

std::unique_ptr<SumoConnection> connect_sumo(const SumoEndpoint& endpoint, const SumoArgs& args);

}  // namespace gnep::cosim
