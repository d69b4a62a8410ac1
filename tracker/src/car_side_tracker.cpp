#include "gnep/tracker/car_side_tracker.h"

#include <cmath>
#include <stdexcept>

namespace gnep::tracker {
namespace {

// Far enough ahead that a lane-keeping line covers the NMPC's horizon
// (5.5 s at 17 m/s is 94 m) many times over.
constexpr double kLaneKeepingLengthM = 1000.0;

}  // namespace

CarSideTracker::CarSideTracker(const CarSideTrackerOptions& options, const StraightRoad& road)
    : options_(options), road_(road), nmpc_(options.nmpc) {
  if (!(options.lane_tolerance > 0.0)) {
    throw std::invalid_argument("CarSideTrackerOptions.lane_tolerance: expected > 0");
  }
  const NmpcLimits& limits = options.nmpc.limits;
  if (options.reachable_reference_speeds &&
      !(limits.acceleration_min_mps2 <= 0.0 && limits.acceleration_max_mps2 >= 0.0)) {
    throw std::invalid_argument(
        "CarSideTrackerOptions.nmpc.limits: expected acceleration_min_mps2 <= 0 <= "
        "acceleration_max_mps2 (reachable_reference_speeds)");
  }
  const int samples = options.nmpc.horizon_steps + 1;
  if (options.trajectory.sample_count != samples ||
      std::abs(options.trajectory.sample_step_s - options.nmpc.step_s) > 1e-12) {
    throw std::invalid_argument(
        "CarSideTrackerOptions.trajectory: expected sample_count = nmpc.horizon_steps + 1 "
        "and sample_step_s = nmpc.step_s");
  }
}

void CarSideTracker::set_plan(const LanePlan& plan, double plan_time_s) {
  validate(plan);
  plan_ = plan;
  plan_time_s_ = plan_time_s;
  decision_ = decide_lane_change(options_.lane_change, plan);
}

void CarSideTracker::update_path(const core::RoadPose& here) {
  const double wanted_lane = decision_.end_point.l_lanes;
  const bool retarget =
      mode_ == CarSideMode::kChangingLane && std::abs(wanted_lane - target_lane_) > options_.lane_tolerance;
  if (mode_ == CarSideMode::kChangingLane && !retarget && here.s_m < path_->end().s_m) {
    return;  // keep driving the lane change already laid out
  }
  target_lane_ = wanted_lane;
  const double width = road_.lane_width_m();
  if (std::abs(here.l_lanes - target_lane_) > options_.lane_tolerance) {
    // P_end from the plan; the path starts at the car, wherever it is.
    path_.emplace(here, core::RoadPose{decision_.end_point.s_m, target_lane_}, width, options_.trajectory);
    mode_ = CarSideMode::kChangingLane;
  } else {
    path_.emplace(core::RoadPose{here.s_m, target_lane_}, core::RoadPose{here.s_m + kLaneKeepingLengthM, target_lane_},
                  width, options_.trajectory);
    mode_ = CarSideMode::kLaneKeeping;
  }
}

CarCommand CarSideTracker::update(const NmpcState& measured, double time_s) {
  if (!plan_) throw std::logic_error("CarSideTracker::update: no plan yet (call set_plan)");
  const core::RoadPose here = road_.to_road({measured.x, measured.y});
  update_path(here);
  std::optional<ReachableSpeed> reachable;
  // (A non-finite measurement reaches the NMPC as it is, which then fails
  // visibly and the car coasts; see below.)
  if (options_.reachable_reference_speeds && std::isfinite(measured.speed_mps)) {
    const NmpcLimits& limits = options_.nmpc.limits;
    reachable = ReachableSpeed{measured.speed_mps, limits.acceleration_min_mps2, limits.acceleration_max_mps2};
  }
  reference_ = sample_reference(options_.trajectory, road_, *path_, path_->arc_length_at(here.s_m), *plan_,
                                time_s - plan_time_s_, reachable);
  const double elapsed_s = last_update_s_ ? time_s - *last_update_s_ : 0.0;
  last_update_s_ = time_s;
  const NmpcSolution& solution = nmpc_.solve(measured, reference_, elapsed_s);
  const NmpcControl& u = solution.controls.front();
  if (!std::isfinite(u.acceleration_mps2) || !std::isfinite(u.steering_rate_radps)) {
    // Never hand the actuators a NaN: hold the wheel and coast, and start the
    // next solve afresh.
    nmpc_.reset_warm_start();
    return {0.0, 0.0, NmpcStatus::kNumericalError, solution.solve_time_s};
  }
  return {u.acceleration_mps2, u.steering_rate_radps, solution.status, solution.solve_time_s};
}

}  // namespace gnep::tracker
