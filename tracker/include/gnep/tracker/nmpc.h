// The car-side NMPC of the paper's eq. (18) (section III-D-2): tracks the
// reference poses of the trajectory generator with an Euler-discretised
// kinematic bicycle, solved by Ipopt with exact first and second derivatives
// and warm-started from the previous solution.
//
//   min  sum_{i<T} |X_i - X_i^ref|_Q^2 + |u_i|_R^2 + |X_T - X_T^ref|_QT^2
//        + q_eps_a eps_a^2 + q_eps_theta eps_theta^2                  (18a)
//   s.t. X_{i+1} = f(X_i, u_i)                                        (18b)
//        theta_i in [theta_min - eps_theta, theta_max + eps_theta]     (18c)
//        a_i in [a_min - eps_a, a_max + eps_a]                         (18d)
//        delta_i in [delta_min, delta_max]                             (18e)
//        eps_theta, eps_a >= 0                                         (18f)
//
// The paper's notation is kept in the comments: X = [x, y, phi, v, theta],
// with phi the heading and theta the steering angle; u = [a, delta] with
// delta the steering RATE. In code the names say what they are.
//
// The paper used ACADO; Ipopt (Debian's, with MUMPS) is what is available
// here. Ipopt stays out of this header.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gnep/tracker/trajectory_generator.h"

