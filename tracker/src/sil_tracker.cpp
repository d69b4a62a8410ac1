#include "gnep/tracker/sil_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gnep::tracker {
namespace {

const SilTrackerOptions& validated(const SilTrackerOptions& options) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("SilTrackerOptions." + what);
  };
  require(options.model.wheelbase_m > 0.0, "model.wheelbase_m: expected > 0");
  require(options.model.tau_s > 0.0, "model.tau_s: expected > 0");
  require(options.lane_width_m > 0.0, "lane_width_m: expected > 0");
  require(options.substeps >= 1, "substeps: expected >= 1");
  validate(options.steering);
  return options;
}

}  // namespace

Eigen::Matrix<double, 5, 5> default_noise_covariance() {
  Eigen::Matrix<double, 5, 1> std_dev;
  std_dev << 0.01, 0.01, 0.01, 0.02, 0.001;
  return std_dev.cwiseAbs2().asDiagonal();
}

RoadGeometry RoadGeometry::from_lateral_offset(double road_heading_rad, double offset_m, double lane_width_m) {
  return {road_heading_rad, offset_m / lane_width_m};
}

RoadGeometry RoadGeometry::on_straight_road(const StraightRoad& road, const VehicleState& state) {
  return {road.heading_rad(), road.to_road({state.x, state.y}).l_lanes};
}

SilTracker::SilTracker(const SilTrackerOptions& options, const VehicleState& initial_state, std::uint64_t seed)
    : options_(validated(options)), state_(initial_state), noise_(options.noise_covariance, seed) {}

void SilTracker::step(const TrackerCommands& commands, const RoadGeometry& road, double dt_s) {
  if (!(dt_s > 0.0)) throw std::invalid_argument("SilTracker::step: expected dt_s > 0");
  const double sub_dt = dt_s / options_.substeps;
  const double normal_x = -std::sin(road.road_heading_rad);
  const double normal_y = std::cos(road.road_heading_rad);
  const double x0 = state_.x;
  const double y0 = state_.y;

  for (int i = 0; i < options_.substeps; ++i) {
    const double lateral_shift_m = (state_.x - x0) * normal_x + (state_.y - y0) * normal_y;
    SteeringLawInput law;
    law.road_heading_rad = road.road_heading_rad;
    law.vehicle_heading_rad = state_.theta;
    law.lane_command = commands.lane_command;
    law.lane_position = road.lane_position + lateral_shift_m / options_.lane_width_m;
    law.speed_mps = state_.v;
    steering_angle_ = tracker::steering_angle(options_.steering, law);
    state_ = rk4_step(options_.model, state_, {commands.acceleration_command, steering_angle_}, sub_dt);
  }
  if (!noise_.is_zero()) {
    state_ = VehicleState::from_vector(state_.to_vector() + noise_.sample());
    // Nothing reverses in these scenarios; noise at standstill must not make
    // a vehicle creep backwards.
    state_.v = std::max(0.0, state_.v);
  }
}

}  // namespace gnep::tracker
