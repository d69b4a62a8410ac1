// gnep-cosim as a user meets it: every kind of bad input gets one error line
// naming the file or option and the field, exit status 2, and no summary.json.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "gnep/planner/solver.h"
#include "test_support.h"

namespace gnep::cosim {
namespace {

using testing::data_dir;
using testing::fresh_temp_dir;
using testing::ProcessResult;
using testing::read_text;
using testing::run_process;
using testing::write_text;

struct Cli {
  std::filesystem::path dir;
  ProcessResult run(const std::string& args) const { return run_process(testing::kCosimBinary + " " + args, dir); }
  std::filesystem::path out() const { return dir / "out"; }
};

Cli cli(const std::string& name) { return {fresh_temp_dir("cli_" + name)}; }

void expect_input_error(const Cli& c, const ProcessResult& r, const std::vector<std::string>& mentions) {
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  for (const auto& m : mentions) EXPECT_NE(r.err.find(m), std::string::npos) << "mentions " << m << ": " << r.err;
  EXPECT_FALSE(std::filesystem::exists(c.out() / "summary.json"));
}

std::string scenario_with(const std::string& extra) {
  return "net_file: " + (data_dir() / "two_lane/two_lane.net.xml").string() + "\n" + "additional_files: [" +
         (data_dir() / "two_lane/vtypes.add.xml").string() + "]\n" + extra;
}

TEST(Cli, HelpDocumentsEveryRunOption) {
  const Cli c = cli("help");
  const ProcessResult r = c.run("run --help");
  EXPECT_EQ(r.exit_status, 0);
  for (const char* option : {"--scenario FILE", "--planner NAME", "--seed N", "--out DIR", "--gui", "--traci HOST:PORT",
                             "--traci-order N", "--quiet"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  }
  // --solver's list is planner's solver table, for run and solve alike.
  const ProcessResult solve = c.run("solve --help");
  for (const planner::SolverEntry& e : planner::solver_table()) {
    const std::string line = std::string(e.name) + ": " + e.summary;
    EXPECT_NE(r.out.find(line), std::string::npos) << line;
    EXPECT_NE(solve.out.find(line), std::string::npos) << line;
  }
  EXPECT_EQ(c.run("--help").exit_status, 0);
}

TEST(Cli, MissingScenarioFile) {
  const Cli c = cli("missing");
  expect_input_error(c, c.run("run --scenario /nope/s.yaml --out " + c.out().string()), {"/nope/s.yaml", "not found"});
}

TEST(Cli, MalformedScenario) {
  const Cli c = cli("malformed");
  write_text(c.dir / "s.yaml", scenario_with("speed_preferences_mps: [17, 14\n"));
  expect_input_error(c, c.run("run --scenario " + (c.dir / "s.yaml").string() + " --out " + c.out().string()),
                     {"s.yaml", "not valid YAML"});
}

TEST(Cli, UnknownScenarioField) {
  const Cli c = cli("unknown_field");
  write_text(c.dir / "s.yaml", scenario_with("speed_prefs: [17]\n"));
  expect_input_error(c, c.run("run --scenario " + (c.dir / "s.yaml").string() + " --out " + c.out().string()),
                     {"s.yaml:3", "'speed_prefs'", "unknown field"});
}

TEST(Cli, ValueOutOfRange) {
  const Cli c = cli("range");
  write_text(c.dir / "s.yaml", scenario_with("impeding_vehicle:\n  max_speed_mps: 400\n"));
  expect_input_error(c, c.run("run --scenario " + (c.dir / "s.yaml").string() + " --out " + c.out().string()),
                     {"s.yaml:4", "'impeding_vehicle.max_speed_mps'", "[0.1, 40] m/s", "got '400'"});
}

TEST(Cli, BadTrafficValueNamesTheField) {
  const Cli c = cli("traffic_range");
  write_text(c.dir / "s.yaml", scenario_with("traffic:\n  flows:\n    - {lane: 1, car_following: wiedemann}\n"));
  expect_input_error(c, c.run("run --scenario " + (c.dir / "s.yaml").string() + " --out " + c.out().string()),
                     {"s.yaml:5", "'traffic.flows[0].car_following'", "krauss or idm", "got 'wiedemann'"});
}

TEST(Cli, PositionOffTheRoadIsFoundOnceTheNetIsLoaded) {
  const Cli c = cli("offroad");
  write_text(c.dir / "s.yaml", scenario_with("travel_distance_m: 5000\n"));
  expect_input_error(c, c.run("run --scenario " + (c.dir / "s.yaml").string() + " --out " + c.out().string()),
                     {"s.yaml", "'travel_distance_m'", "edge 'road'"});
}

TEST(Cli, ARunRemovesAnEarlierRunsSummaryBeforeItStarts) {
  // A run into the folder of a finished run must not leave the old
  // summary.json in place: the folder of a run killed early would claim
  // completion with the old seed's results. This run fails once SUMO has
  // loaded the net (like a kill, after it started): no summary.json remains.
  const Cli c = cli("old_summary");
  std::filesystem::create_directories(c.out());
  write_text(c.out() / "summary.json", "{\"seed\": 99}\n");
  write_text(c.dir / "s.yaml", scenario_with("travel_distance_m: 5000\n"));
  const ProcessResult r = c.run("run --scenario " + (c.dir / "s.yaml").string() + " --out " + c.out().string());
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(c.out() / "summary.json"));
}

TEST(Cli, WhatTheScenarioNamesIsCheckedAgainstTheLoadedFilesBeforeSpawning) {
  // Left to SUMO, these fail inside it (exit 1, the field not named), some
  // with values inside the documented ranges (tests/cosim/data/bad_scenarios).
  const Cli c = cli("sumo_checks");
  const auto bad = std::filesystem::path(GNEP_SOURCE_DIR) / "tests/cosim/data/bad_scenarios";
  for (const auto& [file, mentions] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"unknown_cav_type.yaml", {"'cav_type'", "vehicle type", "'lorry'"}},
           {"unknown_impeding_type.yaml", {"'impeding_vehicle.type'", "'tractor'"}},
           {"unknown_road_edge.yaml", {"'road_edge'", "'motorway'"}},
           {"cav_spacing_7.yaml", {"'cav_spacing_m'", "at least 7.5 m", "got 7 m"}},
           {"cav_start_speed_20.yaml", {"'cav_start_speed_mps'", "at most 17 m/s", "got 20 m/s"}},
           {"impeding_start_speed_6.yaml", {"'impeding_vehicle.start_speed_mps'", "at most 5 m/s", "'impeding'"}},
           {"name_invalid_utf8.yaml", {"'name'", "UTF-8"}},
           {"additional_files_empty.yaml", {"'additional_files'"}}}) {
    std::vector<std::string> all = mentions;
    all.push_back((bad / file).string());
    expect_input_error(c, c.run("run --quiet --scenario " + (bad / file).string() + " --out " + c.out().string()), all);
    EXPECT_FALSE(std::filesystem::exists(c.out() / "trajectories.csv")) << file << ": nothing ran";
  }
  // At the limits the checks state, SUMO inserts every vehicle and the run works.
  write_text(c.dir / "edge.yaml", scenario_with("max_time_s: 1\ncav_spacing_m: 7.5\n"
                                                "impeding_vehicle:\n  start_speed_mps: 5\n"));
  const ProcessResult ok =
      c.run("run --quiet --scenario " + (c.dir / "edge.yaml").string() + " --out " + c.out().string());
  EXPECT_EQ(ok.exit_status, 0) << ok.err;
  // A moving column: 7.5 m + tau v = 17.5 m at 10 m/s is refused by SUMO
  // ("did not insert cav2" before), so the check asks for the margin on top.
  write_text(c.dir / "moving.yaml", scenario_with("max_time_s: 1\ncav_start_speed_mps: 10\ncav_spacing_m: 17.5\n"));
  expect_input_error(c,
                     c.run("run --quiet --scenario " + (c.dir / "moving.yaml").string() + " --out " + c.out().string()),
                     {"moving.yaml", "'cav_spacing_m'", "at least 17.55 m"});
  write_text(c.dir / "moving.yaml", scenario_with("max_time_s: 1\ncav_start_speed_mps: 10\ncav_spacing_m: 17.55\n"));
  const ProcessResult moving =
      c.run("run --quiet --scenario " + (c.dir / "moving.yaml").string() + " --out " + c.out().string());
  EXPECT_EQ(moving.exit_status, 0) << moving.err;
}

