#pragma once
// The command-line faces of a sweep's steps, which any engine and any user
// can call on a sweep directory:
//   gnep-cosim sweep-collect DIR    tables and figures from the run directories
//   gnep-cosim sweep-status DIR     done / failed / pending (and Slurm's view)
//   gnep-cosim sweep-task ...       one Slurm array task (what the job script runs)
#include <string>
#include <vector>

namespace gnep::cosim {

int sweep_collect_command(const std::vector<std::string>& args);
int sweep_status_command(const std::vector<std::string>& args);
int sweep_task_command(const std::vector<std::string>& args);

}  // namespace gnep::cosim
