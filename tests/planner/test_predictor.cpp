#include "gnep/planner/predictor.h"

#include <gtest/gtest.h>

namespace gnep::planner {
namespace {

TEST(planner_predictor, ConstantSpeedKeepsLaneAndSpeed) {
  VehicleObservation v;
  v.id = "iv";
  v.s_m = 200.0;
  v.speed_mps = 5.0;
  v.l_lane = 0.1;
  v.length_m = 12.0;
  MpcParams p;
  const NeighbourTrajectory nb = ConstantSpeedPredictor().predict(v, NeighbourRole::kOther, {}, p);
  ASSERT_EQ(nb.s_m.size(), static_cast<size_t>(p.horizon_steps) + 1);
  EXPECT_EQ(nb.id, "iv");
  EXPECT_EQ(nb.length_m, 12.0);
  EXPECT_DOUBLE_EQ(nb.s_m[10], 200.0 + 5.0 * 10 * p.dt_s);
  EXPECT_EQ(nb.l_lane[20], 0.1);
}

}  // namespace
}  // namespace gnep::planner
