#include "gnep/cosim/sweep/slurm_engine.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <regex>
#include <thread>

#include "gnep/core/input_error.h"
#include "gnep/cosim/output/atomic_file.h"
#include "gnep/cosim/sweep/slurm_client.h"
#include "gnep/cosim/sweep/slurm_submission.h"
#include "gnep/cosim/sweep/stop_signals.h"
#include "gnep/cosim/sweep/sweep_collect.h"
#include "gnep/cosim/sweep/sweep_progress.h"
#include "gnep/cosim/sweep/sweep_runs.h"

namespace gnep::cosim {
namespace {

// How often --wait looks at the run directories and asks squeue. squeue is
// a call into slurmctld, which sites ask users not to make every instant;
// 2 s keeps the progress line within a couple of seconds of the truth.
constexpr std::chrono::milliseconds kPollInterval{2000};
// Consecutive failed squeue calls (about a minute) after which --wait gives
// up: Slurm is unreachable, though the jobs may go on.
constexpr int kMaxSqueueFailures = 30;

std::string env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

bool matches(const std::string& text, const char* pattern) { return std::regex_match(text, std::regex(pattern)); }

std::string checked(const core::ParsedOptions& parsed, const std::string& option, const char* pattern,
                    const std::string& expected) {
  const auto value = parsed.get(option);
  if (!value) return "";
  if (!matches(*value, pattern)) throw core::field_error("command line", option, expected, "'" + *value + "'");
  return *value;
}

std::vector<std::string> checked_sbatch_args(const core::ParsedOptions& parsed) {
  std::vector<std::string> args = parsed.get_all("--slurm-sbatch-arg");
  for (const auto& a : args) {
    const bool ours = a.rfind("--array", 0) == 0 || a.rfind("--dependency", 0) == 0 || a.rfind("--parsable", 0) == 0 ||
                      a.rfind("-a", 0) == 0 || a.rfind("-d", 0) == 0;
    if (a.empty() || a[0] != '-' || a.find('\n') != std::string::npos || ours) {
      throw core::field_error("command line", "--slurm-sbatch-arg",
                              "one sbatch option such as --account=NAME (not --array, --dependency or --parsable, "
                              "which the sweep sets)",
                              "'" + a + "'");
    }
  }
  return args;
}

SlurmScriptContext script_context(const SweepOptions& options, const SlurmSubmission& submission,
                                  const SlurmOptions& slurm, bool figures) {
  SlurmScriptContext c;
  c.program = self_path();
  c.sweep_dir = options.out_dir;
  c.submission_dir = submission.dir;
  c.slurm_bin_dir = slurm_bin_dir();
  c.slurm_conf = env_or_empty("SLURM_CONF");
  c.sumo_home = env_or_empty("SUMO_HOME");
  c.figures = figures;
  c.options = slurm;
  return c;
}

// A second submission while one is queued would run the same runs twice.
void refuse_if_active(const std::filesystem::path& dir) {
  const auto previous = latest_submission(dir);
  if (!previous || previous->job_ids().empty()) return;
  const auto queued = slurm_queued(previous->job_ids());
  if (queued && queued->empty()) return;
  std::string ids;
  for (const auto& id : previous->job_ids()) ids += (ids.empty() ? "" : ",") + id;
  throw core::InputError(dir.string() + ": submission " + std::to_string(previous->number) + " (jobs " + ids + ") is " +
                         (queued ? "still queued or running" : "of unknown state (squeue failed)") +
                         "; wait for it (gnep-cosim sweep-status " + dir.string() + ") or scancel " + ids + " first");
}

std::string submit(SlurmSubmission& submission, const std::vector<std::string>& args) {
  submission.commands.push_back(shell_command([&] {
    std::vector<std::string> argv = {"sbatch", "--parsable"};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }()));
  const std::string id = slurm_submit(args);
  submission.commands.back() += "   # -> job " + id;
  return id;
}

// Submits every array, then the collect job; jobs.json is rewritten after
// each answer so that a failure half-way still leaves what was submitted.
void submit_jobs(SlurmSubmission& submission, const SlurmScriptContext& context) {
  const bool chained = context.options.max_running > 0;
  std::string previous;
  for (auto& array : submission.arrays) {
    array.job_id = submit(submission, array_sbatch_args(context, array, chained ? previous : ""));
    previous = array.job_id;
    write_submission_jobs(submission);
  }
  submission.collect_job_id = submit(submission, collect_sbatch_args(context, submission.arrays));
  write_submission_jobs(submission);
}

void print_submitted(const SlurmSubmission& s, const std::filesystem::path& dir) {
  std::string arrays, ids;
  for (const auto& a : s.arrays) {
    arrays += (arrays.empty() ? "" : ", ") + a.job_id + " (" + std::to_string(a.count) + " tasks)";
    ids += a.job_id + ",";
  }
  ids += s.collect_job_id;
  std::cout << "sweep: submitted " << s.task_runs.size() << " run(s) to Slurm: array job"
            << (s.arrays.size() > 1 ? "s " : " ") << arrays << ", then collect job " << s.collect_job_id << "\n"
            << "sweep: job scripts, task map and logs in " << s.dir.string() << "\n"
            << "sweep: follow with   squeue -j " << ids << "   or   gnep-cosim sweep-status " << dir.string() << "\n"
            << "sweep: the tables are " << (dir / "table.md").string() << " and " << (dir / "table.csv").string()
            << " once job " << s.collect_job_id << " has run\n";
}

// Follows a submission to its end with the local engine's progress line.
class SubmissionWatcher {
 public:
  SubmissionWatcher(const SlurmSubmission& submission, std::vector<SweepJob> task_jobs, int total)
      : submission_(submission),
        task_jobs_(std::move(task_jobs)),
        reported_(task_jobs_.size(), false),
        progress_(total, total - static_cast<int>(task_jobs_.size())) {}