// An additional file that exists but is not SUMO XML: exit 2 and one line
// naming additional_files[i], where SUMO would print its parser's errors
// and the run exit 1.
TEST(Cli, AnAdditionalFileThatIsNotXmlNamesTheField) {
  const Cli c = cli("not_xml");
  for (const std::string bad : {"/etc/passwd", "/proc/self/status"}) {
    write_text(c.dir / "s.yaml", "net_file: " + (data_dir() / "two_lane/two_lane.net.xml").string() +
                                     "\nadditional_files: [" + (data_dir() / "two_lane/vtypes.add.xml").string() +
                                     ", " + bad + "]\n");
    expect_input_error(c, c.run("run --quiet --scenario " + (c.dir / "s.yaml").string() + " --out " + c.out().string()),
                       {"s.yaml:2", "'additional_files[1]'", "a SUMO XML file", bad});
    EXPECT_FALSE(std::filesystem::exists(c.out() / "trajectories.csv")) << bad << ": nothing ran";
  }
}

TEST(Cli, UnknownPlanner) {
  const Cli c = cli("planner");
  expect_input_error(c, c.run("run --planner magic --out " + c.out().string()), {"--planner", "'magic'", "sumo"});
}

TEST(Cli, BadOptions) {
  const Cli c = cli("options");
  expect_input_error(c, c.run("run --seed -3 --out " + c.out().string()), {"--seed"});
  expect_input_error(c, c.run("run --frobnicate"), {"--frobnicate"});
  expect_input_error(c, c.run("run --traci nohost --out " + c.out().string()), {"--traci", "HOST:PORT"});
  expect_input_error(c, c.run("fly"), {"'fly'"});
  expect_input_error(c, c.run("run --planner gnep --plant magic --out " + c.out().string()), {"--plant", "'magic'"});
  expect_input_error(c, c.run("run --planner gnep --solver simplex --out " + c.out().string()),
                     {"--solver", "expected one of bnb, bonmin or enumeration", "'simplex'"});
  expect_input_error(c, c.run("run --planner gnep --solver bnb-classic --out " + c.out().string()),
                     {"--solver", "'bnb-classic'"});
}

