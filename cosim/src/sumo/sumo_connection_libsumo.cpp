// SumoConnection over libsumo: SUMO runs inside this process.
#include <libsumo/libsumo.h>

#define BACKEND_CLASS LibsumoConnection
#define BACKEND_NAME "libsumo"
#include "sumo_connection_backend.inc"

namespace gnep::cosim {

std::unique_ptr<SumoConnection> start_embedded_sumo(const SumoArgs& args) {
  // libsumo keeps its simulation in process-wide state and cannot hold two.
  if (libsumo::Simulation::isLoaded()) {
    throw std::runtime_error(
        "libsumo: a simulation is already running in this process "
        "(libsumo allows one per process)");
  }
  std::vector<std::string> command = {"sumo"};
  command.insert(command.end(), args.begin(), args.end());
  guarded("Simulation::start", [&] { libsumo::Simulation::start(command); });
  return std::make_unique<LibsumoConnection>();
}

}  // namespace gnep::cosim
