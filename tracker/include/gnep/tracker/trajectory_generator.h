// The car-side trajectory generator of the paper's Fig. 9 (section III-D-2):
// from the current pose P(s_0, l_0) to the plan's end point P_end(s_k, l_k), a
// straight line whose corners are rounded by circular arcs, then straight on
// along the target lane. Sampled as reference poses at the NMPC's step.
//
// Geometry, in the road frame: the path leaves P along the road, turns on an
// arc of radius R onto the straight connecting line, and turns back on a
// second arc of radius R to arrive at P_end along the road. The two arcs are
// fillets of the corners the straight line would make with the two lanes.
// Heading is continuous; curvature jumps between 0 and 1/R. If the lane change
// is too short for R, R shrinks until the straight part has zero length (an
// S-curve of two arcs).
#pragma once

#include <optional>
#include <vector>

#include "gnep/tracker/lane_plan.h"
#include "gnep/tracker/road_frame.h"

namespace gnep::tracker {

struct TrajectoryGeneratorOptions {
  // Radius of the rounded corners (m). Our choice: 150 m gives v^2 / R =
  // 1.9 m/s^2 at 17 m/s, a comfortable lateral acceleration.
  double corner_radius_m = 150.0;
  // Shortest stretch of road over which a lateral move is drawn (m). If
  // P_end is nearer (a stale plan, or the car behind its plan), it is pushed
  // out to this distance. Our choice: 20 m, about 1.2 s at 17 m/s.
  double min_transition_length_m = 20.0;
  // Spacing of the reference poses (s): the NMPC step, 0.5 s in the paper.
  double sample_step_s = 0.5;
  // Number of reference poses: the NMPC's 11 steps plus the initial one.
  int sample_count = 12;
};

// A pose on the path: where in the road frame, and which way.
struct PathPose {
  core::RoadPose position;
  double heading_rad = 0.0;  // relative to the road's direction
};

// Reference pose for the NMPC, in the Cartesian world frame.
struct ReferencePose {
  double x = 0.0;
  double y = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
};

class LaneChangePath {
 public:
  // start: the car's position; end: P_end. The path goes forward along the
  // road, so end.s_m is taken as at least start.s_m + min_transition_length_m.
  LaneChangePath(core::RoadPose start, core::RoadPose end, double lane_width_m,
                 const TrajectoryGeneratorOptions& options);

  // Pose at arc length arc_m from the start. Before the start (arc_m < 0) and
  // after the end the path is straight along the road.
  PathPose at(double arc_m) const;
  // Arc length at which the path reaches road position s_m (the path is
  // monotone in s, so this is how a car is projected on it).
  double arc_length_at(double s_m) const;

  core::RoadPose start() const { return start_; }
  core::RoadPose end() const { return {start_.s_m + length_along_m_, end_lane_}; }
  // The corner radius actually used (<= the option), and the straight part.
  double corner_radius_m() const { return radius_m_; }
  double straight_length_m() const { return straight_m_; }
  // Total arc length from start to end.
  double length_m() const { return 2.0 * arc_m_ + straight_m_; }

 private:
  PathPose from_local(double along_m, double left_m, double heading_rad) const;

  core::RoadPose start_;
  double end_lane_;
  double lane_width_m_;
  double length_along_m_;  // D: distance along the road from start to end
  double offset_m_;        // h >= 0: lateral distance, in metres
  double side_;            // +1 to the left, -1 to the right
  double radius_m_ = 0.0;  // R
  double turn_rad_ = 0.0;  // gamma: heading of the straight part
  double arc_m_ = 0.0;     // R * gamma: length of each arc
  double straight_m_ = 0.0;
};

// What makes a reference's speeds reachable by the car: they start at the
// car's measured speed, change from one sample to the next by no more than
// the acceleration limits allow over a sample step, and are never negative.
struct ReachableSpeed {
  double start_speed_mps = 0.0;
  double min_acceleration_mps2 = 0.0;  // < 0: the hardest braking
  double max_acceleration_mps2 = 0.0;
};

// Reference poses for the NMPC: sample i is at time i * sample_step_s, with
// the plan's speed at plan_age_s + i * sample_step_s (plan_age_s: time since
// the plan's k = 0) -- limited by `reachable` if given -- and spaced along
// the path by integrating that speed (trapezoidal rule). Sampling starts at
// arc length start_arc_m.
std::vector<ReferencePose> sample_reference(const TrajectoryGeneratorOptions& options, const StraightRoad& road,
                                            const LaneChangePath& path, double start_arc_m, const LanePlan& plan,
                                            double plan_age_s, const std::optional<ReachableSpeed>& reachable = {});

}  // namespace gnep::tracker
