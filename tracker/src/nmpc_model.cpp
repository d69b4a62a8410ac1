#include "nmpc_model.h"

#include <cmath>

namespace gnep::tracker::nmpc_detail {

SideSlip evaluate_side_slip(double steer) {
  // b = atan(r t), t = tan(delta), r = 1/2:
  //   b'  = r (1 + t^2) / (1 + r^2 t^2)
  //   b'' = 2 r t (1 + t^2) (1 - r^2) / (1 + r^2 t^2)^2
  constexpr double r = 0.5;
  const double t = std::tan(steer);
  const double sec2 = 1.0 + t * t;
  const double denominator = 1.0 + r * r * t * t;
  return {std::atan(r * t), r * sec2 / denominator, 2.0 * r * t * sec2 * (1.0 - r * r) / (denominator * denominator)};
}

KinematicTerms evaluate_kinematic_terms(double heading, double speed, double steer, double rear_length_m,
                                        double lookahead_s) {
  const SideSlip b = evaluate_side_slip(steer);
  const double v = speed;
  const double cb = std::cos(b.value);
  const double sb = std::sin(b.value);
  const double b1 = b.first;
  const double b2 = b.second;
  const double inv_l = 1.0 / rear_length_m;
  const double c = lookahead_s * inv_l;  // chi = psi + b + c v sin(b)

  // Yaw rate F_psi = v sin(b) / L_m, over z = (psi, v, delta).
  const Eigen::Vector3d yaw_gradient(0.0, sb * inv_l, v * cb * b1 * inv_l);
  Eigen::Matrix3d yaw_hessian;
  yaw_hessian << 0.0, 0.0, 0.0,   //
      0.0, 0.0, cb * b1 * inv_l,  //
      0.0, cb * b1 * inv_l, v * (-sb * b1 * b1 + cb * b2) * inv_l;

  // Direction of travel chi and its derivatives.
  const double chi = heading + b.value + c * v * sb;
  const Eigen::Vector3d dchi(1.0, c * sb, b1 * (1.0 + c * v * cb));
  Eigen::Matrix3d ddchi;
  ddchi << 0.0, 0.0, 0.0,     //
      0.0, 0.0, c * cb * b1,  //
      0.0, c * cb * b1, b2 * (1.0 + c * v * cb) - c * v * sb * b1 * b1;

  // F_x = v cos(chi), F_y = v sin(chi): with e_v = dv/dz,
  //   grad F_x = cos(chi) e_v - v sin(chi) dchi
  //   hess F_x = -sin(chi) (e_v dchi^T + dchi e_v^T) - v cos(chi) dchi dchi^T
  //              - v sin(chi) ddchi
  // and F_y likewise with (cos, sin) -> (sin, -cos).
  const double cc = std::cos(chi);
  const double sc = std::sin(chi);
  const Eigen::Vector3d e_v(0.0, 1.0, 0.0);
  const Eigen::Matrix3d cross = e_v * dchi.transpose() + dchi * e_v.transpose();
  const Eigen::Matrix3d outer = dchi * dchi.transpose();

  KinematicTerms k;
  k.value << v * cc, v * sc, v * sb * inv_l;
  k.jacobian.row(0) = (cc * e_v - v * sc * dchi).transpose();
  k.jacobian.row(1) = (sc * e_v + v * cc * dchi).transpose();
  k.jacobian.row(2) = yaw_gradient.transpose();
  k.hessian[0] = -sc * cross - v * cc * outer - v * sc * ddchi;
  k.hessian[1] = cc * cross - v * sc * outer + v * cc * ddchi;
  k.hessian[2] = yaw_hessian;
  return k;
}

StateVector euler_step(const StateVector& state, const ControlVector& control, double rear_length_m, double lookahead_s,
                       double dt_s) {
  const KinematicTerms k =
      evaluate_kinematic_terms(state(kHeading), state(kSpeed), state(kSteer), rear_length_m, lookahead_s);
  StateVector derivative;
  derivative << k.value, control(kAcceleration), control(kSteerRate);
  return state + dt_s * derivative;
}

}  // namespace gnep::tracker::nmpc_detail
