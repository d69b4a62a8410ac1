#include "gnep/cosim/cli/sweep_command.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "gnep/core/command_line.h"
#include "gnep/core/input_error.h"
#include "gnep/cosim/loop/controller.h"
#include "gnep/cosim/loop/scenario.h"
#include "gnep/cosim/output/atomic_file.h"
#include "gnep/cosim/sweep/process_pool.h"
#include "gnep/cosim/sweep/sweep_plan.h"
#include "gnep/cosim/sweep/sweep_progress.h"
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
      {"--out", "DIR", "sweep directory (required); a sweep started again in the same\n"
                       "DIR skips the runs that are complete"},
      {"--set", "paper|all", "paper: the four sub-scenarios of Table I (default);\nall: the 24 permutations of (17, 14, 11, 8) m/s"},
      {"--trials", "N", "trials per sub-scenario and planner; trial k has seed SEED + k (default: 3)"},
      {"--jobs", "J", "runs at a time (default: the number of cores, " + std::to_string(default_jobs()) + ")"},
      {"--planners", "LIST", "comma-separated planners (default: those this build has of\ngnep,baseline,sumo: " +
                                 join(controller_names()) + ")"},
      {"--seed", "SEED", "seed of trial 0 (default: 1)"},
      {"--scenario", "FILE", "base scenario whose speed preferences are permuted\n(default: sumo_nets/scenarios/paper_1.yaml)"},
      {"--no-figures", "", "skip the figures (DIR/figures/*.png, drawn by tools/plot_figures.py\nwith Debian's /usr/bin/python3 and matplotlib)"},
      {"--help", "", "this text"},
  };
  return specs;
}

// Draws the figures of the first sub-scenario; a failure here is reported but
// does not fail the sweep, whose results are already on disk.
void draw_figures(const SweepOptions& options, const std::string& scenario) {
  const ProcessSpec spec{{"/usr/bin/python3", std::string(GNEP_SOURCE_DIR) + "/tools/plot_figures.py",
                          options.out_dir.string(), "--scenario", scenario},
                         options.out_dir / "figures.log"};
  bool ok = false;
  try {
    ProcessPool(1).run({spec}, [&](std::size_t, const ProcessOutcome& o) { ok = o.ok(); }, [] {});
  } catch (const std::exception& e) {
    std::cerr << "sweep: figures not drawn: " << e.what() << "\n";
    return;
  }
  std::cerr << (ok ? "sweep: figures in " : "sweep: figures failed, see ")
            << (ok ? (options.out_dir / "figures").string() : (options.out_dir / "figures.log").string()) << "\n";
}