// The real-valued options are read as every command reads a number
// (core::parse_real): the whole text a finite number in the stated range,
// no leading blank, no trailing text.
TEST(Cli, RealValuedOptionsAreReadStrictly) {
  const Cli c = cli("reals");
  const std::string run = "run --planner gnep --out " + c.out().string();
  expect_input_error(c, c.run(run + " --v2v-loss ' 0.5'"), {"--v2v-loss", "a number in [0, 1]", "' 0.5'"});
  expect_input_error(c, c.run(run + " --v2v-loss 1.5"), {"--v2v-loss", "a number in [0, 1]"});
  expect_input_error(c, c.run(run + " --gne-epsilon 0"), {"--gne-epsilon", "a number in (0, 1000000]"});
  expect_input_error(c, c.run(run + " --gne-epsilon 1e-3x"), {"--gne-epsilon", "'1e-3x'"});
  expect_input_error(c, c.run(run + " --solver-time-limit nan"), {"--solver-time-limit", "a number in (0, 3600]"});
  expect_input_error(c, c.run(run + " --solver-time-limit -1"), {"--solver-time-limit", "'-1'"});
  const std::string instance = std::string(GNEP_SOURCE_DIR) + "/tests/planner/data/run_000.json";
  expect_input_error(c, c.run("solve " + instance + " --time-limit 0"), {"--time-limit", "a number in (0, 86400]"});
  expect_input_error(c, c.run("solve " + instance + " --time-limit 1s"), {"--time-limit", "'1s'"});
}

TEST(Cli, GuiRunsTheScenarioInSumoGuiOverTraci) {
  // sumo-gui needs a display: Xvfb (tools/setup.sh installs it) provides one.
  const Cli c = cli("gui");
  write_text(c.dir / "s.yaml", scenario_with("max_time_s: 2\n"));
  const ProcessResult gui = run_process("xvfb-run -a " + testing::kCosimBinary + " run --gui --quiet --scenario " +
                                            (c.dir / "s.yaml").string() + " --out " + c.out().string(),
                                        c.dir);
  ASSERT_EQ(gui.exit_status, 0) << gui.err;
  const auto s = nlohmann::json::parse(read_text(c.out() / "summary.json"));
  EXPECT_EQ(s["sumo"]["backend"], "traci");
  EXPECT_NEAR(s["sim_time_s"].get<double>(), 2.0, 1e-6);
}

TEST(Cli, SolveReadsARecordedInstance) {
  const Cli c = cli("solve");
  write_text(c.dir / "s.yaml", scenario_with("max_time_s: 1\n"));
  const ProcessResult run = c.run("run --planner gnep --quiet --scenario " + (c.dir / "s.yaml").string() +
                                  " --dump-miqp " + (c.dir / "miqp").string() + " --out " + c.out().string());
  ASSERT_EQ(run.exit_status, 0) << run.err;
  const auto instance = c.dir / "miqp" / "step000002_cav2.json";
  ASSERT_TRUE(std::filesystem::exists(instance));
  const ProcessResult ours = c.run("solve " + instance.string());
  ASSERT_EQ(ours.exit_status, 0) << ours.err;
  EXPECT_NE(ours.out.find("status     Optimal"), std::string::npos) << ours.out;
  EXPECT_NE(ours.out.find("gap        0"), std::string::npos) << ours.out;
  const Cli errors = cli("solve_errors");
  expect_input_error(errors, errors.run("solve " + (c.dir / "none.json").string()), {"none.json"});
  expect_input_error(errors, errors.run("solve " + instance.string() + " --solver simplex"), {"--solver", "'simplex'"});
}

