#pragma once
// `gnep-cosim sweep-status DIR`: how far a sweep is, from its run
// directories, whichever engine runs it; for a sweep submitted to Slurm also
// what Slurm says of its jobs.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gnep::cosim {

struct SlurmSweepStatus {
  int submission = 0;
  std::filesystem::path dir;
  std::vector<std::string> array_job_ids;
  std::string collect_job_id;
  int queued = 0;             // array tasks waiting
  int running = 0;            // array tasks running
  std::string collect_state;  // PENDING, RUNNING, COMPLETED, ... or "" when Slurm no longer knows
  std::string error;          // why Slurm could not be asked, when it could not
};

struct SweepStatus {
  std::filesystem::path dir;
  int done = 0;
  int failed = 0;
  int pending = 0;
  std::vector<std::string> failures;  // "SCENARIO/PLANNER/trialK: why; FILE"
  std::optional<SlurmSweepStatus> slurm;
};

// For a Slurm sweep this first records Slurm's state in the failed.json of
// finished tasks that left none (as the collect job does). Throws
// core::InputError when DIR is no sweep.
SweepStatus sweep_status(const std::filesystem::path& dir);
std::string format_sweep_status(const SweepStatus& status);

// One line on why a run failed, from its failed.json.
std::string failure_reason(const std::filesystem::path& failed_json);

}  // namespace gnep::cosim
