// The ViL car side of the paper's section III-D-2, put together: what the
// car emulator, and a real car's computer, run at the control rate.
//
// Each new plan from the planner (10 Hz) goes through the lane-change logic
// (Fig. 8). When the target lane differs from where the car is, a rounded
// lane-change path (Fig. 9) is laid from the car's position to P_end and
// kept, in world coordinates, until the car has passed P_end; otherwise the
// reference is the target lane's centre line. Every control period the NMPC
// (18) tracks reference poses sampled along the current path at the plan's
// speeds, as far as the car can reach them (reachable_reference_speeds).
#pragma once

#include <optional>
#include <vector>

#include "gnep/tracker/lane_change_logic.h"
#include "gnep/tracker/lane_plan.h"
#include "gnep/tracker/nmpc.h"
#include "gnep/tracker/road_frame.h"
#include "gnep/tracker/trajectory_generator.h"

namespace gnep::tracker {

struct CarSideTrackerOptions {
  LaneChangeLogicOptions lane_change;
  TrajectoryGeneratorOptions trajectory;
  NmpcOptions nmpc;
  // A lane-change path is laid when the car is further than this from the
  // target lane's centre (lane units). Our choice: a quarter lane (0.8 m on
  // 3.2 m lanes), well outside lane-keeping wobble, so that a target the
  // logic's window missed is still reached smoothly rather than by a lateral
  // step in the reference.
  double lane_tolerance = 0.25;
  // The reference's speeds start at the car's measured speed and change by
  // no more than the NMPC's acceleration limits (18d) allow (ReachableSpeed).
  // On (our choice): a plan that brakes harder than the car can otherwise
  // leaves the reference tens of metres behind the car, and the NMPC (either
  // backend: it is the optimum of (18), whose position weights are the same
  // along and across the road) sheds the distance by steering off the road.
  // Seen in the ViL loop (the car left the road after the planner sent plans
  // starting 4.8 m/s below the car's speed and braking at 5 m/s^2);
  // test_car_side_tracker.cpp reproduces it.
  bool reachable_reference_speeds = true;
};

enum class CarSideMode { kLaneKeeping, kChangingLane };

struct CarCommand {
  double acceleration_mps2 = 0.0;    // a_0 of the NMPC: to the pedal robot
  double steering_rate_radps = 0.0;  // delta_0 (rate) of the NMPC: to the steering robot
  // How the NMPC solve ended; the full result is nmpc().solution(). When the
  // NMPC returned a non-finite control the command is to coast with the wheel
  // held, and the status kNumericalError.
  NmpcStatus status = NmpcStatus::kNumericalError;
  double solve_time_s = 0.0;  // wall clock of the NMPC solve
};

class CarSideTracker {
 public:
  // Throws std::invalid_argument naming the bad option.
  CarSideTracker(const CarSideTrackerOptions& options, const StraightRoad& road);

  // A new plan, whose k = 0 is at time plan_time_s (the clock of Update).
  // Throws std::invalid_argument if the plan is malformed.
  void set_plan(const LanePlan& plan, double plan_time_s);

  // One control period: the car's measured state at time_s. Requires a plan
  // (throws std::logic_error otherwise). The NMPC is warm-started from its
  // previous solution shifted by the time since the previous Update.
  CarCommand update(const NmpcState& measured, double time_s);

  CarSideMode mode() const { return mode_; }
  double target_lane() const { return target_lane_; }
  // The path and reference of the last update (the path is empty before the
  // first Update).
  const std::optional<LaneChangePath>& path() const { return path_; }
  const std::vector<ReferencePose>& reference() const { return reference_; }
  const LaneChangeDecision& last_decision() const { return decision_; }
  const Nmpc& nmpc() const { return nmpc_; }

 private:
  void update_path(const core::RoadPose& here);

  CarSideTrackerOptions options_;
  StraightRoad road_;
  Nmpc nmpc_;
  std::optional<LanePlan> plan_;
  double plan_time_s_ = 0.0;
  LaneChangeDecision decision_;
  CarSideMode mode_ = CarSideMode::kLaneKeeping;
  double target_lane_ = 0.0;
  std::optional<LaneChangePath> path_;
  std::vector<ReferencePose> reference_;
  std::optional<double> last_update_s_;
};

}  // namespace gnep::tracker
