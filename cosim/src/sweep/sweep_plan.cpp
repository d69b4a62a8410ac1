#include "gnep/cosim/sweep/sweep_plan.h"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <fstream>
#include <map>
#include <sstream>

#include "gnep/core/input_error.h"
#include "gnep/cosim/loop/scenario.h"
#include "gnep/cosim/output/atomic_file.h"

namespace gnep::cosim {
namespace {

// Table I of the paper, in its order.
const std::vector<std::pair<std::string, std::vector<double>>>& paper_scenarios() {
  static const std::vector<std::pair<std::string, std::vector<double>>> scenarios = {
      {"paper_1", {17, 14, 11, 8}},
      {"paper_2", {11, 14, 17, 8}},
      {"paper_3", {14, 11, 17, 8}},
      {"paper_4", {17, 14, 8, 11}},
  };
  return scenarios;
}

std::string permutation_name(const std::vector<double>& speeds) {
  std::string name = "perm";
  for (double v : speeds) name += "_" + std::to_string(static_cast<int>(v));
  return name;
}

}  // namespace

nlohmann::json SweepJob::spec() const {
  return {{"scenario", scenario_name}, {"speed_preferences_mps", speed_preferences_mps},
          {"planner", planner},        {"trial", trial},
          {"seed", seed},              {"scenario_hash", scenario_hash}};
}

namespace {

void fnv1a(std::uint64_t& h, const std::string& bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  h ^= 0xff;  // a separator, so that ("ab", "c") and ("a", "bc") differ
  h *= 0x100000001b3ULL;
}

std::string file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream all;
  all << in.rdbuf();
  return in ? all.str() : "<unreadable>";
}

}  // namespace

std::string configuration_hash(const Scenario& scenario) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  fnv1a(h, scenario_to_yaml(scenario));
  fnv1a(h, file_bytes(scenario.net_file));
  for (const auto& f : scenario.additional_files) fnv1a(h, file_bytes(f));
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

Scenario sweep_scenario(const Scenario& base, const std::string& name, const std::vector<double>& speeds_mps) {
  Scenario scenario = base;
  scenario.name = name;
  scenario.speed_preferences_mps = speeds_mps;
  return scenario;
}

std::vector<std::pair<std::string, std::vector<double>>> sweep_scenarios(const std::string& set) {
  if (set == "paper") return paper_scenarios();
  if (set != "all") throw core::field_error("command line", "--set", "paper or all", "'" + set + "'");
  std::vector<double> speeds = {8, 11, 14, 17};
  std::vector<std::pair<std::string, std::vector<double>>> all;
  do {
    std::vector<double> cav_order(speeds.rbegin(), speeds.rend());
    all.emplace_back(permutation_name(cav_order), cav_order);
  } while (std::next_permutation(speeds.begin(), speeds.end()));
  // Name the permutations that are Table I sub-scenarios by their paper name.
  for (auto& [name, prefs] : all) {
    for (const auto& [paper_name, paper_prefs] : paper_scenarios()) {
      if (prefs == paper_prefs) name = paper_name;
    }
  }
  return all;
}

std::vector<SweepJob> make_sweep_plan(const SweepOptions& options) {
  std::vector<SweepJob> jobs;
  std::optional<Scenario> base;
  if (!options.base_scenario.empty()) base = load_scenario(options.base_scenario);
  for (const auto& [name, prefs] : sweep_scenarios(options.set)) {
    const std::string hash = base ? configuration_hash(sweep_scenario(*base, name, prefs)) : "";
    for (int trial = 0; trial < options.trials; ++trial) {
      for (const auto& planner : options.planners) {
        SweepJob job;
        job.scenario_name = name;
        job.speed_preferences_mps = prefs;
        job.planner = planner;
        job.trial = trial;
        job.seed = options.base_seed + static_cast<std::uint64_t>(trial);
        job.scenario_file = options.out_dir / "scenarios" / (name + ".yaml");
        job.run_dir = options.out_dir / "runs" / name / planner / ("trial" + std::to_string(trial));
        job.scenario_hash = hash;
        jobs.push_back(job);
      }
    }
  }
  return jobs;
}

void write_sweep_scenarios(const SweepOptions& options, const std::vector<SweepJob>& jobs) {
  std::filesystem::create_directories(options.out_dir / "scenarios");
  // Each sweep scenario is the base scenario with other speed preferences,
  // written out whole so that every run records its complete configuration.
  const Scenario base = load_scenario(options.base_scenario);
  std::map<std::string, std::vector<double>> by_name;
  for (const auto& job : jobs) by_name[job.scenario_name] = job.speed_preferences_mps;
  for (const auto& [name, prefs] : by_name) {
    const Scenario scenario = sweep_scenario(base, name, prefs);
    write_file_atomically(options.out_dir / "scenarios" / (name + ".yaml"),
                          "# Written by gnep-cosim sweep from " + std::filesystem::absolute(options.base_scenario).string() +
                              "\n" + scenario_to_yaml(scenario));
  }
}

}  // namespace gnep::cosim
