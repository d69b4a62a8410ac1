#include "gnep/cosim/sweep/sweep_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "gnep/core/input_error.h"
#include "gnep/cosim/loop/insertion_pattern.h"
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
  nlohmann::json spec = {{"scenario", scenario_name},
                         {"speed_preferences_mps", speed_preferences_mps},
                         {"planner", planner},
                         {"trial", trial},
                         {"seed", seed},
                         {"scenario_hash", scenario_hash}};
  // Only in a penetration sweep, so the runs of existing sweeps stay complete.
  if (penetration_percent) spec["cav_penetration_percent"] = *penetration_percent;
  return spec;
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

std::string penetration_name(int percent) {
  char name[16];
  std::snprintf(name, sizeof name, "pen_%03d", percent);
  return name;
}

Scenario penetration_scenario(const Scenario& base, const std::string& name, int percent) {
  const MixedInsertionSpec& mixed = base.traffic.mixed_insertion;
  if (!mixed.enabled()) {
    throw core::field_error("command line", "--scenario",
                            "a scenario with traffic.mixed_insertion for --set penetration",
                            "'" + base.source_file.string() + "'");
  }
  Scenario scenario = base;
  scenario.name = name;
  MixedInsertionSpec& m = scenario.traffic.mixed_insertion;
  m.vehicles = pattern_size(mixed);
  m.cavs = static_cast<int>(std::lround(percent / 100.0 * m.vehicles));
  m.cav_penetration = static_cast<double>(m.cavs) / m.vehicles;
  if (m.cavs > kMaxCavs) {
    throw core::field_error("command line", "--penetrations",
                            "shares that give at most " + std::to_string(kMaxCavs) + " CAVs of the " +
                                std::to_string(m.vehicles) + " inserted vehicles",
                            std::to_string(percent) + " % (" + std::to_string(m.cavs) + " CAVs)");
  }
  return scenario;
}

void check_sweep_set(const std::string& set, const std::string& where, const std::string& field) {
  if (set != "paper" && set != "all" && set != "penetration") {
    throw core::field_error(where, field, "paper, all or penetration", "'" + set + "'");
  }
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

namespace {

// One scenario of the plan: its name, speeds (paper/all) or penetration, and hash.
struct SweepCase {
  std::string name;
  std::vector<double> speeds_mps;
  std::optional<int> penetration_percent;
  std::string hash;
};

std::vector<SweepCase> penetration_cases(const SweepOptions& options, const std::optional<Scenario>& base) {
  if (!base) throw core::InputError("command line: --set penetration needs a base scenario (--scenario)");
  std::vector<SweepCase> cases;
  std::map<int, int> percent_of_cavs;
  for (int percent : options.penetrations_percent) {
    const std::string name = penetration_name(percent);
    const Scenario scenario = penetration_scenario(*base, name, percent);
    const int cavs = scenario.traffic.mixed_insertion.cavs;
    if (const auto seen = percent_of_cavs.find(cavs); seen != percent_of_cavs.end()) {
      throw core::field_error("command line", "--penetrations",
                              "shares that give different numbers of CAVs of the " +
                                  std::to_string(scenario.traffic.mixed_insertion.vehicles) + " inserted vehicles",
                              std::to_string(seen->second) + " % and " + std::to_string(percent) + " % (both " +
                                  std::to_string(cavs) + " CAVs)");
    }
    percent_of_cavs[cavs] = percent;
    cases.push_back({name, {}, percent, configuration_hash(scenario)});
  }
  return cases;
}

std::vector<SweepCase> sweep_cases(const SweepOptions& options, const std::optional<Scenario>& base) {
  if (options.set == "penetration") return penetration_cases(options, base);
  std::vector<SweepCase> cases;
  for (const auto& [name, prefs] : sweep_scenarios(options.set)) {
    cases.push_back({name, prefs, std::nullopt, base ? configuration_hash(sweep_scenario(*base, name, prefs)) : ""});
  }
  return cases;
}

}  // namespace

std::vector<SweepJob> make_sweep_plan(const SweepOptions& options) {
  std::vector<SweepJob> jobs;
  std::optional<Scenario> base;
  if (!options.base_scenario.empty()) base = load_scenario(options.base_scenario);
  for (const SweepCase& c : sweep_cases(options, base)) {
    const std::string& name = c.name;
    const std::string& hash = c.hash;
    for (int trial = 0; trial < options.trials; ++trial) {
      for (const auto& planner : options.planners) {
        SweepJob job;
        job.scenario_name = name;
        job.speed_preferences_mps = c.speeds_mps;
        job.penetration_percent = c.penetration_percent;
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

std::string figure_scenario(const std::vector<SweepJob>& plan) {
  for (const SweepJob& job : plan) {
    if (!job.penetration_percent || *job.penetration_percent > 0) return job.scenario_name;
  }
  return plan.empty() ? "" : plan.front().scenario_name;
}

void write_sweep_scenarios(const SweepOptions& options, const std::vector<SweepJob>& jobs) {
  std::filesystem::create_directories(options.out_dir / "scenarios");
  // Each sweep scenario is the base scenario with other speed preferences,
  // written out whole so that every run records its complete configuration.
  // A penetration sweep's scenarios are the base with another share of CAVs.
  const Scenario base = load_scenario(options.base_scenario);
  std::map<std::string, const SweepJob*> by_name;
  for (const auto& job : jobs) by_name[job.scenario_name] = &job;
  for (const auto& [name, job] : by_name) {
    const Scenario scenario = job->penetration_percent ? penetration_scenario(base, name, *job->penetration_percent)
                                                       : sweep_scenario(base, name, job->speed_preferences_mps);
    write_file_atomically(options.out_dir / "scenarios" / (name + ".yaml"),
                          "# Written by gnep-cosim sweep from " +
                              std::filesystem::absolute(options.base_scenario).string() + "\n" +
                              scenario_to_yaml(scenario));
  }
}

}  // namespace gnep::cosim
