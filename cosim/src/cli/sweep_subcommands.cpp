#include "gnep/cosim/cli/sweep_subcommands.h"

#include <iostream>

#include "gnep/core/command_line.h"
#include "gnep/core/input_error.h"
#include "gnep/cosim/sweep/slurm_client.h"
#include "gnep/cosim/sweep/slurm_submission.h"
#include "gnep/cosim/sweep/sweep_collect.h"
#include "gnep/cosim/sweep/sweep_plan.h"
#include "gnep/cosim/sweep/sweep_runs.h"
#include "gnep/cosim/sweep/sweep_status.h"
#include "gnep/cosim/sweep/sweep_task.h"

namespace gnep::cosim {
namespace {

const core::OptionSpec kHelp{"--help", "", "this text"};

struct DirAndOptions {
  std::filesystem::path dir;
  core::ParsedOptions parsed;
};

// COMMAND DIR [options]: the sweep directory comes first.
DirAndOptions parse_dir_command(const std::vector<std::string>& args, const std::vector<core::OptionSpec>& specs,
                                const std::string& command) {
  DirAndOptions result;
  std::vector<std::string> rest = args;
  if (!rest.empty() && rest.front().rfind("--", 0) != 0) {
    result.dir = rest.front();
    rest.erase(rest.begin());
  }
  result.parsed = core::parse_options(specs, rest, command);
  if (result.dir.empty() && !result.parsed.has("--help")) {
    throw core::InputError("command line: " + command + " needs a sweep directory (see 'gnep-cosim " + command +
                           " --help')");
  }
  return result;
}

// What Slurm says of the tasks of DIR's current submission, in failed.json;
// without Slurm at hand the tables are written all the same.
void record_slurm_outcomes_if_submitted(const std::filesystem::path& dir) {
  const auto submission = latest_submission(dir);
  if (!submission) return;
  try {
    const auto plan = make_sweep_plan(read_sweep_manifest(dir));
    const int written =
        record_slurm_outcomes(*submission, jobs_of_tasks(*submission, plan, dir), submission_records(*submission));
    if (written > 0) std::cerr << "sweep-collect: recorded Slurm's state in " << written << " failed.json file(s)\n";
  } catch (const SlurmError& e) {
    std::cerr << "sweep-collect: Slurm's view of the tasks not recorded: " << e.what() << "\n";
  }
}

}  // namespace

int sweep_collect_command(const std::vector<std::string>& args) {
  const std::vector<core::OptionSpec> specs = {{"--no-figures", "", "tables only"}, kHelp};
  const auto [dir, parsed] = parse_dir_command(args, specs, "sweep-collect");
  if (parsed.has("--help")) {
    std::cout << "usage: gnep-cosim sweep-collect DIR [--no-figures]\n\n"
                 "Writes DIR/table.md, DIR/table.csv and the figures (DIR/figures/) from the run\n"
                 "directories of the sweep in DIR, as gnep-cosim sweep does at its end. For a sweep\n"
                 "submitted to Slurm it first records Slurm's state in the failed.json of tasks\n"
                 "that ended without a result. Runs without a result are listed in table.md.\n"
                 "Exit status 0 when the tables are written, 2 for bad input.\n\noptions:\n"
              << core::format_options_help(specs);
    return 0;
  }
  record_slurm_outcomes_if_submitted(dir);
  const CollectResult r = collect_sweep(dir, CollectOptions{!parsed.has("--no-figures")});
  std::cout << "sweep-collect: " << r.complete << " of " << r.runs << " runs complete\n";
  return 0;
}

int sweep_status_command(const std::vector<std::string>& args) {
  const std::vector<core::OptionSpec> specs = {kHelp};
  const auto [dir, parsed] = parse_dir_command(args, specs, "sweep-status");
  if (parsed.has("--help")) {
    std::cout << "usage: gnep-cosim sweep-status DIR\n\n"
                 "Counts the runs of the sweep in DIR that are done (a summary.json of their\n"
                 "configuration), failed (failed.json) and pending, for either engine; for a\n"
                 "sweep submitted to Slurm also its jobs' state (squeue, scontrol), recording\n"
                 "Slurm's state in the failed.json of finished tasks that left no result.\n"
                 "Exit status 0 when every run is done, 1 otherwise, 2 for bad input.\n";
    return 0;
  }
  const SweepStatus status = sweep_status(dir);
  std::cout << format_sweep_status(status);
  return status.done == status.done + status.failed + status.pending ? 0 : 1;
}

int sweep_task_command(const std::vector<std::string>& args) {
  const std::vector<core::OptionSpec> specs = {{"--sweep", "DIR", "the sweep directory"},
                                               {"--tasks", "FILE", "the task map (DIR/slurm/N/tasks.tsv)"},
                                               {"--index", "K", "the line of the task map to run"},
                                               kHelp};
  const core::ParsedOptions parsed = core::parse_options(specs, args, "sweep-task");
  if (parsed.has("--help")) {
    std::cout << "usage: gnep-cosim sweep-task --sweep DIR --tasks FILE --index K\n\n"
                 "Runs task K of a sweep submitted to Slurm (what DIR/slurm/N/task.sbatch runs):\n"
                 "the run on line K of the task map, as the local engine runs it. A failure, or\n"
                 "SIGTERM (scancel, time limit), leaves failed.json in the run's folder.\n"
                 "Exit status 0 when the run is complete, 1 when it failed, 143 on SIGTERM.\n\noptions:\n"
              << core::format_options_help(specs);
    return 0;
  }
  for (const char* required : {"--sweep", "--tasks", "--index"}) {
    if (!parsed.has(required)) throw core::InputError(std::string("command line: sweep-task needs ") + required);
  }
  SweepTaskRequest request;
  request.sweep_dir = *parsed.get("--sweep");
  request.task_map = *parsed.get("--tasks");
  request.index = static_cast<std::size_t>(core::parse_count("--index", *parsed.get("--index"), 0, 100000000));
  return run_sweep_task(request);
}

}  // namespace gnep::cosim
