#pragma once
// Slurm through its own client commands (sbatch, squeue, scontrol), and the
// parsing of what they print. Clients find the cluster as they always do:
// /etc/slurm/slurm.conf or SLURM_CONF.
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gnep::cosim {

// A Slurm command failed or could not be started; what() has its message.
class SlurmError : public std::runtime_error {
 public:
  explicit SlurmError(const std::string& message) : std::runtime_error(message) {}
};

// What slurmctld knows of one job or array task (`scontrol -o show job`).
// Tasks still pending inside the array's own record share its JobId and state.
struct SlurmTaskRecord {
  std::string array_job_id;  // empty for a job that is no array task
  int array_task_id = -1;
  std::string job_id;
  std::string state;      // JobState: PENDING, RUNNING, COMPLETED, CANCELLED, TIMEOUT, ...
  std::string exit_code;  // "status:signal"
  std::string reason;
};

// One line per record; a record of several pending array tasks gives one per task.
std::vector<SlurmTaskRecord> parse_scontrol_jobs(const std::string& text);
// "3", "2-5%2", "0,4-6": the task ids; throws std::invalid_argument.
std::vector<int> parse_array_task_ids(const std::string& spec);
// Whether a job in this state will not run again (COMPLETED, FAILED, CANCELLED, TIMEOUT, ...).
bool is_final_slurm_state(const std::string& state);
// `sbatch --parsable` prints "ID" or "ID;CLUSTER"; throws SlurmError otherwise.
std::string parse_sbatch_job_id(const std::string& out);
// MaxArraySize from `scontrol show config`; nullopt when it is not there.
std::optional<std::size_t> parse_max_array_size(const std::string& show_config);

// A job or array task in squeue: "12" or array task "12_3".
struct SlurmQueued {
  std::string job_id;
  int array_task_id = -1;
  std::string state;
};
std::vector<SlurmQueued> parse_squeue(const std::string& text);

// sbatch --parsable ARGS...; the job id. Throws SlurmError with sbatch's message.
std::string slurm_submit(const std::vector<std::string>& args);
// Every record scontrol has of the job (an array: all its tasks); empty
// when slurmctld no longer knows it (MinJobAge). Throws SlurmError when
// Slurm cannot be reached.
std::vector<SlurmTaskRecord> slurm_job_records(const std::string& job_id);
// The jobs among `job_ids` still queued or running (one line per array task);
// nullopt when squeue fails for another reason than jobs it does not know.
std::optional<std::vector<SlurmQueued>> slurm_queued(const std::vector<std::string>& job_ids);
// The cluster's MaxArraySize (Slurm's default, 1001, when it does not say).
std::size_t slurm_max_array_size();
// The folder of the sbatch found in PATH, which the job scripts put first in
// their PATH so that the collect job finds scontrol; empty when there is none.
std::string slurm_bin_dir();

}  // namespace gnep::cosim
