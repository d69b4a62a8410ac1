// The SiL vehicle model of the paper's Appendix A, eqs. (20a)-(20e):
// a kinematic bicycle referenced at the centre of gravity, with a first-order
// lag between commanded and realised acceleration, integrated by RK4.
#pragma once

#include <Eigen/Core>

#include "gnep/core/vehicle_defaults.h"

namespace gnep::tracker {

// State X = [x, y, v, a, theta] of (20). (x, y) is the centre of gravity in
// the Cartesian world frame (m), theta the vehicle heading (rad, counter-
// clockwise from +x), v the speed (m/s), a the realised acceleration (m/s^2).
struct VehicleState {
  double x = 0.0;
  double y = 0.0;
  double v = 0.0;
  double a = 0.0;
  double theta = 0.0;

  using Vector = Eigen::Matrix<double, 5, 1>;
  Vector to_vector() const { return Vector(x, y, v, a, theta); }
  static VehicleState from_vector(const Vector& s) { return {s(0), s(1), s(2), s(3), s(4)}; }
};

// Controls U = [u_a, u_delta] of (20): acceleration command (m/s^2) and
// front road-wheel steering angle (rad, positive = left).
struct ModelInput {
  double acceleration_command = 0.0;
  double steering_angle = 0.0;
};

struct KinematicModelParams {
  // Wheelbase L (m) and powertrain lag tau of (20d) (s): the defaults and
  // their sources are in gnep/core/vehicle_defaults.h, shared with the
  // planner's model (6) and the NMPC.
  double wheelbase_m = core::kDefaultWheelbase_m;
  double tau_s = core::kDefaultPowertrainLag_s;
};

// Side-slip angle at the centre of gravity, beta = atan(L_m / (L_p + L_m) *
// tan(u_delta)) with L_m = L_p (the paper's choice).
double side_slip_angle(double steering_angle);

// dX/dt = f(X, U), eqs. (20a)-(20e).
VehicleState::Vector state_derivative(const KinematicModelParams& params, const VehicleState::Vector& state,
                                      const ModelInput& input);

// One classical fourth-order Runge-Kutta step of length dt_s with the input
// held constant over the step.
VehicleState rk4_step(const KinematicModelParams& params, const VehicleState& state, const ModelInput& input,
                      double dt_s);

}  // namespace gnep::tracker
