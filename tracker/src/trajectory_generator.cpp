#include "gnep/tracker/trajectory_generator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gnep::tracker {
namespace {

// Below this lateral distance (m) the path is a straight line.
constexpr double kStraightToleranceM = 1e-9;

void validate(const TrajectoryGeneratorOptions& options) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("TrajectoryGeneratorOptions.") + what);
  };
  require(options.corner_radius_m > 0.0, "corner_radius_m: expected > 0");
  require(options.min_transition_length_m > 0.0, "min_transition_length_m: expected > 0");
  require(options.sample_step_s > 0.0, "sample_step_s: expected > 0");
  require(options.sample_count >= 1, "sample_count: expected >= 1");
}

}  // namespace

LaneChangePath::LaneChangePath(core::RoadPose start, core::RoadPose end, double lane_width_m,
                               const TrajectoryGeneratorOptions& options)
    : start_(start), end_lane_(end.l_lanes), lane_width_m_(lane_width_m) {
  validate(options);
  if (!(lane_width_m > 0.0)) throw std::invalid_argument("LaneChangePath: lane_width_m must be > 0");
  length_along_m_ = std::max(end.s_m - start.s_m, options.min_transition_length_m);
  const double lateral_m = (end.l_lanes - start.l_lanes) * lane_width_m;
  side_ = lateral_m < 0.0 ? -1.0 : 1.0;
  offset_m_ = std::abs(lateral_m);
  if (offset_m_ < kStraightToleranceM) {
    straight_m_ = length_along_m_;
    return;
  }
  const double d = length_along_m_;
  const double h = offset_m_;
  // Largest radius that fits: two arcs and no straight part.
  const double fitting_radius = (d * d + h * h) / (4.0 * h);
  radius_m_ = std::min(options.corner_radius_m, fitting_radius);
  // Arcs of angle gamma and a straight part of length m must cover (d, h):
  //   d = 2 R sin(gamma) + m cos(gamma),  h = 2 R (1 - cos(gamma)) + m sin(gamma).
  // Eliminating m: d sin(gamma) + (2R - h) cos(gamma) = 2R.
  const double r2 = 2.0 * radius_m_;
  const double amplitude = std::hypot(d, r2 - h);
  const double phase = std::atan2(r2 - h, d);
  turn_rad_ = std::asin(std::min(1.0, r2 / amplitude)) - phase;
  arc_m_ = radius_m_ * turn_rad_;
  straight_m_ = std::max(0.0, (h - r2 * (1.0 - std::cos(turn_rad_))) / std::sin(turn_rad_));
}

PathPose LaneChangePath::from_local(double along_m, double left_m, double heading_rad) const {
  return {{start_.s_m + along_m, start_.l_lanes + side_ * left_m / lane_width_m_}, side_ * heading_rad};
}

PathPose LaneChangePath::at(double arc_m) const {
  const double r = radius_m_;
  const double g = turn_rad_;
  if (arc_m <= 0.0 || offset_m_ < kStraightToleranceM) return from_local(arc_m, 0.0, 0.0);
  if (arc_m <= arc_m_) {  // first arc, turning towards the target lane
    const double angle = arc_m / r;
    return from_local(r * std::sin(angle), r * (1.0 - std::cos(angle)), angle);
  }
  if (arc_m <= arc_m_ + straight_m_) {  // the straight connecting line
    const double along_line = arc_m - arc_m_;
    return from_local(r * std::sin(g) + along_line * std::cos(g), r * (1.0 - std::cos(g)) + along_line * std::sin(g),
                      g);
  }
  if (arc_m <= length_m()) {  // second arc, turning back to the road direction
    const double heading = g - (arc_m - arc_m_ - straight_m_) / r;
    return from_local(length_along_m_ - r * std::sin(heading), offset_m_ - r * (1.0 - std::cos(heading)), heading);
  }
  return from_local(length_along_m_ + (arc_m - length_m()), offset_m_, 0.0);
}

double LaneChangePath::arc_length_at(double s_m) const {
  const double along = s_m - start_.s_m;
  if (along <= 0.0 || offset_m_ < kStraightToleranceM) return along;
  const double r = radius_m_;
  const double g = turn_rad_;
  const double first_arc_end = r * std::sin(g);
  const double line_end = length_along_m_ - r * std::sin(g);
  if (along <= first_arc_end) return r * std::asin(along / r);
  if (along <= line_end) return arc_m_ + (along - first_arc_end) / std::cos(g);
  if (along <= length_along_m_) {
    const double heading = std::asin((length_along_m_ - along) / r);
    return arc_m_ + straight_m_ + r * (g - heading);
  }
  return length_m() + (along - length_along_m_);
}

std::vector<ReferencePose> sample_reference(const TrajectoryGeneratorOptions& options, const StraightRoad& road,
                                            const LaneChangePath& path, double start_arc_m, const LanePlan& plan,
                                            double plan_age_s, const std::optional<ReachableSpeed>& reachable) {
  validate(options);
  validate(plan);
  if (reachable && !(reachable->min_acceleration_mps2 <= 0.0 && reachable->max_acceleration_mps2 >= 0.0 &&
                     std::isfinite(reachable->start_speed_mps))) {
    throw std::invalid_argument(
        "sample_reference: reachable: expected min_acceleration_mps2 <= 0 <= "
        "max_acceleration_mps2 and a finite start_speed_mps");
  }
  std::vector<ReferencePose> samples;
  samples.reserve(options.sample_count);
  const double dt = options.sample_step_s;
  double arc_m = start_arc_m;
  double previous_speed = planned_speed_at(plan, plan_age_s);
  for (int i = 0; i < options.sample_count; ++i) {
    double speed = planned_speed_at(plan, plan_age_s + i * dt);
    if (reachable) {
      speed = i == 0 ? reachable->start_speed_mps
                     : std::clamp(speed, previous_speed + reachable->min_acceleration_mps2 * dt,
                                  previous_speed + reachable->max_acceleration_mps2 * dt);
      speed = std::max(0.0, speed);
    }
    if (i > 0) arc_m += 0.5 * (previous_speed + speed) * dt;
    previous_speed = speed;
    const PathPose pose = path.at(arc_m);
    const core::PointXY p = road.to_cartesian(pose.position);
    samples.push_back({p.x_m, p.y_m, road.heading_rad() + pose.heading_rad, speed});
  }
  return samples;
}

}  // namespace gnep::tracker
