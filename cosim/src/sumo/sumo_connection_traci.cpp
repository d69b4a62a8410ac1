// SumoConnection over libtraci: SUMO runs in another process and is driven
// over a TraCI socket (sumo-gui for watching live, or a shared SUMO).
#include <libsumo/libtraci.h>

#define BACKEND_CLASS TraciConnection
#define BACKEND_NAME "traci"
#include "sumo_connection_backend.inc"

namespace gnep::cosim {

std::unique_ptr<SumoConnection> start_traci_sumo(const std::string& program, const SumoArgs& args) {
  std::vector<std::string> command = {program};
  command.insert(command.end(), args.begin(), args.end());
  guarded("Simulation::start", [&] { libtraci::Simulation::start(command); });
  return std::make_unique<TraciConnection>();
}

std::unique_ptr<SumoConnection> join_traci_sumo(const std::string& host, int port, int order) {
  guarded("Simulation::init", [&] {
    libtraci::Simulation::init(port, libsumo::DEFAULT_NUM_RETRIES, host);
    libtraci::Simulation::setOrder(order);
  });
  return std::make_unique<TraciConnection>();
}

}  // namespace gnep::cosim
