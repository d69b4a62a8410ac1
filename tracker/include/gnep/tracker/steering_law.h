// The SiL lateral control law, eq. (21) of the paper:
//   delta = k1 * Phi_e + atan(k2 * l_e / (k3 * v + k4)),  clamped to limits,
// with Phi_e = phi - theta (road heading minus vehicle heading) and
// l_e = u_l - l (lane command minus lane position, both in lane units).
#pragma once

namespace gnep::tracker {

// The paper names k1..k4 "tuning parameters" and gives no values. Ours are
// `identify_lateral --tune 5` (tools/identify_lateral.cpp) for the default
// vehicle (2.75 m wheelbase), 3.2 m lanes and 0.1 s steps:
// - Duration: k2 is the smallest gain (given k1) with which a one-lane step
//   command settles within 5 % of a lane in 5 s at every speed 5-17 m/s
//   (measured 4.9-5.0 s; 90 % at 3.8-3.9 s; no overshoot). Naturalistic
//   passenger-car lane changes take 5-6 s on average (the summary of earlier
//   studies in Toledo and Zohar, "Modeling duration of lane changes",
//   Transportation Research Record no. 1999, 2007; a VTTI naturalistic study
//   for NHTSA, 16 commuters, 7,192 single lane changes: mean 6.28 s, sd 2.0
//   s). 5 s is the brisk end of that.
// - Shape: k1 minimises the residual of the planner's lateral model (7)
//   identified on this tracker: rms 0.0113 lane over the 8 s horizon at
//   k1 = 1.7, within 3 % of that for k1 = 1.6-2.0, 0.0209 at k1 = 0.8 (each
//   k1 with its own k2 for the 5 s).
//   Why: linearised about a lane centre, (20) with this law gives
//     l / u_l = (v c/2) (s + 2v/L) / (s^2 + v (c/2 + k1/L) s + v^2 c / L),
//     c = k2 / (w (k3 v + k4)),
//   whose side-slip zero at -2v/L (a lane step moves the car sideways at
//   once) has no counterpart in (7). At k1 = 2 it cancels a pole at every
//   speed and l follows a first-order lag of rate k2 / (2 w k3); near k1 = 2
//   the response is what (7) with zeta > 1 reproduces, at all speeds.
// - k3 = 1: a normalisation (with k4 << k3 v only k2 / k3 matters).
// - k4 = 0.1 m/s keeps the law finite at standstill and changes the lane gain
//   by < 5 % at 2 m/s, the lowest lane-change speed of (10).
// The previous gains (0.8, 2.5, 1, 1) matched only the 90 % time (2.4 s) of a
// guessed (7); their first 0.4 s after a step moved about twice as far as it.
// Limitation: (20) has no steering dynamics, so a lane step steers at once.
// At 17 m/s the path's lateral acceleration right after the step is 20 m/s^2
// (12.6 m/s^2 over the first 0.1 s), more than tyres give. Gains that settle
// in 5 s put it between 9 m/s^2 (k1 = 0.8) and 31 m/s^2 (k1 = 2.4): a lower
// k1 is gentler at the step and less like (7) (--tune prints both).
struct SteeringGains {
  double k1 = 1.7;   // heading-error gain (rad of steer per rad of heading error)
  double k2 = 3.34;  // lane-error gain (m/s per lane)
  double k3 = 1.0;   // speed scaling in the denominator (dimensionless)
  double k4 = 0.1;   // denominator offset (m/s): keeps the law finite at v = 0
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
double steering_angle(const SteeringLawOptions& options, const SteeringLawInput& input);

// Throws std::invalid_argument naming the field if the options cannot work
// (min > max, or k3 * v + k4 could vanish for v >= 0).
void validate(const SteeringLawOptions& options);

}  // namespace gnep::tracker
