// The NMPC's prediction model (18b): the kinematic bicycle referenced at the
// centre of gravity (the same geometry as the SiL model (20), without the
// powertrain lag), Euler-discretised, with the first and second derivatives
// the Ipopt problem needs. Internal to the tracker library.
//
//   state  X = [x, y, psi, v, delta]   (position, heading, speed, steer)
//   input  u = [a, omega]              (acceleration, steering rate)
//   X+ = X + dt * F(X, u),
//   F = [v cos(chi), v sin(chi), v sin(b) / L_m, a, omega],
//   b = atan(tan(delta) / 2)  (L_m = L_p = L / 2),
//   chi = psi + b + h * v sin(b) / L_m   (direction of travel).
//
// With h = 0 this is plain explicit Euler. Our "minor modification" (the
// paper's words; it does not say which) is h = dt / 2: the position moves
// along the direction of travel at the middle of the step rather than at
// its start. Plain Euler at dt = 0.5 s predicts the effect of a steering
// change on position one step late, which in closed loop makes the car cut
// the corners of a lane change; the midpoint direction is exact on a circle
// of constant speed and costs nothing in problem size.
#pragma once

#include <array>

#include <Eigen/Core>

namespace gnep::tracker::nmpc_detail {

using StateVector = Eigen::Matrix<double, 5, 1>;
using ControlVector = Eigen::Vector2d;

enum StateIndex { kX = 0, kY = 1, kHeading = 2, kSpeed = 3, kSteer = 4 };
enum ControlIndex { kAcceleration = 0, kSteerRate = 1 };

// The nonlinear part of F: its first three components, which depend on
// z = (psi, v, delta) only. lookahead_s is h above.
struct KinematicTerms {
  Eigen::Vector3d value;                   // [F_x, F_y, F_psi]
  Eigen::Matrix3d jacobian;                // d value_r / d z_c
  std::array<Eigen::Matrix3d, 3> hessian;  // d^2 value_r / d z d z, per r
};

KinematicTerms evaluate_kinematic_terms(double heading, double speed, double steer, double rear_length_m,
                                        double lookahead_s);

// The side-slip angle b(delta) and its first two derivatives.
struct SideSlip {
  double value;
  double first;
  double second;
};
SideSlip evaluate_side_slip(double steer);

// One step of length dt_s of the model above.
StateVector euler_step(const StateVector& state, const ControlVector& control, double rear_length_m, double lookahead_s,
                       double dt_s);

}  // namespace gnep::tracker::nmpc_detail