std::vector<std::string> parse_planners(const std::string& text) {
  std::vector<std::string> planners;
  std::stringstream in(text);
  for (std::string name; std::getline(in, name, ',');) {
    const auto known = controller_names();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      throw core::field_error("command line", "--planners", "a comma-separated list of " + join(known), "'" + name + "'");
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

SweepOptions parse_sweep_options(const core::ParsedOptions& parsed) {
  SweepOptions options;
  const auto out = parsed.get("--out");
  if (!out) throw core::InputError("command line: sweep needs --out DIR (see 'gnep-cosim sweep --help')");
  options.out_dir = *out;
  options.set = parsed.get("--set").value_or("paper");
  if (options.set != "paper" && options.set != "all") {
    throw core::field_error("command line", "--set", "paper or all", "'" + options.set + "'");
  }
  options.trials = static_cast<int>(core::parse_count("--trials", parsed.get("--trials").value_or("3"), 1, 1000));
  options.jobs = static_cast<int>(
      core::parse_count("--jobs", parsed.get("--jobs").value_or(std::to_string(default_jobs())), 1, 256));
  options.planners = parsed.has("--planners") ? parse_planners(*parsed.get("--planners")) : default_planners();
  options.base_seed = core::parse_count("--seed", parsed.get("--seed").value_or("1"), 0, 4294967295ULL);
  options.base_scenario = parsed.get("--scenario").value_or(default_scenario_file().string());
  load_scenario(options.base_scenario);  // reports a bad base scenario before anything runs
  return options;
}

std::optional<nlohmann::json> read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

// A run is complete when its summary exists and it was run for this job.
std::optional<nlohmann::json> complete_result(const SweepJob& job) {
  const auto spec = read_json(job.run_dir / "job.json");
  if (!spec || *spec != job.spec()) return std::nullopt;
  return read_json(job.run_dir / "summary.json");
}

std::string self_path() {
  char buffer[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  if (n <= 0) throw std::runtime_error("cannot find the gnep-cosim program (/proc/self/exe)");
  return std::string(buffer, static_cast<std::size_t>(n));
}

std::string log_tail(const std::filesystem::path& file, int lines) {
  std::ifstream in(file);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string tail;
  for (std::size_t i = all.size() > static_cast<std::size_t>(lines) ? all.size() - lines : 0; i < all.size(); ++i) {
    tail += all[i] + "\n";
  }
  return tail;
}

// The MPC runs of the first sub-scenario also record their shared intentions:
// the input of the figure of the neighbours' shared plans (paper Fig. 6).
ProcessSpec run_spec(const SweepJob& job, const std::string& program, bool record_intentions) {
  ProcessSpec spec{{program, "run", "--quiet", "--scenario", job.scenario_file.string(), "--planner", job.planner,
                    "--seed", std::to_string(job.seed), "--out", job.run_dir.string()},
                   job.run_dir / "run.log"};
  if (record_intentions && job.planner != "sumo") spec.argv.push_back("--intentions");
  return spec;
}

std::string label(const SweepJob& job) {
  return job.scenario_name + "/" + job.planner + "/trial" + std::to_string(job.trial);
}

void record_failure(const SweepJob& job, const ProcessOutcome& outcome) {
  const nlohmann::json failure = {{"job", job.spec()},
                                  {"exit_status", outcome.exit_status},
                                  {"signal", outcome.signal},
                                  {"log_tail", log_tail(job.run_dir / "run.log", 5)}};
  write_file_atomically(job.run_dir / "failed.json", failure.dump(2) + "\n");
}

void write_tables(const SweepOptions& options, const std::vector<SweepRecord>& records) {
  const SweepTables tables = make_sweep_tables(records);
  write_file_atomically(options.out_dir / "table.md", tables.markdown);
  write_file_atomically(options.out_dir / "table.csv", tables.csv);
}

}  // namespace

std::string sweep_command_help() {
  return "usage: gnep-cosim sweep --out DIR [options]\n\n"
         "Runs every (sub-scenario, planner, trial) in its own process, J at a time,\n"
         "and writes DIR/table.md and DIR/table.csv in the layout of the paper's\n"
         "Table I. Each run's outputs go to DIR/runs/SCENARIO/PLANNER/trialK/; a failed\n"
         "run leaves failed.json there. Exit status: 0 when every run completed, 1\n"
         "when some failed, 2 for bad input, 130 when interrupted.\n\noptions:\n" +
         core::format_options_help(sweep_options());
}

int sweep_command(const std::vector<std::string>& args) {
  const core::ParsedOptions parsed = core::parse_options(sweep_options(), args, "sweep");
  if (parsed.has("--help")) {
    std::cout << sweep_command_help();
    return 0;
  }
  const SweepOptions options = parse_sweep_options(parsed);
  const std::vector<SweepJob> jobs = make_sweep_plan(options);
  write_sweep_scenarios(options, jobs);

  std::vector<SweepRecord> records;
  std::vector<std::size_t> pending;
  for (const auto& job : jobs) {
    records.push_back({job, complete_result(job)});
    if (!records.back().summary) pending.push_back(records.size() - 1);
  }
  const std::string program = self_path();
  std::vector<ProcessSpec> specs;
  for (std::size_t i : pending) {
    const SweepJob& job = records[i].job;
    std::filesystem::create_directories(job.run_dir);
    std::filesystem::remove(job.run_dir / "failed.json");
    write_file_atomically(job.run_dir / "job.json", job.spec().dump(2) + "\n");
    specs.push_back(run_spec(job, program, job.scenario_name == jobs.front().scenario_name));
  }

  SweepProgress progress(static_cast<int>(jobs.size()), static_cast<int>(jobs.size() - pending.size()));
  ProcessPool pool(options.jobs);
  const bool finished = pool.run(
      specs,
      [&](std::size_t k, const ProcessOutcome& outcome) {
        SweepRecord& record = records[pending[k]];
        if (outcome.ok()) record.summary = complete_result(record.job);
        if (!record.summary) record_failure(record.job, outcome);
        progress.run_finished(record.summary.has_value(), label(record.job));
      },
      [&] { progress.redraw(); });
  progress.finish();
  write_tables(options, records);
  std::cout << "sweep: wrote " << (options.out_dir / "table.md").string() << " and "
            << (options.out_dir / "table.csv").string() << "\n";
  if (finished && !parsed.has("--no-figures")) draw_figures(options, jobs.front().scenario_name);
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

}  // namespace gnep::cosim
