#include "gnep/planner/predictor.h"

namespace gnep::planner {

NeighbourTrajectory ConstantSpeedPredictor::predict(const VehicleObservation& v,
                                                    const MpcParams& p) const {
  NeighbourTrajectory nb;
  nb.id = v.id;
  nb.length_m = v.length_m;
  nb.width_m = v.width_m;
  for (int k = 0; k <= p.horizon_steps; ++k) {
    nb.s_m.push_back(v.s_m + v.speed_mps * k * p.dt_s);
    nb.l_lane.push_back(v.l_lane);
  }
  return nb;
}

}  // namespace gnep::planner
