#include "nmpc_backend.h"

#include <algorithm>
#include <cmath>

namespace gnep::tracker::nmpc_detail {

void shift_blocks(const double* source, double* target, int offset, int stride, int size, int blocks, double shift) {
  for (int i = 0; i < blocks; ++i) {
    const double position = std::min(i + shift, static_cast<double>(blocks - 1));
    const int k = static_cast<int>(std::floor(position));
    const int next = std::min(k + 1, blocks - 1);
    const double fraction = position - k;
    for (int e = 0; e < size; ++e) {
      const double a = source[offset + stride * k + e];
      const double b = source[offset + stride * next + e];
      target[offset + stride * i + e] = a + fraction * (b - a);
    }
  }
}

void roll_out(const NmpcOptions& options, const StateVector& initial_state, const double* controls,
              std::vector<StateVector>& states) {
  const int steps = options.horizon_steps;
  const double rear_length_m = 0.5 * options.wheelbase_m;
  const double lookahead_s = lookahead_time_s(options);
  states.resize(steps + 1);
  states[0] = initial_state;
  for (int i = 0; i < steps; ++i) {
    const Eigen::Map<const ControlVector> u(controls + 2 * i);
    states[i + 1] = euler_step(states[i], u, rear_length_m, lookahead_s, options.step_s);
  }
}

double tracking_cost(const NmpcOptions& options, const std::vector<StateVector>& states, const double* controls,
                     const std::vector<StateVector>& targets, double steering_slack, double acceleration_slack) {
  const NmpcWeights& w = options.weights;
  const int steps = options.horizon_steps;
  double cost = 0.0;
  for (int j = 1; j <= steps; ++j) {
    const Eigen::Matrix<double, 5, 1>& q = j == steps ? w.terminal : w.state;
    cost += (states[j] - targets[j]).cwiseAbs2().dot(q);
    cost += Eigen::Map<const ControlVector>(controls + 2 * (j - 1)).cwiseAbs2().dot(w.control);
  }
  return cost + w.steering_slack * steering_slack * steering_slack +
         w.acceleration_slack * acceleration_slack * acceleration_slack;
}

NmpcState to_nmpc_state(const StateVector& v) { return {v(0), v(1), v(2), v(3), v(4)}; }

}  // namespace gnep::tracker::nmpc_detail
