#include "gnep/cosim/cli/sweep_command.h"

#include <algorithm>
#include <iostream>
#include <sstream>
#include <thread>

#include "gnep/core/command_line.h"
#include "gnep/core/input_error.h"
#include "gnep/cosim/loop/controller.h"
#include "gnep/cosim/loop/scenario.h"
#include "gnep/cosim/sweep/process_pool.h"
#include "gnep/cosim/sweep/slurm_engine.h"
#include "gnep/cosim/sweep/sweep_collect.h"
#include "gnep/cosim/sweep/sweep_plan.h"
#include "gnep/cosim/sweep/sweep_progress.h"
#include "gnep/cosim/sweep/sweep_runs.h"
#include "gnep/cosim/sweep/sweep_table.h"

namespace gnep::cosim {
namespace {

int default_jobs() {
  const unsigned cores = std::thread::hardware_concurrency();
  return cores == 0 ? 2 : static_cast<int>(cores);
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ",") + i;
  return out;
}

const std::vector<core::OptionSpec>& sweep_options() {
  static const std::vector<core::OptionSpec> specs = {
      {"--out", "DIR",
       "sweep directory (required); a sweep started again in the same\n"
       "DIR skips the runs that are complete"},
      {"--set", "paper|all|penetration",
       "paper: the four sub-scenarios of Table I (default);\nall: the 24 permutations of (17, 14, 11, 8) m/s;\n"
       "penetration: the base scenario's mixed traffic with a share of its\ninserted vehicles CAVs (see "
       "--penetrations)"},
      {"--penetrations", "LIST",
       "with --set penetration: comma-separated shares of CAVs in %,\n"
       "whole numbers in [0, 100] (default: 0,25,50,75,100)"},
      {"--trials", "N", "trials per sub-scenario and planner; trial k has seed SEED + k (default: 3)"},
      {"--jobs", "J", "runs at a time (default: the number of cores, " + std::to_string(default_jobs()) + ")"},
      {"--planners", "LIST",
       "comma-separated planners (default: those this build has of\ngnep,baseline,sumo: " + join(controller_names()) +
           ")"},
      {"--seed", "SEED", "seed of trial 0 (default: 1)"},
      {"--scenario", "FILE",
       "base scenario whose speed preferences are permuted, or whose\nmixed traffic "
       "--set penetration automates (default:\nsumo_nets/scenarios/paper_1.yaml; with "
       "--set penetration mixed_16.yaml)"},
      {"--no-figures", "",
       "skip the figures (DIR/figures/*.png, drawn by tools/plot_figures.py\nwith Debian's /usr/bin/python3 and "
       "matplotlib)"},
      {"--help", "", "this text"},
  };
  static const std::vector<core::OptionSpec> with_slurm = [] {
    std::vector<core::OptionSpec> all(specs.begin(), specs.end() - 1);
    all.insert(all.end(), slurm_option_specs().begin(), slurm_option_specs().end());
    all.push_back(specs.back());
    return all;
  }();
  return with_slurm;
}

std::vector<std::string> parse_planners(const std::string& text) {
  std::vector<std::string> planners;
  std::stringstream in(text);
  for (std::string name; std::getline(in, name, ',');) {
    const auto known = controller_names();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      throw core::field_error("command line", "--planners", "a comma-separated list of " + join(known),
                              "'" + name + "'");
    }
    if (std::find(planners.begin(), planners.end(), name) == planners.end()) planners.push_back(name);
  }
  if (planners.empty()) throw core::field_error("command line", "--planners", "at least one planner", "'" + text + "'");
  return planners;
}

std::vector<std::string> default_planners() {
  std::vector<std::string> planners;
  for (const char* p : {"gnep", "baseline", "sumo"}) {
    const auto known = controller_names();
    if (std::find(known.begin(), known.end(), p) != known.end()) planners.push_back(p);
  }
  return planners;
}

// Whole percentages in [0, 100], each once.
std::vector<int> parse_penetrations(const std::string& text) {
  const std::string expected = "comma-separated whole percentages in [0, 100], each once";
  std::vector<int> percents;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const auto p = static_cast<int>(core::parse_count("--penetrations", item, 0, 100));
    if (std::find(percents.begin(), percents.end(), p) != percents.end()) {
      throw core::field_error("command line", "--penetrations", expected, "'" + text + "' (" + item + " twice)");
    }
    percents.push_back(p);
  }
  if (percents.empty()) throw core::field_error("command line", "--penetrations", expected, "'" + text + "'");
  return percents;
}

