// The gnep planner as a cosim controller, through a real SUMO (libsumo).
#include "gnep/cosim/loop/mpc_controller.h"

#include <gtest/gtest.h>

#include "gnep/cosim/loop/cosim_run.h"
#include "test_support.h"

namespace gnep::cosim {
namespace {

using testing::fresh_temp_dir;
using testing::read_text;

RunOptions gnep_run(const std::string& name, double max_time_s, const std::string& plant) {
  RunOptions options;
  options.scenario = load_scenario(default_scenario_file());
  options.scenario.max_time_s = max_time_s;
  options.planner = "gnep";
  options.planner_config.plant = plant;
  options.out_dir = fresh_temp_dir(name);
  options.progress_period_s = 0.0;
  options.write_intentions = true;
  return options;
}

TEST(MpcController, GnepShortRunReportsSolverAndGapFigures) {
  const RunOptions options = gnep_run("mpc_gnep", 15.0, "tracker");
  const nlohmann::json s = run_cosim(options);
  // 4 CAVs plan at 10 Hz for 15 s: 150 planning steps, one solve per CAV each.
  EXPECT_EQ(s["solver"]["solves"].get<int>(), 4 * 150);
  EXPECT_EQ(s["solver"]["name"], "bnb");
  EXPECT_GT(s["solver"]["proven_optimal_fraction"].get<double>(), 0.9);
  EXPECT_LE(s["solver"]["time_ms_p50"].get<double>(), s["solver"]["time_ms_p99"].get<double>());
  EXPECT_LE(s["solver"]["time_ms_p99"].get<double>(), s["solver"]["time_ms_max"].get<double>());
  EXPECT_GE(s["ni_gap_max"].get<double>(), s["ni_gap_mean"].get<double>());
  EXPECT_GE(s["ni_gap_mean"].get<double>(), 0.0);
  EXPECT_EQ(s["collisions"]["sumo"], 0);
  EXPECT_EQ(s["collisions"]["geometric"], 0);
  // From rest the CAVs accelerate towards their speed preferences.
  EXPECT_GT(s["vehicles"]["cav1"]["energy_g"].get<double>(), 5.0);
  // Fig. 4 and Fig. 6 inputs: one cost per CAV per planning step; intentions
  // of T + 1 = 21 poses each.
  const std::string costs = read_text(options.out_dir / "closed_loop_cost.csv");
  EXPECT_EQ(std::count(costs.begin(), costs.end(), '\n'), 1 + 4 * 150);
  const std::string intentions = read_text(options.out_dir / "intentions.csv");
  EXPECT_EQ(std::count(intentions.begin(), intentions.end(), '\n'), 1 + 4 * 150 * 21);
}

TEST(MpcController, IdealPlantRunMovesTheCavsAsCommanded) {
  // With the MPC's own model as the plant (--plant ideal) the run goes
  // through: from rest, the CAVs move forward under their commands.
  const RunOptions options = gnep_run("mpc_ideal", 3.0, "ideal");
  const nlohmann::json s = run_cosim(options);
  EXPECT_EQ(s["plant"], "ideal");
  const std::string csv = read_text(options.out_dir / "trajectories.csv");
  const auto last = csv.rfind(",cav1,cav,");
  ASSERT_NE(last, std::string::npos);
  EXPECT_GT(std::stod(csv.substr(last + 10)), 1.0);  // s of the ego after 3 s
  EXPECT_EQ(s["collisions"]["sumo"], 0);
}

TEST(IdealPlant, PropagatesTheLinearModel) {
  PlantState start;
  start.speed_mps = 10.0;
  IdealPlant plant(start, planner::ModelParams{}, 3.2);
  for (int i = 0; i < 10; ++i) plant.step(0.0, 0.0, 0.1);
  EXPECT_NEAR(plant.state().pose.s_m, 10.0, 1e-9);  // 1 s at 10 m/s, no acceleration
  EXPECT_NEAR(plant.state().pose.l_lanes, 0.0, 1e-12);
  for (int i = 0; i < 100; ++i) plant.step(0.0, 1.0, 0.1);
  EXPECT_NEAR(plant.state().pose.l_lanes, 1.0, 1e-3);  // settled in the left lane
}

}  // namespace
}  // namespace gnep::cosim
