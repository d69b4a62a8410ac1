#include "gnep/cosim/sweep/sweep_table.h"

#include <gtest/gtest.h>

namespace gnep::cosim {
namespace {

nlohmann::json summary(double ego_energy, double group_energy, double ego_time, nlohmann::json group_time) {
  return {{"ego_id", "cav1"},
          {"vehicles", {{"cav1", {{"energy_g", ego_energy}, {"energy_sumo_g", ego_energy * 2}, {"travel_time_s", ego_time}}}}},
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
  const std::vector<SweepRecord> records = {record("gnep", 0, summary(90, 400, 50, nullptr)),
                                            record("baseline", 0, summary(100, 500, 50, 250)),
                                            record("gnep", 1, summary(70, 400, 50, 200)),
                                            record("baseline", 1, std::nullopt)};
  const SweepTables t = make_sweep_tables(records);
  // Only trial 0 pairs up: 10 % with no spread; the group travel time is null there.
  EXPECT_NE(t.markdown.find("| 10.0 (paper 8.2) |"), std::string::npos) << t.markdown;
  EXPECT_NE(t.markdown.find("| n/a (paper 6.9) |"), std::string::npos) << t.markdown;
  EXPECT_NE(t.markdown.find("- paper_1/baseline/trial1"), std::string::npos) << t.markdown;
}

}  // namespace
}  // namespace gnep::cosim
