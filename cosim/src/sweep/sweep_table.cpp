#include "gnep/cosim/sweep/sweep_table.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <sstream>

namespace gnep::cosim {
namespace {

// The paper's Table I (SiL, mean of three trials): energy ego, energy group,
// travel time ego, travel time group, in %.
const std::map<std::string, std::vector<double>>& paper_table_1() {
  static const std::map<std::string, std::vector<double>> table = {
      {"paper_1", {8.2, 12.7, 7.9, 6.9}},
      {"paper_2", {2.9, 4.3, 4.3, 1.7}},
      {"paper_3", {7.6, 8.3, 8.8, 1.8}},
      {"paper_4", {3.1, 7.2, 7.7, 0.6}},
  };
  return table;
}

struct Metric {
  std::string name;  // column heading
  std::string key;   // csv key
  bool group;        // group or ego
  bool travel_time;  // travel time or energy
};

const std::vector<Metric>& metrics() {
  static const std::vector<Metric> m = {{"% Energy Ego", "energy_ego", false, false},
                                        {"% Energy Group", "energy_group", true, false},
                                        {"% Travel Time Ego", "travel_time_ego", false, true},
                                        {"% Travel Time Group", "travel_time_group", true, true}};
  return m;
}

// One figure of a run's summary; NaN when it does not exist (e.g. a CAV that
// never arrived has no travel time).
// A run without CAVs (0 % penetration) has no ego.
double figure(const nlohmann::json& s, const Metric& m, const std::string& energy_key) {
  if (!m.group && !s.value("ego_id", nlohmann::json()).is_string()) return NAN;
  const nlohmann::json& node = m.group ? s["group"] : s["vehicles"][s["ego_id"].get<std::string>()];
  const nlohmann::json& value = node[m.travel_time ? "travel_time_s" : energy_key];
  return value.is_number() ? value.get<double>() : NAN;
}

// The flow-weighted traffic groups of summary.json (traffic.groups): every
// vehicle that covered the travel distance counts once.
struct GroupMetric {
  std::string group;    // all, cavs, humans
  std::string key;      // field of traffic.groups.<group>
  std::string heading;  // column heading
};

const std::vector<GroupMetric>& group_metrics() {
  static const std::vector<GroupMetric> m = {
      {"all", "energy_sumo_g_mean", "all: energy [g/veh]"},
      {"all", "travel_time_s_mean", "all: travel time [s]"},
      {"cavs", "energy_sumo_g_mean", "CAVs: energy [g/veh]"},
      {"cavs", "travel_time_s_mean", "CAVs: travel time [s]"},
      {"humans", "energy_sumo_g_mean", "humans: energy [g/veh]"},
      {"humans", "travel_time_s_mean", "humans: travel time [s]"},
  };
  return m;
}

// The node at keys..., or null when a step is missing (a summary is read, not trusted).
const nlohmann::json& at_path(const nlohmann::json& s, std::initializer_list<std::string> keys) {
  static const nlohmann::json missing;
  const nlohmann::json* node = &s;
  for (const std::string& key : keys) {
    if (!node->is_object() || !node->contains(key)) return missing;
    node = &(*node)[key];
  }
  return *node;
}

double group_figure(const nlohmann::json& s, const GroupMetric& m) {
  const nlohmann::json& v = at_path(s, {"traffic", "groups", m.group, m.key});
  return v.is_number() ? v.get<double>() : NAN;
}

int count_at(const nlohmann::json& s, std::initializer_list<std::string> keys) {
  const nlohmann::json& v = at_path(s, keys);
  return v.is_number_integer() ? v.get<int>() : 0;
}

struct Stats {
  double mean = NAN, sd = NAN;
  double ci_low = NAN, ci_high = NAN;  // 95 % confidence interval of the mean
  int n = 0;
};

// t_{0.975, df}: the two-sided 95 % quantile of Student's t distribution. A
// table to df = 30, then the Cornish-Fisher expansion (error < 1e-4 there).
double t_quantile_975(int df) {
  static const double table[] = {12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
                                 2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
                                 2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (df <= 30) return table[df - 1];
  const double z = 1.959963984540054, n = df;
  return z + (z * z * z + z) / (4 * n) + (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * n * n);
}

Stats stats(const std::vector<double>& xs) {
  Stats s;
  s.n = static_cast<int>(xs.size());
  if (s.n == 0) return s;
  double sum = 0;
  for (double x : xs) sum += x;
  s.mean = sum / s.n;
  if (s.n > 1) {
    double ss = 0;
    for (double x : xs) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / (s.n - 1));
    // The per-trial improvements are paired differences (same seed for both
    // planners), so the interval is Student's t on their mean.
    const double half = t_quantile_975(s.n - 1) * s.sd / std::sqrt(static_cast<double>(s.n));
    s.ci_low = s.mean - half;
    s.ci_high = s.mean + half;
  }
  return s;
}

std::string number(double v) { return std::isfinite(v) ? std::to_string(v) : ""; }

std::string cell(const Stats& s) {
  if (s.n == 0) return "n/a";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << s.mean;
  if (s.n > 1) out << " ± " << s.sd << " [" << s.ci_low << ", " << s.ci_high << "]";
  return out.str();
}

std::string speeds_text(const std::vector<double>& v);

// How a row names its scenario: the speed preferences, or the share of CAVs.
std::string scenario_label(const SweepJob& job) {
  if (job.penetration_percent) return std::to_string(*job.penetration_percent) + " % CAVs";
  return speeds_text(job.speed_preferences_mps);
}

std::string speeds_text(const std::vector<double>& v) {
  std::ostringstream out;
  out << "(";
  for (std::size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
  out << ")";
  return out.str();
}

// Summaries indexed by scenario, planner and trial; scenarios in plan order.
struct Index {
  std::vector<std::pair<std::string, std::string>> scenarios;  // name, label
  std::string heading = "Sub-scenario [m/s]";                  // of the label column
  std::map<std::string, std::map<std::string, std::map<int, const nlohmann::json*>>> runs;
  int trials = 0;
  bool has(const std::string& planner) const {
    for (const auto& [scenario, by_planner] : runs) {
      if (by_planner.count(planner)) return true;
    }
    return false;
  }
};

Index index_records(const std::vector<SweepRecord>& records) {
  Index index;
  for (const auto& r : records) {
    if (index.scenarios.empty() || index.scenarios.back().first != r.job.scenario_name) {
      bool seen = false;
      for (const auto& s : index.scenarios) seen |= s.first == r.job.scenario_name;
      if (!seen) index.scenarios.emplace_back(r.job.scenario_name, scenario_label(r.job));
    }
    if (r.job.penetration_percent) index.heading = "CAV penetration";
    index.trials = std::max(index.trials, r.job.trial + 1);
    if (r.summary) index.runs[r.job.scenario_name][r.job.planner][r.job.trial] = &*r.summary;
  }
  return index;
}

// Improvement of `planner` over `reference` per trial where both completed.
Stats improvement(const Index& index, const std::string& scenario, const std::string& planner,
                  const std::string& reference, const Metric& m, const std::string& energy_key) {
  std::vector<double> xs;
  auto scenario_runs = index.runs.find(scenario);
  if (scenario_runs == index.runs.end()) return {};
  const auto& by_planner = scenario_runs->second;
  if (!by_planner.count(planner) || !by_planner.count(reference)) return {};
  for (const auto& [trial, ours] : by_planner.at(planner)) {
    auto theirs = by_planner.at(reference).find(trial);
    if (theirs == by_planner.at(reference).end()) continue;
    const double a = figure(*ours, m, energy_key), b = figure(*theirs->second, m, energy_key);
    if (std::isfinite(a) && std::isfinite(b) && b != 0.0) xs.push_back(100.0 * (b - a) / b);
  }
  return stats(xs);
}

void improvement_table(std::ostringstream& md, std::ostringstream& csv, const Index& index, const std::string& title,
                       const std::string& planner, const std::string& reference, const std::string& energy_key,
                       bool with_paper) {
  md << "### " << title << "\n\n| S.No. | " << index.heading << " |";
  for (const auto& m : metrics()) md << " " << m.name << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < metrics().size(); ++i) md << "---|";
  md << "\n";
  int row = 0;
  std::vector<int> better(metrics().size(), 0), worse(metrics().size(), 0);
  for (const auto& [scenario, label] : index.scenarios) {
    md << "| " << ++row << " | " << label << " |";
    auto paper = paper_table_1().find(scenario);
    for (std::size_t i = 0; i < metrics().size(); ++i) {
      const Metric& m = metrics()[i];
      const Stats s = improvement(index, scenario, planner, reference, m, energy_key);
      better[i] += s.ci_low > 0.0;
      worse[i] += s.ci_high < 0.0;
      md << " " << cell(s);
      const bool paper_cell = with_paper && paper != paper_table_1().end();
      if (paper_cell) md << " (paper " << paper->second[i] << ")";
      md << " |";
      csv << scenario << ",\"" << label << "\"," << planner << "," << reference << "," << energy_key << "," << m.key
          << "," << (s.n ? std::to_string(s.mean) : "") << "," << (s.n > 1 ? std::to_string(s.sd) : "") << ","
          << number(s.ci_low) << "," << number(s.ci_high) << "," << s.n << ","
          << (paper_cell ? std::to_string(paper->second[i]) : "") << "\n";
    }
    md << "\n";
  }
  md << "\nSignificant at 95 % (the interval excludes 0), of " << index.scenarios.size() << ":";
  for (std::size_t i = 0; i < metrics().size(); ++i)
    md << (i ? ";" : "") << " " << metrics()[i].name << " better in " << better[i] << ", worse in " << worse[i];
  md << ".\n\n";
}

void absolute_table(std::ostringstream& md, const Index& index, const std::vector<std::string>& planners) {
  md << "### Mean figures per planner (fuel model (17); travel times in s)\n\n"
     << "| " << index.heading
     << " | planner | runs | energy ego [g] | energy group [g] | travel time ego [s] | "
        "travel time group [s] | collisions |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [scenario, label] : index.scenarios) {
    for (const auto& planner : planners) {
      auto sr = index.runs.find(scenario);
      if (sr == index.runs.end() || !sr->second.count(planner)) continue;
      std::vector<std::vector<double>> columns(metrics().size());
      int collisions = 0;
      for (const auto& [trial, s] : sr->second.at(planner)) {
        for (std::size_t i = 0; i < metrics().size(); ++i) {
          const double v = figure(*s, metrics()[i], "energy_g");
          if (std::isfinite(v)) columns[i].push_back(v);
        }
        collisions += (*s)["collisions"]["sumo"].get<int>() + (*s)["collisions"]["geometric"].get<int>();
      }
      md << "| " << label << " | " << planner << " | " << sr->second.at(planner).size() << " |";
      for (const auto& c : columns) md << " " << cell(stats(c)) << " |";
      md << " " << collisions << " |\n";
    }
  }
  md << "\n";
}

bool has_traffic_groups(const Index& index) {
  for (const auto& [scenario, by_planner] : index.runs) {
    for (const auto& [planner, by_trial] : by_planner) {
      for (const auto& [trial, s] : by_trial) {
        // Every summary has the groups; only a scenario with traffic has humans in them.
        if (!at_path(*s, {"scenario", "traffic"}).is_null()) return true;
      }
    }
  }
  return false;
}

// The traffic groups' absolute figures per scenario and planner, mean ± sd
// over the trials, with the CAVs that arrived and the collisions beside them.
void group_table(std::ostringstream& md, std::ostringstream& csv, const Index& index,
                 const std::vector<std::string>& planners) {
  md << "### Traffic groups per planner (flow-weighted: each vehicle that covered the travel distance counts "
        "once; energy by SUMO's emission model, per vehicle)\n\n| "
     << index.heading << " | planner | runs |";
  for (const auto& m : group_metrics()) md << " " << m.heading << " |";
  md << " CAVs arrived | collisions sumo / geometric |\n|---|---|---|";
  for (std::size_t i = 0; i < group_metrics().size(); ++i) md << "---|";
  md << "---|---|\n";
  for (const auto& [scenario, label] : index.scenarios) {
    auto sr = index.runs.find(scenario);
    for (const auto& planner : planners) {
      if (sr == index.runs.end() || !sr->second.count(planner)) continue;
      const auto& by_trial = sr->second.at(planner);
      md << "| " << label << " | " << planner << " | " << by_trial.size() << " |";
      for (const auto& m : group_metrics()) {
        std::vector<double> xs;
        for (const auto& [trial, s] : by_trial) {
          if (const double v = group_figure(*s, m); std::isfinite(v)) xs.push_back(v);
        }
        const Stats st = stats(xs);
        md << " " << cell(st) << " |";
        csv << scenario << ",\"" << label << "\"," << planner << "," << m.group << "," << m.key << ","
            << number(st.mean) << "," << number(st.sd) << "," << number(st.ci_low) << "," << number(st.ci_high) << ","
            << st.n << "\n";
      }
      int arrived = 0, cavs = 0, sumo = 0, geometric = 0;
      for (const auto& [trial, s] : by_trial) {
        arrived += count_at(*s, {"traffic", "groups", "cavs", "arrived"});
        cavs += count_at(*s, {"traffic", "groups", "cavs", "vehicles"});
        sumo += count_at(*s, {"collisions", "sumo"});
        geometric += count_at(*s, {"collisions", "geometric"});
      }
      md << " " << arrived << " of " << cavs << " | " << sumo << " / " << geometric << " |\n";
    }
  }
  md << "\nmean ± sample standard deviation over the trials [95 % confidence interval of the mean]; CAVs "
        "arrived and collisions are totals over the trials.\n\n";
}

}  // namespace

