// predict() of Algorithm 1: the trajectory assumed for a vehicle whose
// intention the ego does not use (it shares none, it is missing, or the
// planner shares no intentions at all). One pluggable piece; the default is
// the paper's baseline model (13)-(15), baseline_predictor.h.
#pragma once

#include <vector>

#include "gnep/planner/mpc_problem.h"
#include "gnep/planner/neighbour_selection.h"
#include "gnep/planner/vehicle_observation.h"

namespace gnep::planner {

// What predict() knows about the CAV it predicts for (the ego).
struct EgoContext {
  // The ego now; speed_preference_mps is the v_r of (13)-(14).
  VehicleObservation observation;
  // The ego's last predicted trajectory, i.e. its previous plan shifted to
  // now: states at now + k dt_h, k = 0..T. Empty: a constant-speed guess from
  // `observation` (constant_speed_states) stands in, as at the first step.
  std::vector<State> trajectory;
};

class Predictor {
 public:
  virtual ~Predictor() = default;
  // The vehicle's positions at now + k dt_h, k = 0..T (T, dt_h from params).
  // `role` says whether it is the ego's immediate preceding or trailing
  // vehicle (neighbour_selection.h). Leaves the extra gaps empty: the chance
  // constraints are the planner's decision.
  virtual NeighbourTrajectory predict(const VehicleObservation& vehicle, NeighbourRole role, const EgoContext& ego,
                                      const MpcParams& params) const = 0;
};

// Constant speed, constant lane position; ignores the role and the ego.
class ConstantSpeedPredictor final : public Predictor {
 public:
  NeighbourTrajectory predict(const VehicleObservation& vehicle, NeighbourRole role, const EgoContext& ego,
                              const MpcParams& params) const override;
};

// [s, v, a, l, l_dot] at now + k dt_h, k = 0..T, at constant speed and lane
// position (a = l_dot = 0).
std::vector<State> constant_speed_states(const VehicleObservation& vehicle, const MpcParams& params);

}  // namespace gnep::planner
