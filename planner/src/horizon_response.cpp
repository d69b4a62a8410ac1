#include "horizon_response.h"

namespace gnep::planner::detail {

HorizonResponse::HorizonResponse(const MpcProblem& pb) : model(discretize_zoh(pb.params.model, pb.params.dt_s)) {
  const int T = pb.params.horizon_steps;
  free.resize(static_cast<size_t>(T) + 1);
  free[0] = pb.x0;
  for (int k = 0; k < T; ++k) free[k + 1] = model.A * free[k];
  markov.resize(static_cast<size_t>(T));
  InputMatrix m = model.B;
  for (int i = 0; i < T; ++i) {
    markov[i] = m;
    m = model.A * m;
  }
}

void HorizonResponse::range(int k, int component, int input, double lo, double hi, double* min, double* max) const {
  *min = *max = free[k](component);
  for (int j = 0; j < k; ++j) {
    const double g = gain(k, j, component, input);
    *min += g > 0 ? g * lo : g * hi;
    *max += g > 0 ? g * hi : g * lo;
  }
}

}  // namespace gnep::planner::detail
