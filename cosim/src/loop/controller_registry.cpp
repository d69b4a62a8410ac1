#include "gnep/core/input_error.h"
#include "gnep/cosim/loop/controller.h"
#include "gnep/cosim/loop/mpc_controller.h"
#include "sumo_controller.h"

namespace gnep::cosim {
namespace {

planner::SolverKind solver_kind(const std::string& name) {
  try {
    return planner::parse_solver_kind(name);
  } catch (const std::invalid_argument&) {
    throw core::field_error("command line", "--solver", "bnb, bonmin or enumeration", "'" + name + "'");
  }
}

}  // namespace

MpcControllerOptions mpc_controller_options(const std::string& name, const PlannerConfig& config) {
  if (config.plant != "tracker" && config.plant != "ideal") {
    throw core::field_error("command line", "--plant", "tracker or ideal", "'" + config.plant + "'");
  }
  MpcControllerOptions options;
  options.plant = config.plant;
  options.planner.solver = solver_kind(config.solver);
  if (config.solver_time_limit_s > 0) options.planner.solver_settings.time_limit_s = config.solver_time_limit_s;
  options.planner.best_response_iterations = config.gne_iterations;
  options.planner.channel.latency_steps = config.v2v_latency_steps;
  options.planner.channel.loss_probability = config.v2v_loss_probability;
  options.planner.dump_directory = config.dump_miqp_dir;
  options.planner.share_intentions = name == "gnep";
  return options;
}

std::vector<std::string> controller_names() { return {"gnep", "baseline", "sumo"}; }

std::unique_ptr<CavController> make_controller(const std::string& name, const PlannerConfig& config) {
  if (name == "sumo") return std::make_unique<SumoController>();
  // Both run the same MIQP MPC; the baseline shares no intentions and
  // predicts every neighbour with the planner's prediction model (13)-(16).
  if (name == "gnep" || name == "baseline") {
    return std::make_unique<MpcController>(name, mpc_controller_options(name, config));
  }
  std::string known;
  for (const auto& n : controller_names()) known += (known.empty() ? "" : ", ") + n;
  throw core::field_error("command line", "--planner", "one of: " + known, "'" + name + "'");
}

}  // namespace gnep::cosim
