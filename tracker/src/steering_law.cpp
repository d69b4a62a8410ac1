#include "gnep/tracker/steering_law.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gnep/tracker/road_frame.h"

namespace gnep::tracker {

double steering_angle(const SteeringLawOptions& options, const SteeringLawInput& input) {
  const SteeringGains& k = options.gains;
  const double heading_error = wrap_angle(input.road_heading_rad - input.vehicle_heading_rad);
  const double lane_error = input.lane_command - input.lane_position;
  // Vehicles do not reverse here; a negative speed from noise near standstill
  // must not flip the sign of the lateral term.
  const double speed = std::max(0.0, input.speed_mps);
  const double delta = k.k1 * heading_error + std::atan(k.k2 * lane_error / (k.k3 * speed + k.k4));
  return std::clamp(delta, options.limits.min_rad, options.limits.max_rad);
}

void validate(const SteeringLawOptions& options) {
  if (!(options.limits.min_rad < options.limits.max_rad)) {
    throw std::invalid_argument("SteeringLawOptions.limits: expected min_rad < max_rad");
  }
  if (!(options.gains.k3 >= 0.0) || !(options.gains.k4 > 0.0)) {
    throw std::invalid_argument("SteeringLawOptions.gains: expected k3 >= 0 and k4 > 0 so that k3 * v + k4 > 0");
  }
}

}  // namespace gnep::tracker
