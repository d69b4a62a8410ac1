#include "gnep/cosim/sweep/sweep_status.h"

#include <sstream>

#include "gnep/cosim/sweep/slurm_client.h"
#include "gnep/cosim/sweep/slurm_submission.h"
#include "gnep/cosim/sweep/sweep_runs.h"

namespace gnep::cosim {
namespace {

SlurmSweepStatus slurm_status(const SlurmSubmission& submission, const std::vector<SweepJob>& plan,
                              const std::filesystem::path& dir) {
  SlurmSweepStatus s;
  s.submission = submission.number;
  s.dir = submission.dir;
  for (const auto& a : submission.arrays) s.array_job_ids.push_back(a.job_id);
  s.collect_job_id = submission.collect_job_id;
  if (submission.job_ids().empty()) {
    s.error = "nothing was submitted (sbatch failed?)";
    return s;
  }
  try {
    record_slurm_outcomes(submission, jobs_of_tasks(submission, plan, dir), submission_records(submission));
    const auto queued = slurm_queued(submission.job_ids());
    if (!queued) throw SlurmError("squeue failed");
    for (const auto& q : *queued) {
      if (q.job_id == submission.collect_job_id) continue;
      (q.state == "PENDING" ? s.queued : s.running) += 1;
    }
    const auto collect = slurm_job_records(submission.collect_job_id);
    if (!collect.empty()) s.collect_state = collect.front().state;
  } catch (const SlurmError& e) {
    s.error = e.what();
  }
  return s;
}

}  // namespace

std::string failure_reason(const std::filesystem::path& failed_json) {
  const auto f = read_json(failed_json);
  if (!f || !f->is_object()) return "failed.json unreadable";
  std::string why;
  if (f->contains("slurm") && (*f)["slurm"].contains("state"))
    why = "Slurm " + (*f)["slurm"]["state"].get<std::string>();
  const int signal = f->value("signal", 0);
  const int exit_status = f->value("exit_status", -1);
  std::string process;
  if (signal != 0)
    process = "signal " + std::to_string(signal);
  else if (exit_status >= 0)
    process = "exit status " + std::to_string(exit_status);
  if (!process.empty()) why += (why.empty() ? "" : ", ") + process;
  return why.empty() ? "no result" : why;
}

SweepStatus sweep_status(const std::filesystem::path& dir) {
  SweepStatus status;
  status.dir = dir;
  const std::vector<SweepJob> plan = make_sweep_plan(read_sweep_manifest(dir));
  // Slurm first: it may write failed.json for tasks that left nothing.
  if (const auto submission = latest_submission(dir)) status.slurm = slurm_status(*submission, plan, dir);
  for (const auto& job : plan) {
    switch (run_state(job)) {
      case RunState::kDone:
        ++status.done;
        break;
      case RunState::kPending:
        ++status.pending;
        break;
      case RunState::kFailed:
        ++status.failed;
        status.failures.push_back(run_label(job) + ": " + failure_reason(job.run_dir / "failed.json") + "; " +
                                  (job.run_dir / "failed.json").string());
        break;
    }
  }
  return status;
}

std::string format_sweep_status(const SweepStatus& s) {
  std::ostringstream out;
  out << "sweep " << s.dir.string() << ": " << s.done + s.failed + s.pending << " runs, " << s.done << " done, "
      << s.failed << " failed, " << s.pending << " pending\n";
  if (s.slurm) {
    const SlurmSweepStatus& sl = *s.slurm;
    out << "slurm: submission " << sl.submission << " (" << sl.dir.string() << "): array job";
    for (const auto& id : sl.array_job_ids) out << " " << id;
    out << ", collect job " << (sl.collect_job_id.empty() ? "none" : sl.collect_job_id);
    if (!sl.error.empty()) {
      out << "; Slurm not asked: " << sl.error << "\n";
    } else {
      out << "; " << sl.running << " task(s) running, " << sl.queued << " queued; collect job "
          << (sl.collect_state.empty() ? "no longer known to Slurm" : sl.collect_state) << "\n";
    }
  }
  if (!s.failures.empty()) {
    out << "failed:\n";
    for (const auto& f : s.failures) out << "  " << f << "\n";
  }
  return out.str();
}

}  // namespace gnep::cosim
