// gnep-cosim sweep end to end, with the `sumo` planner (cheap and real):
// resumability, a killed and restarted sweep, failures recorded.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "gnep/test_support/wait.h"
#include "test_support.h"

namespace gnep::cosim {
namespace {

using testing::fresh_temp_dir;
using testing::read_text;
using testing::run_process;
using testing::write_text;

std::string sweep(const std::filesystem::path& out, const std::string& extra = "") {
  return testing::kCosimBinary + " sweep --planners sumo --trials 2 --jobs 2 --no-figures --out " + out.string() + " " +
         extra;
}

TEST(SweepCommand, RestartSkipsCompleteRunsAndGivesTheSameTable) {
  const auto dir = fresh_temp_dir("sweep_resume");
  const auto first = run_process(sweep(dir / "s"), dir);
  ASSERT_EQ(first.exit_status, 0) << first.err;
  const std::string table = read_text(dir / "s" / "table.md");
  EXPECT_NE(table.find("| (17, 14, 11, 8) | sumo | 2 |"), std::string::npos) << table;
  const auto again = run_process(sweep(dir / "s"), dir);
  ASSERT_EQ(again.exit_status, 0) << again.err;
  EXPECT_NE(again.err.find("8 of 8 runs already complete"), std::string::npos) << again.err;
  EXPECT_EQ(read_text(dir / "s" / "table.md"), table);
}

TEST(SweepCommand, KilledAndRestartedSweepMatchesAnUninterruptedOne) {
  const auto dir = fresh_temp_dir("sweep_kill");
  ASSERT_EQ(run_process(sweep(dir / "whole", "--jobs 1"), dir).exit_status, 0);
  // Start the same sweep one run at a time and kill it (and its running
  // child) after its first run completed.
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    execl("/bin/sh", "sh", "-c", (sweep(dir / "killed", "--jobs 1") + " >/dev/null 2>&1").c_str(), nullptr);
    _exit(127);
  }
  test_support::wait_until(
      [&] { return std::filesystem::exists(dir / "killed/runs/paper_1/sumo/trial0/summary.json"); }, 60.0);
  ::kill(-pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  ASSERT_FALSE(std::filesystem::exists(dir / "killed/table.md")) << "killed before the end";
  const auto resumed = run_process(sweep(dir / "killed", "--jobs 1"), dir);
  ASSERT_EQ(resumed.exit_status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("already complete"), std::string::npos) << resumed.err;
  EXPECT_EQ(read_text(dir / "killed/table.md"), read_text(dir / "whole/table.md"));
}

TEST(SweepCommand, DrawsTheFiguresOfTheFirstSubScenario) {
  const auto dir = fresh_temp_dir("sweep_figures");
  const auto r =
      run_process(testing::kCosimBinary + " sweep --planners sumo --trials 1 --out " + (dir / "s").string(), dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  // With only the sumo planner there is no MPC cost or intention to draw: Fig. 5 only.
  EXPECT_GT(std::filesystem::file_size(dir / "s/figures/fig5_ego_trajectory.png"), 10000u);
  EXPECT_FALSE(std::filesystem::exists(dir / "s/figures/fig4_closed_loop_cost.png"));
}

TEST(SweepCommand, FailedRunsAreRecordedAndTheSweepGoesOn) {
  const auto dir = fresh_temp_dir("sweep_fail");
  // Loads fine, but 5 km of travel does not fit the 1.5 km road: each run
  // fails once SUMO has loaded the net.
  write_text(dir / "base.yaml",
             "net_file: " + (testing::data_dir() / "two_lane/two_lane.net.xml").string() + "\nadditional_files: [" +
                 (testing::data_dir() / "two_lane/vtypes.add.xml").string() + "]\ntravel_distance_m: 5000\n");
  const auto r = run_process(sweep(dir / "s", "--trials 1 --scenario " + (dir / "base.yaml").string()), dir);
  EXPECT_EQ(r.exit_status, 1) << r.err;
  EXPECT_NE(r.err.find("4 run(s) failed"), std::string::npos) << r.err;
  const std::string failure = read_text(dir / "s/runs/paper_3/sumo/trial0/failed.json");
  EXPECT_NE(failure.find("travel_distance_m"), std::string::npos) << failure;
  EXPECT_NE(failure.find("\"exit_status\": 2"), std::string::npos) << failure;
  EXPECT_NE(read_text(dir / "s/table.md").find("- paper_4/sumo/trial0"), std::string::npos);
}

TEST(SweepCommand, BadOptionsAreInputErrors) {
  const auto dir = fresh_temp_dir("sweep_bad");
  EXPECT_EQ(run_process(testing::kCosimBinary + " sweep --trials 2", dir).exit_status, 2);  // no --out
  EXPECT_EQ(run_process(sweep(dir / "s", "--set most"), dir).exit_status, 2);
  EXPECT_EQ(
      run_process(testing::kCosimBinary + " sweep --planners warp --out " + (dir / "s").string(), dir).exit_status, 2);
  EXPECT_EQ(run_process(sweep(dir / "s", "--jobs 0"), dir).exit_status, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "s"));
}

// The penetration options: each bad value is one error line naming
// its option, exit 2, and nothing is written.
TEST(SweepCommand, BadPenetrationValuesNameTheOption) {
  const auto dir = fresh_temp_dir("sweep_bad_penetration");
  const std::string paper_1 = (testing::data_dir() / "scenarios/paper_1.yaml").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--set penetration --penetrations 120", "--penetrations"},
      {"--set penetration --penetrations 0,50,50", "--penetrations"},
      {"--set penetration --penetrations 0,x", "--penetrations"},
      {"--set penetration --penetrations 0,1", "--penetrations"},  // both 0 CAVs of 32 slots
      {"--penetrations 25", "--penetrations"},                     // without --set penetration
      {"--set penetration --scenario " + paper_1, "--scenario"},   // no mixed traffic to automate
  };
  for (const auto& [options, option] : cases) {
    const auto r = run_process(sweep(dir / "s", options), dir);
    EXPECT_EQ(r.exit_status, 2) << options;
    EXPECT_NE(r.err.find(option), std::string::npos) << options << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << options << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "s"));
}

