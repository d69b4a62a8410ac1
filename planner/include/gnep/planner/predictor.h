// predict() of Algorithm 1: the trajectory assumed for a vehicle that shares
// no intention (or whose intention is missing). One pluggable piece: the
// baseline model (13)-(16) will replace the constant-speed one.
#pragma once

#include "gnep/planner/mpc_problem.h"
#include "gnep/planner/vehicle_observation.h"

namespace gnep::planner {

class Predictor {
 public:
  virtual ~Predictor() = default;
  // The vehicle's positions at now + k dt_s, k = 0..T (T, dt_s from params).
  virtual NeighbourTrajectory predict(const VehicleObservation& vehicle,
                                      const MpcParams& params) const = 0;
};

// Constant speed, constant lane position.
class ConstantSpeedPredictor final : public Predictor {
 public:
  NeighbourTrajectory predict(const VehicleObservation& vehicle,
                              const MpcParams& params) const override;
};

}  // namespace gnep::planner