SweepTables make_sweep_tables(const std::vector<SweepRecord>& records) {
  const Index index = index_records(records);
  std::vector<std::string> planners;
  for (const auto& r : records) {
    if (std::find(planners.begin(), planners.end(), r.job.planner) == planners.end()) planners.push_back(r.job.planner);
  }
  std::ostringstream md, csv;
  csv << "scenario,speed_preferences_mps,planner,reference,energy_measure,metric,mean_percent,sd_percent,"
         "ci95_low_percent,ci95_high_percent,trials,paper_percent\n";
  md << "# Sweep results\n\n"
     << "% improvement = 100 (reference - planner) / reference, per trial (same seed), then mean ± sample "
        "standard deviation over trials and, in square brackets, the 95 % confidence interval of the mean "
        "(Student's t on the paired per-trial improvements, n - 1 degrees of freedom); the paper's Table I "
        "figure is in round brackets. n/a: no trial where both planners completed (or the figure does not "
        "exist, e.g. a CAV that never arrived).\n\n";
  const bool have_gnep = index.has("gnep"), have_baseline = index.has("baseline"), have_sumo = index.has("sumo");
  if (have_gnep && have_baseline) {
    improvement_table(md, csv, index, "Table I: gnep over baseline, energy by the fuel model (17)", "gnep", "baseline",
                      "energy_g", true);
    improvement_table(md, csv, index, "Table I: gnep over baseline, energy by SUMO's emission model (HBEFA3/PC_G_EU4)",
                      "gnep", "baseline", "energy_sumo_g", true);
  }
  if (have_gnep && have_sumo) {
    improvement_table(md, csv, index, "Reference: gnep over the sumo planner, fuel model (17)", "gnep", "sumo",
                      "energy_g", false);
  }
  if (have_baseline && have_sumo) {
    improvement_table(md, csv, index, "Reference: baseline over the sumo planner, fuel model (17)", "baseline", "sumo",
                      "energy_g", false);
  }
  absolute_table(md, index, planners);
  std::ostringstream groups_csv;
  if (has_traffic_groups(index)) {
    groups_csv << "scenario,label,planner,group,metric,mean,sd,ci95_low,ci95_high,trials\n";
    group_table(md, groups_csv, index, planners);
  }
  std::vector<std::string> missing;
  for (const auto& r : records) {
    if (!r.summary)
      missing.push_back(r.job.scenario_name + "/" + r.job.planner + "/trial" + std::to_string(r.job.trial));
  }
  if (!missing.empty()) {
    md << "### Runs without a result\n\n";
    for (const auto& m : missing) md << "- " << m << "\n";
    md << "\n";
  }
  return {md.str(), csv.str(), groups_csv.str()};
}

}  // namespace gnep::cosim
