#include "gnep/planner/baseline_predictor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace gnep::planner {
namespace {

const BaselinePredictorParams kPaper;  // a0 1.15, b0 2.94, band 0.35, T 1 s, delta 4, s0 4 m

VehicleObservation vehicle(double s, double v, double a = 0.0, double l = 0.0, double l_dot = 0.0) {
  VehicleObservation o;
  o.id = "nv";
  o.s_m = s;
  o.speed_mps = v;
  o.accel_mps2 = a;
  o.l_lane = l;
  o.lateral_rate_lane_ps = l_dot;
  return o;
}

// An ego at s (constant speed v, no plan yet) wanting v_r.
EgoContext ego_at(double s, double v, double v_r) {
  EgoContext e;
  e.observation = vehicle(s, v);
  e.observation.id = "ego";
  e.observation.is_cav = true;
  e.observation.speed_preference_mps = v_r;
  return e;
}

NeighbourTrajectory predict(const VehicleObservation& v, const EgoContext& ego,
                            NeighbourRole role = NeighbourRole::kOther, const BaselinePredictorParams& c = kPaper,
                            const MpcParams& p = {}) {
  return BaselinePredictor(c).predict(v, role, ego, p);
}

// ---- (13a): the assumed acceleration a_r -------------------------------------------

TEST(planner_baseline_predictor, AccelerationBandOnTheMeasurement) {
  EXPECT_EQ(baseline_acceleration(0.5, 10.0, 14.0, kPaper), 1.15);    // accelerating, below v_r
  EXPECT_EQ(baseline_acceleration(0.35, 10.0, 14.0, kPaper), 1.15);   // on the band edge
  EXPECT_EQ(baseline_acceleration(0.34, 10.0, 14.0, kPaper), 0.0);    // inside the noise band
  EXPECT_EQ(baseline_acceleration(0.5, 14.0, 14.0, kPaper), 0.0);     // already at v_r
  EXPECT_EQ(baseline_acceleration(-0.35, 5.0, 14.0, kPaper), -2.94);  // braking while moving
  EXPECT_EQ(baseline_acceleration(-0.34, 5.0, 14.0, kPaper), 0.0);
  EXPECT_EQ(baseline_acceleration(-2.0, 0.0, 14.0, kPaper), 0.0);  // standing: no reversing
}

// ---- (13b)-(13c): integration with the saturations ---------------------------------

TEST(planner_baseline_predictor, AcceleratesAtA0UpToTheSpeedLimit) {
  // v = 10, a_nv = 1, v_r = 17: a_r = 1.15 until v_max = 17 at t = 7/1.15 = 6.087 s.
  const NeighbourTrajectory nb = predict(vehicle(100.0, 10.0, 1.0), ego_at(0.0, 10.0, 17.0));
  ASSERT_EQ(nb.s_m.size(), 21u);
  EXPECT_DOUBLE_EQ(nb.s_m[0], 100.0);
  EXPECT_NEAR(nb.s_m[5], 100.0 + 10.0 * 2.0 + 0.5 * 1.15 * 4.0, 1e-12);  // t = 2 s: 122.3
  // Past the saturation: s = s0 + v_max t - (v_max - v)^2 / (2 a_0) = 100 + 136 - 49/2.3.
  EXPECT_NEAR(nb.s_m[20], 100.0 + 17.0 * 8.0 - 49.0 / 2.3, 1e-9);  // 214.696
  EXPECT_NEAR(nb.s_m[20] - nb.s_m[19], 17.0 * 0.4, 1e-9);          // at the limit
}

TEST(planner_baseline_predictor, BrakesAtB0ToAStopAndNeverReverses) {
  // v = 10, a_nv = -1: a_r = -2.94, stops after 3.40 s within 100/5.88 = 17.007 m.
  const NeighbourTrajectory nb = predict(vehicle(50.0, 10.0, -1.0), ego_at(0.0, 10.0, 17.0));
  EXPECT_NEAR(nb.s_m[5], 50.0 + 20.0 - 0.5 * 2.94 * 4.0, 1e-12);  // t = 2 s: 64.12
  EXPECT_NEAR(nb.s_m[9], 50.0 + 100.0 / 5.88, 1e-9);              // t = 3.6 s, stopped
  EXPECT_DOUBLE_EQ(nb.s_m[20], nb.s_m[9]);
}

TEST(planner_baseline_predictor, AFasterVehicleKeepsItsSpeed) {
  // 18 m/s > v_max = 17: accelerating (v_r = 20) is saturated at once, no jump down.
  const NeighbourTrajectory nb = predict(vehicle(0.0, 18.0, 1.0), ego_at(-50.0, 10.0, 20.0));
  EXPECT_NEAR(nb.s_m[20], 18.0 * 8.0, 1e-9);
}

TEST(planner_baseline_predictor, TheBandAndVrGiveConstantSpeed) {
  // Inside the band: constant speed.
  NeighbourTrajectory nb = predict(vehicle(0.0, 8.0, 0.3), ego_at(-50.0, 10.0, 17.0));
  EXPECT_NEAR(nb.s_m[20], 64.0, 1e-12);
  // Accelerating, but already faster than the ego's v_r = 11: constant speed.
  nb = predict(vehicle(0.0, 14.0, 1.0), ego_at(-50.0, 10.0, 11.0));
  EXPECT_NEAR(nb.s_m[20], 112.0, 1e-12);
  // The same vehicle for an ego wanting 17: accelerates.
  nb = predict(vehicle(0.0, 14.0, 1.0), ego_at(-50.0, 10.0, 17.0));
  EXPECT_GT(nb.s_m[20], 112.0 + 1.0);
}

// ---- (14): the trailing vehicle -----------------------------------------------------
// A Krauss human (dawdle band sigma * accel = 0.5 * 2.6 = 1.3 m/s^2) measured at
// -1 m/s^2 for one step: with the paper's band alone (13a) would predict it
// braking at b_0 to a stop within 17 m (the case above); its own band says the
// measurement is dawdling, so it keeps its speed. Beyond that band it brakes.
TEST(planner_baseline_predictor, AVehiclesOwnNoiseBandWidensTheBand) {
  VehicleObservation human = vehicle(50.0, 10.0, -1.0);
  human.accel_noise_band_mps2 = 1.3;
  NeighbourTrajectory nb = predict(human, ego_at(0.0, 10.0, 17.0));
  EXPECT_NEAR(nb.s_m[20], 50.0 + 80.0, 1e-12);
  human.accel_noise_band_mps2 = 1.3;
  human.accel_mps2 = -1.3;  // on the widened band's edge: braking
  nb = predict(human, ego_at(0.0, 10.0, 17.0));
  EXPECT_NEAR(nb.s_m[20], 50.0 + 100.0 / 5.88, 1e-9);
  // A band narrower than the paper's never narrows it.
  human.accel_noise_band_mps2 = 0.1;
  human.accel_mps2 = 0.3;
  nb = predict(human, ego_at(0.0, 10.0, 17.0));
  EXPECT_NEAR(nb.s_m[20], 50.0 + 80.0, 1e-12);
  EXPECT_DOUBLE_EQ(with_vehicle_noise_band(kPaper, human).accel_noise_band_mps2, 0.35);
}

TEST(planner_baseline_predictor, DesiredSpeedOfTheTrailingVehicle) {
  EXPECT_EQ(idm_desired_speed(10.0, 14.0), 14.0);  // slower than v_r: v_0 = v_r
  EXPECT_EQ(idm_desired_speed(16.0, 14.0), 16.0);  // faster: its own speed
  EXPECT_EQ(idm_desired_speed(14.0, 14.0), 14.0);
}

TEST(planner_baseline_predictor, IdmInteractionTermDominatesWhenClosingIn) {
  // v = 15 closing at dv = 5 m/s on a gap of 20 m, v_0 = 17:
  // s* = 4 + 1*15 + 15*5 / (2 sqrt(1.15*2.94)) = 39.394 m,
  // a = 1.15 (1 - (15/17)^4 - (39.394/20)^2) = 1.15 (1 - 0.6061 - 3.8798) = -4.0088.
  const double s_star = 4.0 + 15.0 + 75.0 / (2.0 * std::sqrt(1.15 * 2.94));
  EXPECT_NEAR(s_star, 39.39429431143431, 1e-12);
  const double a = idm_acceleration(15.0, 5.0, 20.0, 17.0, kPaper);
  EXPECT_NEAR(a, 1.15 * (1.0 - std::pow(15.0 / 17.0, 4) - std::pow(s_star / 20.0, 2)), 1e-12);
  EXPECT_NEAR(a, -4.008797701469123, 1e-9);
  EXPECT_LT(a, -1.15 * 3.0);  // the interaction term, not the free-road one
  // Opening up fast (dv = -20): max{0, .} clamps s* to s_0 = 4 m.
  EXPECT_NEAR(idm_acceleration(10.0, -20.0, 30.0, 17.0, kPaper),
              1.15 * (1.0 - std::pow(10.0 / 17.0, 4) - std::pow(4.0 / 30.0, 2)), 1e-12);
  // Free road: (v/v_0)^4 only, at v_0 exactly zero acceleration but for s_0.
  EXPECT_NEAR(idm_acceleration(17.0, 0.0, 1e9, 17.0, kPaper), 0.0, 1e-9);
  // No gap left: the floor keeps it finite (and braking).
  EXPECT_TRUE(std::isfinite(idm_acceleration(10.0, 0.0, -3.0, 17.0, kPaper)));
  EXPECT_LT(idm_acceleration(10.0, 0.0, -3.0, 17.0, kPaper), -100.0);
}

TEST(planner_baseline_predictor, TrailingVehicleFollowsTheEgosPlanByHand) {
  // One IDM sub-step per MPC step: the first step is a hand computation.
  // Ego (5 m long) at 50 m, 10 m/s constant; the trailing vehicle (5 m) at 30 m,
  // 15 m/s: gap 50 - 30 - 5 = 15 m, dv = 5, v_0 = v_r = 17.
  BaselinePredictorParams c = kPaper;
  c.idm_substep_s = 0.4;
  const NeighbourTrajectory nb =
      predict(vehicle(30.0, 15.0), ego_at(50.0, 10.0, 17.0), NeighbourRole::kImmediateTrailing, c);
  const double a = idm_acceleration(15.0, 5.0, 15.0, 17.0, c);
  EXPECT_NEAR(a, -7.479041844686355, 1e-9);
  EXPECT_NEAR(nb.s_m[1], 30.0 + 15.0 * 0.4 + 0.5 * a * 0.16, 1e-12);  // 35.4017
  // Not (13): that would keep 15 m/s (a_nv = 0) and run into the ego.
  EXPECT_LT(nb.s_m[1], 36.0);
}

TEST(planner_baseline_predictor, TrailingVehicleSettlesBehindTheEgo) {
  // Default sub-steps. The ego cruises at 10 m/s; the follower closes from 15 m/s
  // and ends near the IDM equilibrium gap s*(10, 0) / sqrt(1 - (10/17)^4) = 14.9 m,
  // never closer than s_0 = 4 m.
  const EgoContext ego = ego_at(50.0, 10.0, 17.0);
  const NeighbourTrajectory nb = predict(vehicle(30.0, 15.0), ego, NeighbourRole::kImmediateTrailing);
  for (int k = 0; k <= 20; ++k) {
    const double gap = 50.0 + 10.0 * k * 0.4 - nb.s_m[k] - 5.0;
    EXPECT_GT(gap, 4.0) << k;
    if (k > 0) {
      EXPECT_GE(nb.s_m[k], nb.s_m[k - 1]);
    }
  }
  const double speed_at_end = (nb.s_m[20] - nb.s_m[19]) / 0.4;
  EXPECT_NEAR(speed_at_end, 10.0, 0.5);
}

TEST(planner_baseline_predictor, TrailingVehicleStopsBehindAStoppingEgo) {
  // The ego's last plan: braking at 4 m/s^2 from 10 m/s at 40 m to a stop at 52.5 m.
  MpcParams p;
  EgoContext ego = ego_at(40.0, 10.0, 17.0);
  for (int k = 0; k <= p.horizon_steps; ++k) {
    const double t = std::min(k * p.dt_s, 2.5);  // stops after 2.5 s at 4 m/s^2
    ego.trajectory.push_back((State() << 40.0 + 10.0 * t - 2.0 * t * t, 10.0 - 4.0 * t, 0.0, 0.0, 0.0).finished());
  }
  const NeighbourTrajectory nb = predict(vehicle(20.0, 10.0), ego, NeighbourRole::kImmediateTrailing, kPaper, p);
  const double ego_rear = 40.0 + 12.5 - 2.5;
  // Stops behind the ego, at about the stand-still gap s_0 = 4 m; never reverses.
  EXPECT_GT(ego_rear - (nb.s_m[20] + 2.5), 3.0);
  EXPECT_LT(ego_rear - (nb.s_m[20] + 2.5), 6.0);
  EXPECT_NEAR(nb.s_m[20], nb.s_m[19], 0.05);
  for (int k = 1; k <= 20; ++k) EXPECT_GE(nb.s_m[k], nb.s_m[k - 1]);
  // The plan is what counts: against the constant-speed guess it would not stop.
  const NeighbourTrajectory guessed =
      predict(vehicle(20.0, 10.0), ego_at(40.0, 10.0, 17.0), NeighbourRole::kImmediateTrailing);
  EXPECT_GT(guessed.s_m[20], nb.s_m[20] + 20.0);
}

TEST(planner_baseline_predictor, TrailingVehicleDesiredSpeedOnAFreeRoad) {
  // The ego 1 km ahead: no interaction to speak of.
  // Slower than v_r = 10: v_0 = 10, it accelerates towards 10 but not beyond.
  NeighbourTrajectory nb = predict(vehicle(0.0, 8.0), ego_at(1000.0, 10.0, 10.0), NeighbourRole::kImmediateTrailing);
  EXPECT_GT(nb.s_m[20], 8.0 * 8.0 + 1.0);
  EXPECT_LT(nb.s_m[20], 10.0 * 8.0);
  // Faster than v_r: v_0 is its own 16 m/s, it keeps it (up to the tiny s* term).
  nb = predict(vehicle(0.0, 16.0), ego_at(1000.0, 10.0, 10.0), NeighbourRole::kImmediateTrailing);
  EXPECT_NEAR(nb.s_m[20], 16.0 * 8.0, 0.05);
}

TEST(planner_baseline_predictor, RejectsAnEgoTrajectoryOfTheWrongLength) {
  EgoContext ego = ego_at(50.0, 10.0, 17.0);
  ego.trajectory.resize(3, State::Zero());
  EXPECT_THROW(predict(vehicle(0.0, 10.0), ego, NeighbourRole::kImmediateTrailing), std::invalid_argument);
}

// ---- (15): lateral ------------------------------------------------------------------

TEST(planner_baseline_predictor, LaneRateBelowThresholdIsIgnored) {
  EXPECT_EQ(predicted_lane_position(0.05, 0.19, 3.0, 2, kPaper), 0.05);
  EXPECT_EQ(predicted_lane_position(0.95, -0.19, 3.0, 2, kPaper), 0.95);
}

TEST(planner_baseline_predictor, ConstantLaneRateSaturatesAtTheNextLane) {
  // From the right lane centre at 0.5 lane/s: lane 1 after 2 s, then held.
  EXPECT_NEAR(predicted_lane_position(0.0, 0.5, 1.0, 2, kPaper), 0.5, 1e-15);
  EXPECT_NEAR(predicted_lane_position(0.0, 0.5, 2.0, 2, kPaper), 1.0, 1e-15);
  EXPECT_EQ(predicted_lane_position(0.0, 0.5, 5.0, 2, kPaper), 1.0);
  // Exactly at the 0.2 lane/s threshold, mid-change: to lane 1 (not 1.4).
  EXPECT_NEAR(predicted_lane_position(0.4, 0.2, 1.0, 2, kPaper), 0.6, 1e-15);
  EXPECT_EQ(predicted_lane_position(0.4, 0.2, 5.0, 2, kPaper), 1.0);
  // Leftwards from lane 1.
  EXPECT_NEAR(predicted_lane_position(1.0, -0.25, 2.0, 2, kPaper), 0.5, 1e-15);
  EXPECT_EQ(predicted_lane_position(1.0, -0.25, 8.0, 2, kPaper), 0.0);
  // On three lanes: from lane 1 to lane 2, at most one lane of change...
  EXPECT_EQ(predicted_lane_position(1.0, 0.3, 8.0, 3, kPaper), 2.0);
  // ...and a vehicle finishing a change at 0.98 stops at lane 1, not lane 2.
  EXPECT_EQ(predicted_lane_position(0.98, 0.3, 8.0, 3, kPaper), 1.0);
  // No lane beyond the road's: a drift off the leftmost lane is held where it is.
  EXPECT_EQ(predicted_lane_position(1.0, 0.3, 8.0, 2, kPaper), 1.0);
  EXPECT_EQ(predicted_lane_position(-0.05, -0.3, 8.0, 2, kPaper), -0.05);
}

TEST(planner_baseline_predictor, PredictCombinesLongitudinalAndLateral) {
  // Changing to the left at 0.4 lane/s from 0.2: reaches lane 1 after 2 s (k = 5).
  const NeighbourTrajectory nb = predict(vehicle(10.0, 12.0, 0.0, 0.2, 0.4), ego_at(0.0, 10.0, 17.0));
  ASSERT_EQ(nb.l_lane.size(), 21u);
  EXPECT_EQ(nb.id, "nv");
  EXPECT_TRUE(nb.extra_gap_behind_m.empty());
  EXPECT_TRUE(nb.extra_gap_ahead_m.empty());
  EXPECT_NEAR(nb.l_lane[1], 0.36, 1e-12);
  EXPECT_NEAR(nb.l_lane[5], 1.0, 1e-12);
  EXPECT_EQ(nb.l_lane[20], 1.0);
  EXPECT_NEAR(nb.s_m[20], 10.0 + 12.0 * 8.0, 1e-12);
}

}  // namespace
}  // namespace gnep::planner
