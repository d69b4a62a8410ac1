#include "cosim/controller.hpp"
#include "cosim/input_error.hpp"
#include "cosim/sumo_controller.hpp"

namespace gnep::cosim {

std::vector<std::string> controller_names() { return {"sumo"}; }

std::unique_ptr<CavController> make_controller(const std::string& name) {
  if (name == "sumo") return std::make_unique<SumoController>();
  std::string known;
  for (const auto& n : controller_names()) known += (known.empty() ? "" : ", ") + n;
  throw field_error("command line", "--planner", "one of: " + known, "'" + name + "'");
}

}  // namespace gnep::cosim
