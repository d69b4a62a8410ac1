// The SiL vehicle model of the paper's Appendix A, eqs. (20a)-(20e):
// a kinematic bicycle referenced at the centre of gravity, with a first-order
// lag between commanded and realised acceleration, integrated by RK4.
#pragma once

#include <Eigen/Core>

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
  // Wheelbase L (m). Default: Mazda CX-7, the paper's ViL car (2.75 m,
  // manufacturer's specification). The paper splits it L_m = L_p = L/2.
  double wheelbase_m = 2.75;
  // Powertrain lag tau of (6)/(20d) (s). The paper gives no value; 0.5 s is our
  // choice. Keep it equal to the planner's tau so that the planner's model (8)
  // and the tracked vehicle agree except for noise and the lateral model.
  double tau_s = 0.5;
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
