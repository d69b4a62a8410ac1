#include "gnep/cosim/sweep/sweep_table.h"

#include <gtest/gtest.h>

namespace gnep::cosim {
namespace {

nlohmann::json summary(double ego_energy, double group_energy, double ego_time, nlohmann::json group_time) {
  return {{"ego_id", "cav1"},
          {"vehicles",
           {{"cav1", {{"energy_g", ego_energy}, {"energy_sumo_g", ego_energy * 2}, {"travel_time_s", ego_time}}}}},
          {"group", {{"energy_g", group_energy}, {"energy_sumo_g", group_energy * 2}, {"travel_time_s", group_time}}},
          {"collisions", {{"sumo", 0}, {"geometric", 0}}}};
}

SweepRecord record(const std::string& planner, int trial, std::optional<nlohmann::json> s) {
  SweepJob job;
  job.scenario_name = "paper_1";
  job.speed_preferences_mps = {17, 14, 11, 8};
  job.planner = planner;
  job.trial = trial;
  return {job, std::move(s)};
}

TEST(SweepTable, ImprovementIsMeanAndSpreadOverPairedTrials) {
  // Ego energy: gnep 90 vs 100 (10 %), then 70 vs 100 (30 %): mean 20, sd
  // 14.14; 95 % interval 20 -+ t(0.975, 1) 14.14 / sqrt 2 = 20 -+ 127.06.
  const std::vector<SweepRecord> records = {
      record("gnep", 0, summary(90, 400, 50, 200)), record("baseline", 0, summary(100, 500, 50, 250)),
      record("gnep", 1, summary(70, 400, 50, 200)), record("baseline", 1, summary(100, 500, 50, 250))};
  const SweepTables t = make_sweep_tables(records);
  EXPECT_NE(t.markdown.find("| 1 | (17, 14, 11, 8) | 20.0 ± 14.1 [-107.1, 147.1] (paper 8.2) | "
                            "20.0 ± 0.0 [20.0, 20.0] (paper 12.7) | 0.0 ± 0.0"),
            std::string::npos)
      << t.markdown;
  EXPECT_NE(t.csv.find("paper_1,\"(17, 14, 11, 8)\",gnep,baseline,energy_g,energy_ego,20.000000,14.142136,"
                       "-107.062000,147.062000,2,8.200000"),
            std::string::npos)
      << t.csv;
  // The group energy's interval excludes 0 (20 % in both trials), the ego's
  // does not.
  EXPECT_NE(t.markdown.find("% Energy Ego better in 0, worse in 0; % Energy Group better in 1, worse in 0"),
            std::string::npos)
      << t.markdown;
  // The SUMO-energy table is there too (its figures are twice the model's here,
  // so the percentages are the same).
  EXPECT_NE(t.markdown.find("SUMO's emission model"), std::string::npos);
}

TEST(SweepTable, ConfidenceIntervalUsesStudentsT) {
  // Ten trials with improvements 1..10 %: mean 5.5, sd 3.0277; the 95 %
  // interval is 5.5 -+ 2.2622 * 3.02765 / sqrt(10) = 5.5 -+ 2.16589, and
  // it excludes 0: significant.
  std::vector<SweepRecord> records;
  for (int k = 0; k < 10; ++k) {
    records.push_back(record("gnep", k, summary(100 - (k + 1), 400, 50, 200)));
    records.push_back(record("baseline", k, summary(100, 400, 50, 200)));
  }
  const SweepTables t = make_sweep_tables(records);
  EXPECT_NE(t.markdown.find("5.5 ± 3.0 [3.3, 7.7]"), std::string::npos) << t.markdown;
  EXPECT_NE(t.csv.find(",energy_ego,5.500000,3.027650,3.334108,7.665892,10,"), std::string::npos) << t.csv;
  EXPECT_NE(t.markdown.find("% Energy Ego better in 1, worse in 0"), std::string::npos) << t.markdown;
}

TEST(SweepTable, UnpairedOrMissingFiguresAreNotAvailable) {
  const std::vector<SweepRecord> records = {
      record("gnep", 0, summary(90, 400, 50, nullptr)), record("baseline", 0, summary(100, 500, 50, 250)),
      record("gnep", 1, summary(70, 400, 50, 200)), record("baseline", 1, std::nullopt)};
  const SweepTables t = make_sweep_tables(records);
  // Only trial 0 pairs up: 10 % with no spread; the group travel time is null there.
  EXPECT_NE(t.markdown.find("| 10.0 (paper 8.2) |"), std::string::npos) << t.markdown;
  EXPECT_NE(t.markdown.find("| n/a (paper 6.9) |"), std::string::npos) << t.markdown;
  EXPECT_NE(t.markdown.find("- paper_1/baseline/trial1"), std::string::npos) << t.markdown;
}

// A run in traffic: the flow-weighted groups of summary.json (traffic.groups)
// and, with CAVs, an ego; without CAVs (0 %) no ego and an empty CAV group.
nlohmann::json traffic_summary(int cavs, double all_g, double all_s, double cav_g, double cav_s, double human_g,
                               double human_s) {
  auto group = [](int n, double g, double s) {
    return nlohmann::json{{"vehicles", n},
                          {"arrived", n},
                          {"energy_sumo_g_mean", n ? nlohmann::json(g) : nlohmann::json(nullptr)},
                          {"travel_time_s_mean", n ? nlohmann::json(s) : nlohmann::json(nullptr)}};
  };
  nlohmann::json s =
      cavs ? summary(cav_g, cav_g * cavs, cav_s, cav_s * cavs)
           : nlohmann::json{{"ego_id", nullptr},
                            {"vehicles", nlohmann::json::object()},
                            {"group", {{"energy_g", 0.0}, {"energy_sumo_g", 0.0}, {"travel_time_s", nullptr}}},
                            {"collisions", {{"sumo", 0}, {"geometric", 0}}}};
  s["scenario"] = {{"traffic", {{"warmup_s", 150}}}};
  s["traffic"] = {{"groups",
                   {{"all", group(40, all_g, all_s)},
                    {"cavs", group(cavs, cav_g, cav_s)},
                    {"humans", group(40 - cavs, human_g, human_s)}}}};
  return s;
}

SweepRecord penetration_record(int percent, const std::string& planner, int trial, nlohmann::json s) {
  SweepJob job;
  job.scenario_name = percent ? "pen_050" : "pen_000";
  job.penetration_percent = percent;
  job.planner = planner;
  job.trial = trial;
  return {job, std::move(s)};
}

TEST(SweepTable, TrafficGroupsAppearPerShareAndPlanner) {
  const std::vector<SweepRecord> records = {
      penetration_record(0, "gnep", 0, traffic_summary(0, 60, 40, 0, 0, 60, 40)),
      penetration_record(0, "baseline", 0, traffic_summary(0, 60, 40, 0, 0, 60, 40)),
      penetration_record(50, "gnep", 0, traffic_summary(16, 50, 44, 40, 48, 58, 41)),
      penetration_record(50, "gnep", 1, traffic_summary(16, 54, 46, 44, 50, 62, 43)),
      penetration_record(50, "baseline", 0, traffic_summary(16, 56, 45, 50, 49, 60, 42)),
  };
  const SweepTables t = make_sweep_tables(records);
  EXPECT_NE(t.markdown.find("| CAV penetration | planner | runs | all: energy [g/veh] | all: travel time [s] | "
                            "CAVs: energy [g/veh] | CAVs: travel time [s] | humans: energy [g/veh] | "
                            "humans: travel time [s] | CAVs arrived | collisions sumo / geometric |"),
            std::string::npos)
      << t.markdown;
  // gnep at 50 %: two trials, all 50 and 54 g: 52 ± 2.8.
  EXPECT_NE(t.markdown.find("| 50 % CAVs | gnep | 2 | 52.0 ± 2.8 [26.6, 77.4] | 45.0 ± 1.4"), std::string::npos)
      << t.markdown;
  // Without CAVs the CAV columns have nothing to average, and the ego's
  // improvement does not exist.
  EXPECT_NE(t.markdown.find("| 0 % CAVs | gnep | 1 | 60.0 | 40.0 | n/a | n/a | 60.0 | 40.0 | 0 of 0 | 0 / 0 |"),
            std::string::npos)
      << t.markdown;
  EXPECT_NE(t.markdown.find("| 1 | 0 % CAVs | n/a |"), std::string::npos) << t.markdown;
  EXPECT_NE(t.groups_csv.find("pen_050,\"50 % CAVs\",gnep,all,energy_sumo_g_mean,52.000000,2.828427,"),
            std::string::npos)
      << t.groups_csv;
  EXPECT_NE(t.groups_csv.find("pen_050,\"50 % CAVs\",baseline,cavs,travel_time_s_mean,49.000000,,,,1"),
            std::string::npos)
      << t.groups_csv;
  // Runs without traffic have no group table.
  EXPECT_TRUE(make_sweep_tables({record("gnep", 0, summary(90, 400, 50, 200))}).groups_csv.empty());
}

}  // namespace
}  // namespace gnep::cosim
