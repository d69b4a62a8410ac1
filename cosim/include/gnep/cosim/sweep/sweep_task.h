#pragma once
// One task of a sweep submitted to Slurm (`gnep-cosim sweep-task`, what the
// array's job script runs): the run on line INDEX of the task map, in its
// own process, exactly as the local engine runs it. A run that fails, or
// is stopped by SIGTERM (scancel, the time limit, preemption), leaves
// failed.json with the Slurm job ids of the task.
#include <cstddef>
#include <filesystem>

namespace gnep::cosim {

struct SweepTaskRequest {
  std::filesystem::path sweep_dir;
  std::filesystem::path task_map;
  std::size_t index = 0;
};

// 0 when the run is complete (or already was), 1 when it failed, 143 when
// SIGTERM stopped it. Throws core::InputError for a bad request.
int run_sweep_task(const SweepTaskRequest& request);

}  // namespace gnep::cosim
