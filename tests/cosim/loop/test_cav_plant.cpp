// The SiL tracker as cosim runs it: in SUMO's net coordinates, with the road
// orientation and lane position from SUMO's lane geometry.
#include "gnep/cosim/loop/cav_plant.h"

#include <gtest/gtest.h>

#include "gnep/cosim/loop/scenario.h"
#include "gnep/cosim/loop/sumo_launch.h"
#include "test_support.h"

namespace gnep::cosim {
namespace {

class CavPlantTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto dir = testing::fresh_temp_dir("cav_plant");
    sumo = start_embedded_sumo(sumo_args(load_scenario(default_scenario_file()), 1, dir / "sumo.log"));
    road = std::make_unique<RoadFrame>(*sumo, "road", 20.0);
  }
  PlantState drive(std::uint64_t seed, bool noise, double lane_command, double seconds) {
    tracker::SilTrackerOptions options;
    if (!noise) options.noise_covariance.setZero();
    PlantState start;
    start.pose = {0.0, 0.0};
    start.speed_mps = 10.0;
    SilTrackerPlant plant(*road, start, options, seed);
    for (int i = 0; i < static_cast<int>(seconds / 0.1 + 0.5); ++i) plant.step(0.0, lane_command, 0.1);
    return plant.state();
  }
  std::unique_ptr<SumoConnection> sumo;
  std::unique_ptr<RoadFrame> road;
};

TEST_F(CavPlantTest, KeepsItsLaneAtConstantSpeed) {
  const PlantState s = drive(1, false, 0.0, 10.0);
  EXPECT_NEAR(s.pose.s_m, 100.0, 1e-6);
  EXPECT_NEAR(s.pose.l_lanes, 0.0, 1e-9);
  EXPECT_NEAR(s.speed_mps, 10.0, 1e-9);
}

TEST_F(CavPlantTest, ChangesLaneOnTheLaneCommand) {
  const PlantState s = drive(1, false, 1.0, 10.0);
  EXPECT_NEAR(s.pose.l_lanes, 1.0, 0.05);
  EXPECT_NEAR(s.heading_rel_road_rad, 0.0, 0.01);
  EXPECT_GT(s.pose.s_m, 99.0);  // a lane change costs little progress
}

TEST_F(CavPlantTest, TheSeedFixesTheNoise) {
  const PlantState a = drive(7, true, 0.0, 5.0), b = drive(7, true, 0.0, 5.0), c = drive(8, true, 0.0, 5.0);
  EXPECT_EQ(a.pose.s_m, b.pose.s_m);
  EXPECT_EQ(a.pose.l_lanes, b.pose.l_lanes);
  EXPECT_NE(a.pose.s_m, c.pose.s_m);
}

TEST(CavSeed, DiffersPerCavAndPerRun) {
  EXPECT_NE(cav_seed(1, 0), cav_seed(1, 1));
  EXPECT_NE(cav_seed(1, 0), cav_seed(2, 0));
  EXPECT_EQ(cav_seed(3, 2), cav_seed(3, 2));
}

}  // namespace
}  // namespace gnep::cosim
