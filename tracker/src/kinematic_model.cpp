#include "gnep/tracker/kinematic_model.h"

#include <cmath>

namespace gnep::tracker {

double side_slip_angle(double steering_angle) {
  // L_m / (L_p + L_m) = 1/2 for L_m = L_p.
  return std::atan(0.5 * std::tan(steering_angle));
}

VehicleState::Vector state_derivative(const KinematicModelParams& params, const VehicleState::Vector& state,
                                      const ModelInput& input) {
  const double v = state(2);
  const double a = state(3);
  const double theta = state(4);
  const double beta = side_slip_angle(input.steering_angle);
  const double rear_length_m = 0.5 * params.wheelbase_m;  // L_m
  VehicleState::Vector derivative;
  derivative << v * std::cos(theta + beta),             // (20a)
      v * std::sin(theta + beta),                       // (20b)
      a,                                                // (20c)
      (input.acceleration_command - a) / params.tau_s,  // (20d)
      v / rear_length_m * std::sin(beta);               // (20e)
  return derivative;
}

VehicleState rk4_step(const KinematicModelParams& params, const VehicleState& state, const ModelInput& input,
                      double dt_s) {
  const VehicleState::Vector x = state.to_vector();
  const VehicleState::Vector k1 = state_derivative(params, x, input);
  const VehicleState::Vector k2 = state_derivative(params, x + 0.5 * dt_s * k1, input);
  const VehicleState::Vector k3 = state_derivative(params, x + 0.5 * dt_s * k2, input);
  const VehicleState::Vector k4 = state_derivative(params, x + dt_s * k3, input);
  return VehicleState::from_vector(x + dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
}

}  // namespace gnep::tracker
