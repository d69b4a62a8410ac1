#include "gnep/cosim/sweep/sweep_task.h"

#include <csignal>
#include <cstdlib>
#include <iostream>

#include "gnep/core/input_error.h"
#include "gnep/cosim/sweep/process_pool.h"
#include "gnep/cosim/sweep/slurm_submission.h"
#include "gnep/cosim/sweep/sweep_runs.h"

namespace gnep::cosim {
namespace {

// The task's own Slurm identity, from the environment Slurm gives it (the
// job script passes it on); null outside Slurm.
nlohmann::json slurm_identity() {
  nlohmann::json slurm = nlohmann::json::object();
  for (const auto& [var, key] : {std::pair<const char*, const char*>{"SLURM_JOB_ID", "job_id"},
                                 {"SLURM_ARRAY_JOB_ID", "array_job_id"},
                                 {"SLURM_ARRAY_TASK_ID", "array_task_id"}}) {
    const char* value = std::getenv(var);
    if (!value || !*value) continue;
    // As scontrol's record has it, so that the collect step's additions agree.
    if (std::string(key) == "array_task_id")
      slurm[key] = std::atoi(value);
    else
      slurm[key] = value;
  }
  return slurm.empty() ? nlohmann::json() : nlohmann::json{{"slurm", slurm}};
}

SweepJob task_job(const SweepTaskRequest& request, const std::vector<SweepJob>& plan) {
  SlurmSubmission submission;
  submission.dir = request.task_map.parent_path();
  submission.task_runs = read_task_map(request.task_map);
  if (request.index >= submission.task_runs.size()) {
    throw core::field_error("command line", "--index",
                            "a task index below " + std::to_string(submission.task_runs.size()) + " (the lines of " +
                                request.task_map.string() + ")",
                            std::to_string(request.index));
  }
  return jobs_of_tasks(submission, plan, request.sweep_dir)[request.index];
}

}  // namespace

int run_sweep_task(const SweepTaskRequest& request) {
  const std::vector<SweepJob> plan = make_sweep_plan(read_sweep_manifest(request.sweep_dir));
  const SweepJob job = task_job(request, plan);
  if (complete_result(job)) {
    std::cout << "sweep-task: " << run_label(job) << " is already complete\n";
    return 0;
  }
  prepare_run_dir(job);
  std::cout << "sweep-task: running " << run_label(job) << " in " << job.run_dir.string() << std::endl;
  ProcessOutcome outcome;
  const bool finished = ProcessPool(1).run(
      {run_spec(job, plan, self_path())}, [&](std::size_t, const ProcessOutcome& o) { outcome = o; }, [] {});
  // Slurm signals the whole process group, so the run may end of the SIGTERM
  // before the pool sees its own.
  if (!finished || outcome.signal == SIGTERM) {
    if (!finished) outcome = ProcessOutcome{-1, SIGTERM, 0.0};
    nlohmann::json extra = slurm_identity();
    extra["stopped_by"] = "SIGTERM: the task was cancelled, reached its time limit or was preempted";
    record_failure(job, outcome, extra);
    std::cout << "sweep-task: " << run_label(job) << " stopped by SIGTERM; failed.json written" << std::endl;
    return 128 + SIGTERM;
  }
  if (outcome.ok() && complete_result(job)) {
    std::cout << "sweep-task: " << run_label(job) << " complete" << std::endl;
    return 0;
  }
  record_failure(job, outcome, slurm_identity());
  std::cout << "sweep-task: " << run_label(job) << " failed (exit status " << outcome.exit_status << ", signal "
            << outcome.signal << "); see " << (job.run_dir / "failed.json").string() << std::endl;
  return 1;
}

}  // namespace gnep::cosim
