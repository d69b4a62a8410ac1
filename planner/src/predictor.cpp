#include "gnep/planner/predictor.h"

namespace gnep::planner {

std::vector<State> constant_speed_states(const VehicleObservation& v, const MpcParams& p) {
  std::vector<State> x;
  for (int k = 0; k <= p.horizon_steps; ++k)
    x.push_back((State() << v.s_m + v.speed_mps * k * p.dt_s, v.speed_mps, 0.0, v.l_lane, 0.0).finished());
  return x;
}

NeighbourTrajectory ConstantSpeedPredictor::predict(const VehicleObservation& v, NeighbourRole, const EgoContext&,
                                                    const MpcParams& p) const {
  NeighbourTrajectory nb;
  nb.id = v.id;
  nb.length_m = v.length_m;
  nb.width_m = v.width_m;
  for (const State& x : constant_speed_states(v, p)) {
    nb.s_m.push_back(x(kS));
    nb.l_lane.push_back(x(kL));
  }
  return nb;
}

}  // namespace gnep::planner
