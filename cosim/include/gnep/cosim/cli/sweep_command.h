#pragma once
// `gnep-cosim sweep`: every (sub-scenario, planner, trial) in its own process,
// J at a time, resumable, and the tables of the results.
#include <string>
#include <vector>

namespace gnep::cosim {

std::string sweep_command_help();
int sweep_command(const std::vector<std::string>& args);

}  // namespace gnep::cosim
