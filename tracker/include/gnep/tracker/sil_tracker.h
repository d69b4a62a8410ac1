// The SiL low-level tracker of the paper's Appendix A: one object per
// simulated vehicle. Each step() applies the planner's commands (u_a, u_l)
// for one simulator step: the steering law (21) closes the lateral loop, the
// model (20) is integrated by RK4 in sub-steps, and Gaussian process noise is
// added once per step (X_{k+1} = f_k(X_k, U_k) + W).
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "gnep/core/lane_width.h"
#include "gnep/tracker/gaussian_noise.h"
#include "gnep/tracker/kinematic_model.h"
#include "gnep/tracker/road_frame.h"
#include "gnep/tracker/steering_law.h"

namespace gnep::tracker {

// Covariance of W per step() call (the paper gives no value). Our choice:
// standard deviations 0.01 m (x, y), 0.01 m/s (v), 0.02 m/s^2 (a) and
// 0.001 rad (theta) per 0.1 s step -- small against the planner's safety
// margins, large enough that the planner never sees an exact model.
Eigen::Matrix<double, 5, 5> default_noise_covariance();

struct SilTrackerOptions {
  KinematicModelParams model;
  SteeringLawOptions steering;
  // Converts lateral displacement (m) to lane units inside a step. Default:
  // SUMO's default lane width, 3.2 m. Must match the road cosim builds.
  double lane_width_m = core::kDefaultLaneWidth_m;
  // RK4 sub-steps per step(). 10 gives 10 ms sub-steps at SUMO's 0.1 s step,
  // where the RK4 error is far below the noise (our choice). The steering law
  // is re-evaluated at every sub-step, as a low-level controller running
  // faster than the simulator would be.
  int substeps = 10;
  // Covariance of W, added once per step() call, in the state order
  // [x, y, v, a, theta]. Set to zero for a noise-free tracker.
  Eigen::Matrix<double, 5, 5> noise_covariance = default_noise_covariance();
};

// The planner's commands for this step.
struct TrackerCommands {
  double acceleration_command = 0.0;  // u_a (m/s^2)
  double lane_command = 0.0;          // u_l (lane units: 0 right, 1 left)
};

// Where the vehicle is with respect to the road at the start of the step.
struct RoadGeometry {
  double road_heading_rad = 0.0;  // phi: direction of travel of the lane
  double lane_position = 0.0;     // l (lane units)

  // From a lateral offset (m, positive left) from the right lane's centre.
  static RoadGeometry from_lateral_offset(double road_heading_rad, double offset_m, double lane_width_m);
  // For a vehicle on a straight road.
  static RoadGeometry on_straight_road(const StraightRoad& road, const VehicleState& state);
};

class SilTracker {
 public:
  // Throws std::invalid_argument naming the bad option.
  SilTracker(const SilTrackerOptions& options, const VehicleState& initial_state, std::uint64_t seed);

  // Advances the vehicle by dt_s (> 0) under the commands. Within the step,
  // the lane position is propagated from road.lane_position by projecting the
  // vehicle's displacement on the road normal (exact on a straight road).
  void step(const TrackerCommands& commands, const RoadGeometry& road, double dt_s);

  const VehicleState& state() const { return state_; }
  double x() const { return state_.x; }
  double y() const { return state_.y; }
  double speed() const { return state_.v; }
  double acceleration() const { return state_.a; }
  double heading() const { return state_.theta; }
  // u_delta applied in the last sub-step of the last step() (rad).
  double steering_angle() const { return steering_angle_; }

  // Places the vehicle (e.g. at the start of a scenario); keeps the noise
  // stream where it is.
  void set_state(const VehicleState& state) { state_ = state; }
  const SilTrackerOptions& options() const { return options_; }

 private:
  SilTrackerOptions options_;
  VehicleState state_;
  GaussianNoise<5> noise_;
  double steering_angle_ = 0.0;
};

}  // namespace gnep::tracker
