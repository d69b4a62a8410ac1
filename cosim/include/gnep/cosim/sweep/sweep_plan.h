#pragma once
// What a sweep runs: every (sub-scenario, planner, trial), each in its own
// process. `paper` is the four sub-scenarios of the paper's Table I, `all` the
// 24 permutations of (17, 14, 11, 8) m/s. Trial k runs with seed base_seed + k.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gnep::cosim {

struct SweepOptions {
  std::filesystem::path out_dir;
  std::string set = "paper";  // "paper" or "all"
  int trials = 3;             // the paper's Table I averages three trials
  int jobs = 2;               // runs at a time; the command's default is the core count
  std::vector<std::string> planners = {"gnep", "baseline", "sumo"};
  std::uint64_t base_seed = 1;
  std::filesystem::path base_scenario;  // the scenario whose speed preferences are permuted
};

struct SweepJob {
  std::string scenario_name;  // paper_1 ... or perm_17_14_11_8
  std::vector<double> speed_preferences_mps;
  std::string planner;
  int trial = 0;
  std::uint64_t seed = 0;
  std::filesystem::path scenario_file;  // written by the sweep under DIR/scenarios/
  std::filesystem::path run_dir;        // DIR/runs/SCENARIO/PLANNER/trialK

  // What the run's directory records, so that a restarted sweep can tell a
  // complete result of the same configuration from a stale one.
  nlohmann::json spec() const;
};

// The paper's sub-scenarios in Table I order, and all 24 permutations.
std::vector<std::pair<std::string, std::vector<double>>> sweep_scenarios(const std::string& set);

std::vector<SweepJob> make_sweep_plan(const SweepOptions& options);

// Writes each scenario's YAML file (same content gives the same file).
void write_sweep_scenarios(const SweepOptions& options, const std::vector<SweepJob>& jobs);

}  // namespace gnep::cosim
