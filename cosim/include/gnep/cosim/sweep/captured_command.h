#pragma once
// Runs a program to completion and captures what it prints: for the Slurm
// clients (sbatch, squeue, scontrol, scancel), whose output is the answer.
#include <string>
#include <vector>

namespace gnep::cosim {

struct CapturedOutput {
  bool started = false;  // false: the program could not be started (see error)
  int exit_status = -1;  // -1 when a signal ended it
  std::string out;
  std::string err;
  std::string error;  // why it could not be started
  bool ok() const { return started && exit_status == 0; }
};

// argv[0] is looked up in PATH; stdin is /dev/null.
CapturedOutput run_captured(const std::vector<std::string>& argv);

}  // namespace gnep::cosim
