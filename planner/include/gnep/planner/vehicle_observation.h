// The road-frame state of one vehicle as the co-simulation reports it to the
// planner each planning step (SUMO-free).
#pragma once

#include <string>

#include "gnep/planner/vehicle_model.h"

namespace gnep::planner {

struct VehicleObservation {
  std::string id;
  double s_m = 0.0;     // longitudinal position of the vehicle centre
  double l_lane = 0.0;  // lane position: 0 = right lane centre, 1 = left
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  double lateral_rate_lane_ps = 0.0;  // d l / dt, lane units per second
  double length_m = 5.0;
  double width_m = 1.8;
  bool is_cav = false;                // plans with GNEP-MPC and shares intentions
  double speed_preference_mps = 0.0;  // v_ref of (2a), CAVs only
  // How far accel_mps2 may stray from the acceleration the vehicle sustains
  // for a reason other than the sensor (whose band is the a~ of (13a)): a
  // driver model's own step-to-step randomness, e.g. SUMO's Krauss dawdling,
  // which moves one step's acceleration by up to sigma * accel (m/s^2).
  // 0: none (a CAV's plant, a driver model without dawdling). The prediction
  // (13a) uses the wider of the two bands (baseline_predictor.h).
  double accel_noise_band_mps2 = 0.0;
};

// [s, v, a, l, l_dot] of an observation.
inline State to_state(const VehicleObservation& v) {
  return (State() << v.s_m, v.speed_mps, v.accel_mps2, v.l_lane, v.lateral_rate_lane_ps).finished();
}

}  // namespace gnep::planner