namespace gnep::tracker {

struct NmpcState {
  double x = 0.0;
  double y = 0.0;
  double heading_rad = 0.0;   // phi in (18)
  double speed_mps = 0.0;     // v
  double steering_rad = 0.0;  // theta in (18): front road-wheel angle
};

struct NmpcControl {
  double acceleration_mps2 = 0.0;    // a
  double steering_rate_radps = 0.0;  // delta in (18)
};

// Weights are diagonals, in the order [x, y, heading, speed, steering] for
// states and [acceleration, steering rate] for controls. The paper gives no
// values; these are our own tuning, in closed loop with the SiL model (20)
// as the car (see tests/tracker/test_nmpc.cpp): position errors dominate,
// heading keeps the car parallel to the path, the small steering weight pulls
// the wheel back to centre, and the steering-rate weight keeps the wheel from
// snapping.
struct NmpcWeights {
  Eigen::Matrix<double, 5, 1> state =
      (Eigen::Matrix<double, 5, 1>() << 5.0, 5.0, 10.0, 1.0, 1.0).finished();
  Eigen::Vector2d control = Eigen::Vector2d(1.0, 10.0);
  // Terminal weight Q_T: 5 x Q, so the end of the horizon matters more than
  // any single stage (our choice).
  Eigen::Matrix<double, 5, 1> terminal =
      (Eigen::Matrix<double, 5, 1>() << 25.0, 25.0, 50.0, 5.0, 5.0).finished();
  // Slack weights q_eps_theta, q_eps_a on the squared slacks. Large, so that
  // the soft bounds hold unless the problem is otherwise infeasible (our
  // choice: 1e4 makes a 0.01 rad violation cost as much as a 1 m error).
  double steering_slack = 1e4;
  double acceleration_slack = 1e4;
};

struct NmpcLimits {
  // theta_min/max (18c): road-wheel angle (rad). Same as the SiL steering
  // limits, +-0.5 rad (our choice; the paper gives none).
  double steering_min_rad = -0.5;
  double steering_max_rad = 0.5;
  // a_min/max (18d) (m/s^2). Our choice: comfortable braking and the
  // acceleration a mid-size SUV manages at these speeds.
  double acceleration_min_mps2 = -3.0;
  double acceleration_max_mps2 = 2.0;
  // delta_min/max (18e): road-wheel steering rate (rad/s). Our choice:
  // 0.5 rad/s, about 8 rad/s at the steering wheel with a 16:1 rack, within
  // what a steering robot delivers.
  double steering_rate_min_radps = -0.5;
  double steering_rate_max_radps = 0.5;
};

struct NmpcSolverOptions {
  int max_iterations = 100;
  // Ipopt's tol (its default is 1e-8; 1e-6 is ample for tracking).
  double tolerance = 1e-6;
  // Ipopt's max_cpu_time (s): a bound on one solve, well above the 20 ms p99
  // target so that a hard problem fails visibly instead of hanging the car.
  double max_cpu_time_s = 0.2;
  // Also pass the previous multipliers to Ipopt (warm_start_init_point,
  // with small bound pushes and mu_init = 1e-4), not only the shifted primal
  // point. Our choice: on (see mu_strategy).
  bool warm_start_multipliers = true;
  // Ipopt's barrier update. "adaptive" (ours) with the multiplier warm start
  // needs 1-2 iterations per solve in the closed-loop lane change, against
  // 7 for Ipopt's default "monotone", which restarts the barrier at mu_init
  // however good the start is.
  std::string mu_strategy = "adaptive";
  std::string linear_solver = "mumps";  // what Debian's Ipopt is built with
  // MUMPS workspace beyond its own estimate (%). Ipopt's default, 1000,
  // allocates (and page-faults in) 11x the estimate at every solve; 10 cut
  // the solve time by about a quarter on this problem. If MUMPS runs short,
  // Ipopt raises it and refactorises by itself.
  int mumps_mem_percent = 10;
  int print_level = 0;
  // Any further Ipopt options, applied after the above (but before the
  // warm-start options, which Solve sets each time).
  std::map<std::string, std::string> ipopt_string_options;
  std::map<std::string, double> ipopt_numeric_options;
  std::map<std::string, int> ipopt_integer_options;
};

struct NmpcOptions {
  // Step and horizon: 0.5 s and 11 steps, from the paper.
  double step_s = 0.5;
  int horizon_steps = 11;
  // Wheelbase (m), L_m = L_p = L / 2: the Mazda CX-7's 2.75 m, as the SiL
  // model.
  double wheelbase_m = 2.75;
  // The paper's "Euler discretized kinematic bicycle model with some minor
  // modifications": true (our default) moves the position along the
  // direction of travel at the middle of each step, false is plain explicit
  // Euler. Plain Euler at 0.5 s sees a steering change reach the position a
  // step late and cuts the corners of a lane change: 0.35 m peak
  // cross-track in test_nmpc.cpp's lane change, against 0.22 m (with 0.03
  // lane overshoot) for the midpoint direction.
  bool direction_at_midpoint = true;
  NmpcWeights weights;
  NmpcLimits limits;
  NmpcSolverOptions solver;
};

struct NmpcSolution {
  // Ipopt reported an optimal (or acceptable) point.
  bool converged = false;
  int ipopt_status = 0;  // Ipopt::ApplicationReturnStatus
  int iterations = 0;
  double solve_time_s = 0.0;  // wall time of the Ipopt call
  double cost = 0.0;
  std::vector<NmpcState> states;      // X_0 .. X_T (X_0 = the given state)
  std::vector<NmpcControl> controls;  // u_0 .. u_{T-1}
  double steering_slack = 0.0;
  double acceleration_slack = 0.0;
};

// Throws std::invalid_argument naming the bad field.
void Validate(const NmpcOptions& options);

class Nmpc {
 public:
  explicit Nmpc(const NmpcOptions& options = {});
  ~Nmpc();
  Nmpc(const Nmpc&) = delete;
  Nmpc& operator=(const Nmpc&) = delete;

  // Solves (18) from `state` towards `reference` (horizon_steps + 1 poses,
  // pose i at time i * step_s from now; pose 0 is not penalised since X_0 is
  // fixed). The reference headings are unwrapped to be continuous from the
  // current heading. The initial guess is the previous solution shifted by
  // elapsed_s (the time since the previous Solve, typically the control
  // period) and rolled out from `state`; the first call, or a call after
  // ResetWarmStart(), starts from zero controls.
  const NmpcSolution& Solve(const NmpcState& state, const std::vector<ReferencePose>& reference,
                            double elapsed_s);

  void ResetWarmStart();
  const NmpcSolution& solution() const;
  const NmpcOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gnep::tracker
