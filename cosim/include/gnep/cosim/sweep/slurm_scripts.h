#pragma once
// The job scripts of a Slurm submission and the sbatch command lines that
// submit them. The scripts are meant to be read and run by hand: every path
// in them is absolute, and the programs they start see only the environment
// the script sets, whatever the submitting shell had.
#include <filesystem>
#include <string>
#include <vector>

#include "gnep/cosim/sweep/slurm_submission.h"

namespace gnep::cosim {

// How the sweep's jobs ask Slurm for resources (`gnep-cosim sweep --slurm-*`).
struct SlurmOptions {
  std::string partition;                 // empty: the cluster's default partition
  std::string time;                      // empty: the partition's default time limit
  std::string mem;                       // empty: the partition's default memory
  int max_running = 0;                   // the array's %N throttle; 0: none
  std::vector<std::string> sbatch_args;  // site-specific flags, passed to every sbatch as given
  bool wait = false;
};

struct SlurmScriptContext {
  std::string program;              // the gnep-cosim binary, absolute
  std::filesystem::path sweep_dir;  // absolute
  std::filesystem::path submission_dir;
  std::string slurm_bin_dir;  // where sbatch is; first in the jobs' PATH (scontrol for the collect job)
  std::string slurm_conf;     // the submitter's SLURM_CONF, when set: the jobs talk to the same cluster
  std::string sumo_home;      // the submitter's SUMO_HOME, when set
  bool figures = true;
  SlurmOptions options;
};

std::string task_script(const SlurmScriptContext& context);
std::string collect_script(const SlurmScriptContext& context);

std::filesystem::path task_script_file(const SlurmScriptContext& context);
std::filesystem::path collect_script_file(const SlurmScriptContext& context);

// sbatch arguments (after --parsable) for one array; `after` is the array
// it must wait for (a throttled sweep of several arrays runs them in turn,
// so that the throttle holds for the whole sweep), or empty.
std::vector<std::string> array_sbatch_args(const SlurmScriptContext& context, const SlurmArray& array,
                                           const std::string& after);
// The collect job runs after every array, however its tasks ended.
std::vector<std::string> collect_sbatch_args(const SlurmScriptContext& context, const std::vector<SlurmArray>& arrays);

// One word for sh: 'text' with embedded quotes escaped.
std::string shell_quote(const std::string& text);
std::string shell_command(const std::vector<std::string>& argv);

}  // namespace gnep::cosim