SweepOptions parse_sweep_options(const core::ParsedOptions& parsed) {
  SweepOptions options;
  const auto out = parsed.get("--out");
  if (!out) throw core::InputError("command line: sweep needs --out DIR (see 'gnep-cosim sweep --help')");
  options.out_dir = *out;
  options.set = parsed.get("--set").value_or("paper");
  check_sweep_set(options.set, "command line", "--set");
  if (parsed.has("--penetrations")) {
    if (options.set != "penetration") {
      throw core::InputError("command line: option '--penetrations' needs --set penetration");
    }
    options.penetrations_percent = parse_penetrations(*parsed.get("--penetrations"));
  }
  options.trials = static_cast<int>(core::parse_count("--trials", parsed.get("--trials").value_or("3"), 1, 1000));
  options.jobs = static_cast<int>(
      core::parse_count("--jobs", parsed.get("--jobs").value_or(std::to_string(default_jobs())), 1, 256));
  options.planners = parsed.has("--planners") ? parse_planners(*parsed.get("--planners")) : default_planners();
  options.base_seed = core::parse_count("--seed", parsed.get("--seed").value_or("1"), 0, 4294967295ULL);
  const std::filesystem::path default_base =
      options.set == "penetration" ? default_mixed_scenario_file() : default_scenario_file();
  options.base_scenario = parsed.get("--scenario").value_or(default_base.string());
  // Reports a bad base scenario (or one without mixed traffic for a
  // penetration sweep, or penetrations it cannot tell apart) before anything runs.
  if (options.set == "penetration") {
    make_sweep_plan(options);
  } else {
    load_scenario(options.base_scenario);
  }
  return options;
}

// The local engine: every incomplete run in its own process, J at a time.
int run_sweep_locally(const SweepOptions& options, const std::vector<SweepJob>& jobs, bool figures) {
  std::vector<SweepRecord> records = read_sweep_records(jobs);
  const std::vector<std::size_t> pending = incomplete_runs(records);
  const std::string program = self_path();
  std::vector<ProcessSpec> specs;
  for (std::size_t i : pending) {
    prepare_run_dir(records[i].job);
    specs.push_back(run_spec(records[i].job, jobs, program));
  }

  SweepProgress progress(static_cast<int>(jobs.size()), static_cast<int>(jobs.size() - pending.size()));
  ProcessPool pool(options.jobs);
  const bool finished = pool.run(
      specs,
      [&](std::size_t k, const ProcessOutcome& outcome) {
        SweepRecord& record = records[pending[k]];
        if (outcome.ok()) record.summary = complete_result(record.job);
        if (!record.summary) record_failure(record.job, outcome);
        progress.run_finished(record.summary.has_value(), run_label(record.job));
      },
      [&] { progress.redraw(); });
  progress.finish();
  collect_sweep(options.out_dir, CollectOptions{finished && figures});
  if (!finished) {
    std::cerr << "sweep: interrupted; run the same command again to finish the rest\n";
    return 130;
  }
  const long failures = std::count_if(records.begin(), records.end(), [](const SweepRecord& r) { return !r.summary; });
  if (failures > 0) {
    std::cerr << "sweep: " << failures << " run(s) failed; see failed.json and run.log in their folders\n";
    return 1;
  }
  return 0;
}

// --engine and its --slurm-* options; the latter only with slurm.
bool slurm_engine_chosen(const core::ParsedOptions& parsed) {
  const std::string engine = parsed.get("--engine").value_or("local");
  if (engine != "local" && engine != "slurm")
    throw core::field_error("command line", "--engine", "local or slurm", "'" + engine + "'");
  if (engine == "local") {
    for (const auto& spec : slurm_option_specs()) {
      if (spec.name != "--engine" && parsed.has(spec.name)) {
        throw core::InputError("command line: option '" + spec.name + "' needs --engine slurm");
      }
    }
  }
  return engine == "slurm";
}

}  // namespace

std::string sweep_command_help() {
  return "usage: gnep-cosim sweep --out DIR [options]\n\n"
         "Runs every (sub-scenario, planner, trial) in its own process, J at a time,\n"
         "and writes DIR/table.md and DIR/table.csv in the layout of the paper's\n"
         "Table I. Each run's outputs go to DIR/runs/SCENARIO/PLANNER/trialK/; a failed\n"
         "run leaves failed.json there. Exit status: 0 when every run completed, 1\n"
         "when some failed, 2 for bad input, 130 when interrupted.\n\n"
         "With --engine slurm the runs are a Slurm job array instead (one task per run\n"
         "not yet complete; job scripts in DIR/slurm/N/) and a collect job writes the\n"
         "tables; without --wait the command returns once they are submitted, exit\n"
         "status 0. gnep-cosim sweep-status DIR shows how far either engine is.\n\noptions:\n" +
         core::format_options_help(sweep_options());
}

int sweep_command(const std::vector<std::string>& args) {
  const core::ParsedOptions parsed = core::parse_options(sweep_options(), args, "sweep");
  if (parsed.has("--help")) {
    std::cout << sweep_command_help();
    return 0;
  }
  SweepOptions options = parse_sweep_options(parsed);
  const bool slurm = slurm_engine_chosen(parsed);
  const SlurmOptions slurm_options = slurm ? parse_slurm_options(parsed) : SlurmOptions{};
  if (slurm) {
    options.out_dir = std::filesystem::absolute(options.out_dir).lexically_normal();
    check_slurm_sweep_dir(options.out_dir);
  }
  const std::vector<SweepJob> jobs = make_sweep_plan(options);
  write_sweep_scenarios(options, jobs);
  write_sweep_manifest(options);
  const bool figures = !parsed.has("--no-figures");
  if (slurm) return run_sweep_on_slurm(options, jobs, slurm_options, figures);
  return run_sweep_locally(options, jobs, figures);
}

}  // namespace gnep::cosim