  // 0, 1 (failed runs, or the collect job failed) or 130 (stopped waiting).
  int run() {
    const StopSignals stop;
    int squeue_failures = 0;
    bool arrays_ended = false;
    while (true) {
      report_finished_runs();
      const auto queued = slurm_queued(submission_.job_ids());
      squeue_failures = queued ? 0 : squeue_failures + 1;
      if (squeue_failures >= kMaxSqueueFailures) return gave_up("squeue has failed for a minute");
      if (queued) {
        if (!arrays_ended && !any_array_queued(*queued)) {
          arrays_ended = true;
          // The collect job records Slurm's states too; doing it here as well
          // lets the progress line count the tasks that left nothing.
          try {
            record_slurm_outcomes(submission_, task_jobs_, submission_records(submission_));
          } catch (const SlurmError& e) {
            std::cerr << "\nsweep: " << e.what() << "\n";
          }
          report_finished_runs();
        }
        if (arrays_ended && queued->empty()) break;
      }
      for (auto until = std::chrono::steady_clock::now() + kPollInterval; std::chrono::steady_clock::now() < until;) {
        if (StopSignals::requested()) return gave_up("interrupted");
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        progress_.redraw();
      }
    }
    progress_.finish();
    return outcome();
  }

 private:
  void report_finished_runs() {
    for (std::size_t i = 0; i < task_jobs_.size(); ++i) {
      if (reported_[i]) continue;
      const SweepJob& job = task_jobs_[i];
      // A stat first: reading job.json of every waiting run each poll would
      // load a shared filesystem for nothing.
      if (!std::filesystem::exists(job.run_dir / "summary.json") &&
          !std::filesystem::exists(job.run_dir / "failed.json")) {
        continue;
      }
      const RunState state = run_state(job);
      if (state == RunState::kPending) continue;
      reported_[i] = true;
      progress_.run_finished(state == RunState::kDone, run_label(job));
    }
  }

  bool any_array_queued(const std::vector<SlurmQueued>& queued) const {
    for (const auto& q : queued) {
      if (q.job_id != submission_.collect_job_id) return true;
    }
    return false;
  }

  int gave_up(const std::string& why) {
    progress_.finish();
    std::cerr << "sweep: stopped waiting (" << why << "); the jobs go on. Follow them with gnep-cosim sweep-status "
              << submission_.dir.parent_path().parent_path().string() << "\n";
    return why == "interrupted" ? 130 : 1;
  }

  int outcome() const {
    const auto collect = slurm_job_records(submission_.collect_job_id);
    const std::string state = collect.empty() ? "UNKNOWN" : collect.front().state;
    const auto sweep_dir = submission_.dir.parent_path().parent_path();
    if (state != "COMPLETED") {
      std::cerr << "sweep: collect job " << submission_.collect_job_id << " ended " << state << "; see "
                << (submission_.dir / "logs").string() << "; gnep-cosim sweep-collect " << sweep_dir.string()
                << " writes the tables by hand\n";
      return 1;
    }
    std::cout << "sweep: wrote " << (sweep_dir / "table.md").string() << " and " << (sweep_dir / "table.csv").string()
              << " (collect job " << submission_.collect_job_id << ")\n";
    const long failures = std::count_if(task_jobs_.begin(), task_jobs_.end(),
                                        [](const SweepJob& j) { return run_state(j) != RunState::kDone; });
    if (failures > 0) {
      std::cerr << "sweep: " << failures << " run(s) failed; see failed.json and run.log in their folders\n";
      return 1;
    }
    return 0;
  }

