// The SiL lateral control law, eq. (21) of the paper:
//   delta = k1 * Phi_e + atan(k2 * l_e / (k3 * v + k4)),  clamped to limits,
// with Phi_e = phi - theta (road heading minus vehicle heading) and
// l_e = u_l - l (lane command minus lane position, both in lane units).
#pragma once

namespace gnep::tracker {

// The paper names k1..k4 "tuning parameters" and gives no values. These are
// our own tuning for the default vehicle (2.75 m wheelbase) on 3.2 m lanes,
// chosen in closed loop with the model (20) so that the tracker's lane change
// matches what the planner's lateral model (7) assumes (omega_n = 1.5 rad/s,
// zeta = 1: 90 % of a lane in 2.6 s): a one-lane step command reaches 90 % in
// 2.4-2.6 s at 5-17 m/s (3.1 s at 3 m/s) with at most 4 % overshoot. With a
// slower tracker (k1 = 0.4, k2 = 0.6 took 4.7 s) the planner's collision
// constraints hold for its model but not for the car, which then clips the
// vehicle it is passing.
// (Linearised about a lane centre the loop is second order with
//  omega_n^2 = v^2 c / L and 2 zeta omega_n = v (c/2 + k1/L), where
//  c = k2 / (w (k3 v + k4)); with k4 small against k3 v, omega_n grows like
//  sqrt(v) and the lane change takes about as long at every speed.)
struct SteeringGains {
  double k1 = 0.8;  // heading-error gain (rad of steer per rad of heading error)
  double k2 = 2.5;  // lane-error gain (m/s per lane)
  double k3 = 1.0;  // speed scaling in the denominator (dimensionless)
  double k4 = 1.0;  // denominator offset (m/s): keeps the law finite at v = 0
};

// Front road-wheel angle limits (rad). The paper gives none; +-0.5 rad
// (about 29 deg) is our choice, a typical passenger-car lock angle.
struct SteeringLimits {
  double min_rad = -0.5;
  double max_rad = 0.5;
};

struct SteeringLawOptions {
  SteeringGains gains;
  SteeringLimits limits;
};

struct SteeringLawInput {
  double road_heading_rad = 0.0;     // phi
  double vehicle_heading_rad = 0.0;  // theta
  double lane_command = 0.0;         // u_l (lane units)
  double lane_position = 0.0;        // l (lane units)
  double speed_mps = 0.0;            // v
};

// Eq. (21). The heading error is wrapped to [-pi, pi) so that headings that
// differ by a full turn give the same command.
double SteeringAngle(const SteeringLawOptions& options, const SteeringLawInput& input);

// Throws std::invalid_argument naming the field if the options cannot work
// (min > max, or k3 * v + k4 could vanish for v >= 0).
void Validate(const SteeringLawOptions& options);

}  // namespace gnep::tracker
