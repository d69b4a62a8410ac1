#pragma once
// `gnep-cosim run`: one scenario with one planner.
#include <string>
#include <vector>

namespace gnep::cosim {

std::string run_command_help();
// Returns the process exit status; throws core::InputError for bad input.
int run_command(const std::vector<std::string>& args);

}  // namespace gnep::cosim
