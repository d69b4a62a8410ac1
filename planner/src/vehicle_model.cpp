#include "gnep/planner/vehicle_model.h"

#include <unsupported/Eigen/MatrixFunctions>

namespace gnep::planner {

LinearModel continuous_model(const ModelParams& p) {
  const double wn2 = p.omega_n_radps * p.omega_n_radps;
  LinearModel m;
  m.A(kS, kV) = 1.0;
  m.A(kV, kA) = 1.0;
  m.A(kA, kA) = -1.0 / p.tau_s;
  m.A(kL, kLdot) = 1.0;
  m.A(kLdot, kL) = -wn2;
  m.A(kLdot, kLdot) = -2.0 * p.zeta * p.omega_n_radps;
  m.B(kA, kUa) = 1.0 / p.tau_s;
  m.B(kLdot, kUl) = p.lateral_gain * wn2;
  return m;
}

LinearModel discretize_zoh(const ModelParams& params, double dt_s) {
  // exp([A B; 0 0] dt) = [Ad Bd; 0 I]: exact for inputs held over the step.
  constexpr int n = kStateDim + kControlDim;
  const LinearModel c = continuous_model(params);
  Eigen::Matrix<double, n, n> aug = Eigen::Matrix<double, n, n>::Zero();
  aug.topLeftCorner<kStateDim, kStateDim>() = c.A * dt_s;
  aug.topRightCorner<kStateDim, kControlDim>() = c.B * dt_s;
  const Eigen::Matrix<double, n, n> e = aug.exp();
  LinearModel d;
  d.A = e.topLeftCorner<kStateDim, kStateDim>();
  d.B = e.topRightCorner<kStateDim, kControlDim>();
  return d;
}

State propagate_ideal(const ModelParams& params, const State& x, double u_a,
                      double u_l, double dt_s) {
  const LinearModel d = discretize_zoh(params, dt_s);
  return d.A * x + d.B * Control(u_a, u_l);
}

}  // namespace gnep::planner
