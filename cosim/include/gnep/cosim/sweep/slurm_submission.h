#pragma once
// One submission of a sweep to Slurm, as it lives on the shared filesystem:
//   DIR/slurm/N/tasks.tsv       the task map: task index -> run folder
//   DIR/slurm/N/task.sbatch     the array tasks' job script
//   DIR/slurm/N/collect.sbatch  the collect job's script
//   DIR/slurm/N/jobs.json       the job ids and the sbatch commands
//   DIR/slurm/N/logs/           Slurm's output files
// N counts the submissions of DIR; the highest is the current one.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gnep/cosim/sweep/slurm_client.h"
#include "gnep/cosim/sweep/sweep_plan.h"

namespace gnep::cosim {

// Task k of the array is entry offset + k of the task map. A cluster takes
// arrays of at most MaxArraySize tasks, so a big sweep is several arrays.
struct SlurmArray {
  std::string job_id;  // empty until submitted
  std::size_t offset = 0;
  std::size_t count = 0;
};

std::vector<SlurmArray> split_into_arrays(std::size_t tasks, std::size_t max_array_size);

struct SlurmSubmission {
  std::filesystem::path dir;  // DIR/slurm/N
  int number = 0;
  std::vector<std::filesystem::path> task_runs;  // run folders relative to the sweep directory
  std::vector<SlurmArray> arrays;
  std::string collect_job_id;
  std::vector<std::string> commands;  // the sbatch command lines, shell-quoted

  std::filesystem::path task_map_file() const { return dir / "tasks.tsv"; }
  std::filesystem::path jobs_file() const { return dir / "jobs.json"; }
  std::vector<std::string> job_ids() const;  // the arrays', then the collect job's
};

std::string format_task_map(const std::vector<std::filesystem::path>& task_runs);
// Throws core::InputError naming `where` and the line.
std::vector<std::filesystem::path> parse_task_map(const std::string& text, const std::string& where);
std::vector<std::filesystem::path> read_task_map(const std::filesystem::path& file);

// DIR/slurm/N for the next N, created.
SlurmSubmission new_submission(const std::filesystem::path& sweep_dir);
void write_submission_jobs(const SlurmSubmission& submission);
// The current submission; nullopt when DIR was never submitted.
std::optional<SlurmSubmission> latest_submission(const std::filesystem::path& sweep_dir);

// The plan's job of each task-map entry; throws core::InputError for a run folder
// the plan does not have (DIR/sweep.json changed after the submission).
std::vector<SweepJob> jobs_of_tasks(const SlurmSubmission& submission, const std::vector<SweepJob>& plan,
                                    const std::filesystem::path& sweep_dir);

// Makes failed.json of every task that Slurm has finished without a
// complete result name Slurm's state (CANCELLED, TIMEOUT, FAILED, ...):
// added to what the task wrote, or written when the task left nothing (it
// was cancelled before it started, or killed outright). `records` are
// scontrol's records of the submission's arrays; an array with none is one
// Slurm has forgotten, and its tasks are left alone. Returns how many
// failed.json files it wrote.
int record_slurm_outcomes(const SlurmSubmission& submission, const std::vector<SweepJob>& task_jobs,
                          const std::vector<SlurmTaskRecord>& records);

// Every scontrol record of the submission's arrays.
std::vector<SlurmTaskRecord> submission_records(const SlurmSubmission& submission);

}  // namespace gnep::cosim