// A small penetration sweep end to end with the sumo planner: the run
// without CAVs lasts until the pattern's humans arrive, the table has the
// shares and the traffic groups, and a restart reuses every run.
TEST(SweepCommand, PenetrationSweepRunsEveryShareAndTabulatesTheGroups) {
  const auto dir = fresh_temp_dir("sweep_penetration");
  write_text(
      dir / "mixed.yaml",
      "net_file: " + (testing::data_dir() / "two_lane/two_lane.net.xml").string() + "\nadditional_files: [" +
          (testing::data_dir() / "two_lane/vtypes.add.xml").string() +
          "]\nimpeding_vehicle: {enabled: false}\ntravel_distance_m: 100\nmax_time_s: 40\n"
          "traffic:\n  warmup_s: 20\n  flows: [{lane: 0, vehicles_per_hour: 300}, {lane: 1, vehicles_per_hour: 300}]\n"
          "  mixed_insertion: {cavs: 2, cav_penetration: 0.5}\n");
  const std::string options =
      "--set penetration --penetrations 0,50,100 --trials 1 --scenario " + (dir / "mixed.yaml").string();
  const auto r = run_process(sweep(dir / "s", options), dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const std::string table = read_text(dir / "s/table.md");
  for (const char* row : {"| 0 % CAVs | sumo | 1 |", "| 50 % CAVs | sumo | 1 |", "| 100 % CAVs | sumo | 1 |"}) {
    EXPECT_NE(table.find(row), std::string::npos) << row << "\n" << table;
  }
  EXPECT_NE(table.find("| 0 % CAVs | sumo | 1 | "), std::string::npos) << table;
  EXPECT_NE(read_text(dir / "s/table_groups.csv").find("pen_100,\"100 % CAVs\",sumo,cavs,travel_time_s_mean,"),
            std::string::npos);
  const auto none = nlohmann::json::parse(read_text(dir / "s/runs/pen_000/sumo/trial0/summary.json"));
  EXPECT_TRUE(none["ego_id"].is_null());
  EXPECT_EQ(none["traffic"]["groups"]["cavs"]["vehicles"], 0);
  for (const char* hv : {"hv1", "hv2", "hv3", "hv4"}) {
    EXPECT_TRUE(none["traffic"]["humans"][hv]["reached_end"].get<bool>()) << hv;
  }
  EXPECT_LT(none["sim_time_s"].get<double>(), 40.0);  // ended when they arrived, not at the limit
  const auto all = nlohmann::json::parse(read_text(dir / "s/runs/pen_100/sumo/trial0/summary.json"));
  EXPECT_EQ(all["vehicles"].size(), 4u);
  EXPECT_EQ(all["scenario"]["traffic"]["mixed_insertion"]["vehicles"], 4);
  const auto again = run_process(sweep(dir / "s", options), dir);
  EXPECT_NE(again.err.find("3 of 3 runs already complete"), std::string::npos) << again.err;
}

TEST(SweepCommand, AResumeWithAnotherScenarioRedoesEveryRun) {
  // A resumed sweep must not skip the runs of the old --scenario and report
  // their table as the new one's.
  const auto dir = fresh_temp_dir("sweep_other_base");
  const std::string common = "net_file: " + (testing::data_dir() / "two_lane/two_lane.net.xml").string() +
                             "\nadditional_files: [" + (testing::data_dir() / "two_lane/vtypes.add.xml").string() +
                             "]\nmax_time_s: 5\n";
  write_text(dir / "a.yaml", common);
  write_text(dir / "b.yaml", common + "cav_spacing_m: 20\n");
  const std::string planned = "--trials 1 --jobs 1 --scenario ";
  ASSERT_EQ(run_process(sweep(dir / "s", planned + (dir / "a.yaml").string()), dir).exit_status, 0);
  const std::string old_job = read_text(dir / "s/runs/paper_2/sumo/trial0/job.json");
  const auto again = run_process(sweep(dir / "s", planned + (dir / "b.yaml").string()), dir);
  ASSERT_EQ(again.exit_status, 0) << again.err;
  EXPECT_EQ(again.err.find("already complete"), std::string::npos) << again.err;
  EXPECT_NE(read_text(dir / "s/runs/paper_2/sumo/trial0/job.json"), old_job);
  const auto summary = nlohmann::json::parse(read_text(dir / "s/runs/paper_2/sumo/trial0/summary.json"));
  EXPECT_EQ(summary["scenario"]["cav_spacing_m"], 20.0);
  // And the same scenario again is a plain resume.
  const auto resumed = run_process(sweep(dir / "s", planned + (dir / "b.yaml").string()), dir);
  EXPECT_NE(resumed.err.find("4 of 4 runs already complete"), std::string::npos) << resumed.err;
}

}  // namespace
}  // namespace gnep::cosim
