#pragma once
// `gnep-cosim solve FILE --solver NAME`: solves one recorded MIQP instance
// (planner/'s instance format, written by `run --dump-miqp DIR`) and prints
// status, objective, gap and time.
#include <string>
#include <vector>

namespace gnep::planner {

// The exit status when the instance was read but no solution was found
// (2 is bad input, 1 a failure of the program, as for every command).
inline constexpr int kExitNoSolution = 3;

std::string solve_command_help();
int solve_command(const std::vector<std::string>& args);

}  // namespace gnep::planner
