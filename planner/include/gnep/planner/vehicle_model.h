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

#include "gnep/core/vehicle_defaults.h"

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
  // tau in (6): lumped powertrain lag; its default and why in
  // gnep/core/vehicle_defaults.h (shared with the tracked plant (20d)).
  double tau_s = core::kDefaultPowertrainLag_s;
  // omega_n, zeta and K_l of (7) are identified from our own plant, the SiL
  // tracker (gnep/tracker/steering_law.h), by tools/identify_lateral: lane-command
  // steps 0 <-> 1 (also reversals of changes still under way, as (9) allows)
  // at 5, 8, 11, 14, 17 m/s, noise seeds 1-4, 120 s each; (7) re-initialised
  // at every observed (l, l_dot) as the planner does, minimising the mean
  // squared error of its prediction of l at every 0.4 s grid point of the
  // 8 s horizon. Residual: rms 0.0113 lane over the horizon (p99 0.033,
  // max 0.057); one step of 0.4 s: p99 0.018 lane, max 0.035. One set fits
  // all speeds: a separate fit per speed lowers the horizon rms by at most
  // 0.0054 lane (at 5 m/s) and by <= 0.0018 lane from 8 m/s up.
  //
  // K_l: must be 1, so that l settles on the commanded lane number (the
  // steady state of (7) is l = K_l u_l); fitted freely it comes out
  // 1.0006 +- 0.0009 over the seeds, indistinguishable from 1.
  double lateral_gain = 1.0;
  // omega_n and zeta: the fit. zeta > 1 (poles at -0.61 and -33 /s): the
  // tracker's lane change is nearly a first-order lag (time constant 1.65 s)
  // and never overshoots, which keeps (9) meaningful. The fit is flat along
  // that slow pole, so omega_n and zeta are not individually sharp; what the
  // residual pins down is the response.
  double omega_n_radps = 4.48;
  double zeta = 3.77;
};

struct LinearModel {
  StateMatrix A = StateMatrix::Zero();
  InputMatrix B = InputMatrix::Zero();
};

// The continuous-time model (8): x_dot = A x + B u.
LinearModel continuous_model(const ModelParams& params);

// Exact zero-order-hold discretisation x_{k+1} = A x_k + B u_k for a sampling
// time dt_s, via the matrix exponential of the augmented matrix [A B; 0 0].
// The last few results are kept per thread (the same ones are asked for over
// and over); a repeat returns the identical matrices.
LinearModel discretize_zoh(const ModelParams& params, double dt_s);

// "Ideal plant": propagates a state over dt_s under commands held constant,
// with the continuous model (8) (exact, no integration error). The plant of
// `run --plant ideal`: the closed loop without the tracker's error, which
// isolates the planner's own behaviour from plan following.
State propagate_ideal(const ModelParams& params, const State& x, double u_a, double u_l, double dt_s);

}  // namespace gnep::planner
