// The planner's linear vehicle model (8) and its zero-order-hold
// discretisation.
//
// State x = [s, v, a, l, l_dot]: longitudinal position (m), speed (m/s),
// realised acceleration (m/s^2), lane position (lane units, 0 = centre of the
// right lane, 1 = centre of the left lane) and lane rate (lane units/s).
// Control u = [u_a, u_l]: acceleration command (m/s^2) and lane command
// (lane number). Longitudinal and lateral motion are decoupled.
#pragma once

#include <Eigen/Dense>

namespace gnep::planner {

inline constexpr int kStateDim = 5;
inline constexpr int kControlDim = 2;

// Indices into the state and control vectors.
enum StateIndex { kS = 0, kV = 1, kA = 2, kL = 3, kLdot = 4 };
enum ControlIndex { kUa = 0, kUl = 1 };

using State = Eigen::Matrix<double, kStateDim, 1>;
using Control = Eigen::Matrix<double, kControlDim, 1>;
using StateMatrix = Eigen::Matrix<double, kStateDim, kStateDim>;
using InputMatrix = Eigen::Matrix<double, kStateDim, kControlDim>;

// Parameters of (6)-(7). The paper gives none of their values.
struct ModelParams {
  // tau in (6): lumped powertrain lag. 0.5 s is our choice, a typical value
  // for the first-order lag of passenger-car acceleration tracking (0.3-0.6 s).
  double tau_s = 0.5;
  // K_l in (7). Must be 1 so that the lane position settles on the commanded
  // lane number (steady state of (7) is l = K_l u_l).
  double lateral_gain = 1.0;
  // omega_n in (7): our choice. With zeta = 1 the lane position covers 90 % of
  // a lane change in about 2.6 s, inside the usual few-second duration of a
  // passenger-car lane change.
  double omega_n_radps = 1.5;
  // zeta in (7): our choice. Critical damping: no overshoot of the target lane,
  // which keeps (9) meaningful (the vehicle settles from one side).
  double zeta = 1.0;
};

struct LinearModel {
  StateMatrix A = StateMatrix::Zero();
  InputMatrix B = InputMatrix::Zero();
};

// The continuous-time model (8): x_dot = A x + B u.
LinearModel continuous_model(const ModelParams& params);

// Exact zero-order-hold discretisation x_{k+1} = A x_k + B u_k for a sampling
// time dt_s, via the matrix exponential of the augmented matrix [A B; 0 0].
LinearModel discretize_zoh(const ModelParams& params, double dt_s);

// "Ideal plant": propagates a state over dt_s under commands held constant,
// with the continuous model (8) (exact, no integration error). Stands in for
// the tracker in the closed loop until the tracker exists.
State propagate_ideal(const ModelParams& params, const State& x, double u_a,
                      double u_l, double dt_s);

}  // namespace gnep::planner