  const SlurmSubmission& submission_;
  std::vector<SweepJob> task_jobs_;
  std::vector<bool> reported_;
  SweepProgress progress_;
};

}  // namespace

const std::vector<core::OptionSpec>& slurm_option_specs() {
  static const std::vector<core::OptionSpec> specs = {
      {"--engine", "local|slurm",
       "local: J processes on this machine (default); slurm: a Slurm job\n"
       "array, one task per incomplete run, and a collect job after it;\n"
       "DIR must be on a filesystem the cluster's nodes share"},
      {"--slurm-partition", "NAME", "partition of the sweep's jobs (default: the cluster's default)"},
      {"--slurm-time", "TIME",
       "time limit per run, in sbatch's form (MM, HH:MM:SS, D-HH:MM...)\n"
       "(default: the partition's)"},
      {"--slurm-mem", "SIZE", "memory per run, e.g. 2G (default: the partition's)"},
      {"--slurm-max-running", "N", "at most N runs at a time (the array's %N throttle)"},
      {"--slurm-sbatch-arg", "ARG", "one more sbatch option for every job, e.g. --account=NAME\n(repeatable)"},
      {"--wait", "",
       "with --engine slurm: follow the jobs to the end with the progress\n"
       "line and the local engine's exit status"},
  };
  return specs;
}

SlurmOptions parse_slurm_options(const core::ParsedOptions& parsed) {
  SlurmOptions o;
  o.partition =
      checked(parsed, "--slurm-partition", "[A-Za-z0-9_.,-]+", "a partition name (or a comma-separated list)");
  o.time = checked(parsed, "--slurm-time", "([0-9]+-)?[0-9]+(:[0-9]+){0,2}|UNLIMITED|INFINITE",
                   "a time limit as sbatch takes it: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS");
  o.mem = checked(parsed, "--slurm-mem", "[0-9]+[KMGT]?", "a size such as 2048, 500M or 2G");
  if (auto n = parsed.get("--slurm-max-running"))
    o.max_running = static_cast<int>(core::parse_count("--slurm-max-running", *n, 1, 1000000));
  o.sbatch_args = checked_sbatch_args(parsed);
  o.wait = parsed.has("--wait");
  return o;
}

void check_slurm_sweep_dir(const std::filesystem::path& dir) {
  const std::string text = dir.string();
  if (!dir.is_absolute() || text.find_first_of(" \t\n%'\"\\") != std::string::npos) {
    throw core::field_error("command line", "--out", "with --engine slurm, a folder without spaces, quotes or '%'",
                            "'" + text + "'");
  }
}

int run_sweep_on_slurm(const SweepOptions& options, const std::vector<SweepJob>& plan, const SlurmOptions& slurm,
                       bool figures) {
  const auto& dir = options.out_dir;
  refuse_if_active(dir);
  const std::vector<SweepRecord> records = read_sweep_records(plan);
  const std::vector<std::size_t> pending = incomplete_runs(records);
  if (pending.empty()) {
    std::cerr << "sweep: all " << plan.size() << " runs already complete; nothing to submit\n";
    collect_sweep(dir, CollectOptions{figures});
    return 0;
  }
  SlurmSubmission submission = new_submission(dir);
  std::vector<SweepJob> task_jobs;
  for (std::size_t i : pending) {
    prepare_run_dir(plan[i]);
    task_jobs.push_back(plan[i]);
    submission.task_runs.push_back(plan[i].run_dir.lexically_relative(dir));
  }
  write_file_atomically(submission.task_map_file(), format_task_map(submission.task_runs));
  const SlurmScriptContext context = script_context(options, submission, slurm, figures);
  write_file_atomically(task_script_file(context), task_script(context));
  write_file_atomically(collect_script_file(context), collect_script(context));
  submission.arrays = split_into_arrays(task_jobs.size(), slurm_max_array_size());
  if (!slurm.wait && records.size() > pending.size()) {  // --wait's progress line says it
    std::cerr << "sweep: " << records.size() - pending.size() << " of " << records.size()
              << " runs already complete, skipped\n";
  }
  submit_jobs(submission, context);
  print_submitted(submission, dir);
  if (!slurm.wait) return 0;
  return SubmissionWatcher(submission, task_jobs, static_cast<int>(plan.size())).run();
}

}  // namespace gnep::cosim