TEST(Cli, SolveExitStatusTellsBadInputFromNoSolution) {
  // The bad-input reproducers (tests/planner/data/bad_input/README.md).
  const Cli c = cli("solve_exit");
  const std::filesystem::path bad = std::filesystem::path(GNEP_SOURCE_DIR) / "tests/planner/data/bad_input";
  for (const auto& [file, field] :
       std::vector<std::pair<std::string, std::string>>{{"v_ref_huge.json", "'mpc.v_ref_mps'"},
                                                        {"speed_weight_huge.json", "'mpc.params.weights.speed'"},
                                                        {"dt_huge.json", "'mpc.params.dt_s'"},
                                                        {"lane_width_tiny.json", "'mpc.params.lane_width_m'"},
                                                        {"num_lanes_huge.json", "'mpc.params.num_lanes'"},
                                                        {"horizon_wraps.json", "'mpc.params.horizon_steps'"},
                                                        {"number_overflow.json", "'mpc.s_ref_m'"},
                                                        {"format_not_a_string.json", "'format'"},
                                                        {"version_a_string.json", "'version'"},
                                                        {"reference_solver_a_number.json", "'reference.solver'"}}) {
    for (const char* solver : {"bnb", "bonmin"})
      expect_input_error(c, c.run("solve " + (bad / file).string() + " --solver " + solver), {file, field});
  }
  // Read, but no solution: exit 3 with the status printed, never Optimal nan.
  const ProcessResult none =
      c.run("solve " + (bad / "miqp_objective_overflows.json").string() + " --solver enumeration");
  EXPECT_EQ(none.exit_status, 3) << none.out << none.err;
  EXPECT_NE(none.out.find("status     NumericalError"), std::string::npos) << none.out;
  const ProcessResult help = c.run("solve --help");
  EXPECT_EQ(help.exit_status, 0);
  for (const char* line : {"  0  a solution was found", "  2  bad input", "  3  the instance was read but"})
    EXPECT_NE(help.out.find(line), std::string::npos) << line;
}

nlohmann::json without_wall_time(nlohmann::json s) {
  s.erase("wall_time_s");
  s["scenario"].erase("file");
  return s;
}

TEST(Cli, DefaultRunIsSubScenario1AndTheSeedReproducesIt) {
  const Cli c = cli("seed");
  const auto a = c.dir / "a", b = c.dir / "b", other = c.dir / "other";
  ASSERT_EQ(c.run("run --planner sumo --quiet --seed 5 --out " + a.string()).exit_status, 0);
  ASSERT_EQ(c.run("run --planner sumo --quiet --seed 5 --out " + b.string()).exit_status, 0);
  ASSERT_EQ(c.run("run --planner sumo --quiet --seed 6 --out " + other.string()).exit_status, 0);
  const auto sa = nlohmann::json::parse(read_text(a / "summary.json"));
  EXPECT_EQ(sa["scenario"]["name"], "paper_1");
  EXPECT_EQ(without_wall_time(sa), without_wall_time(nlohmann::json::parse(read_text(b / "summary.json"))));
  EXPECT_EQ(read_text(a / "trajectories.csv"), read_text(b / "trajectories.csv"));
  // SUMO's driver imperfection (sigma 0.5) draws from the seed.
  EXPECT_NE(read_text(a / "trajectories.csv"), read_text(other / "trajectories.csv"));
}

// The V2V channel's losses are a random stream of the run: the seed decides
// them. With the ideal plant the CAVs carry no noise, so without losses two
// seeds give the same trajectories (the control), and with losses the same
// seed gives the same run and another seed another one.
TEST(Cli, V2vLossesFollowTheRunSeed) {
  const Cli c = cli("v2v_seed");
  write_text(c.dir / "short.yaml", scenario_with("max_time_s: 20\n"));
  const auto run = [&](const std::string& name, const std::string& args) {
    const auto out = c.dir / name;
    const ProcessResult r = c.run("run --planner gnep --plant ideal --no-ni-gap --quiet --scenario " +
                                  (c.dir / "short.yaml").string() + " " + args + " --out " + out.string());
    EXPECT_EQ(r.exit_status, 0) << r.err;
    return read_text(out / "trajectories.csv");
  };
  const std::string lossless1 = run("lossless1", "--seed 1"), lossless2 = run("lossless2", "--seed 2");
  ASSERT_FALSE(lossless1.empty());
  ASSERT_EQ(lossless1, lossless2) << "without losses the seed must not matter here";
  const std::string lossy1 = run("lossy1", "--seed 1 --v2v-loss 0.5");
  EXPECT_EQ(lossy1, run("lossy1_again", "--seed 1 --v2v-loss 0.5"));
  EXPECT_NE(lossy1, run("lossy2", "--seed 2 --v2v-loss 0.5"));
  EXPECT_NE(lossy1, lossless1);
}

}  // namespace
}  // namespace gnep::cosim
