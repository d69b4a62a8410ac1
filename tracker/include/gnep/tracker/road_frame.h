// The road frame shared by the planner and the tracker: s (m) along the road,
// l (lane units) across it, 0 = centre of the right lane, 1 = centre of the
// left lane, positive to the left of the direction of travel.
//
// Only a straight road is modelled here, which is what cosim uses for now. On
// a curved road, cosim obtains (s, l) and the local road heading from SUMO's
// lane geometry and passes them to the tracker directly (see RoadGeometry in
// sil_tracker.h); nothing in the tracker needs more than that.
#pragma once

#include "gnep/core/angle.h"
#include "gnep/core/point_xy.h"
#include "gnep/core/road_pose.h"

namespace gnep::tracker {

class StraightRoad {
 public:
  // origin: the centre of the right lane at s = 0; heading_rad: direction of
  // travel (counter-clockwise from +x); lane_width_m > 0.
  StraightRoad(core::PointXY origin, double heading_rad, double lane_width_m);

  core::RoadPose to_road(core::PointXY point) const;
  core::PointXY to_cartesian(core::RoadPose pose) const;

  double heading_rad() const { return heading_rad_; }
  double lane_width_m() const { return lane_width_m_; }

 private:
  core::PointXY origin_;
  double heading_rad_;
  double lane_width_m_;
  double cos_heading_;
  double sin_heading_;
};

// Wraps an angle to [-pi, pi).
inline double wrap_angle(double angle_rad) { return core::wrap_rad_excl_plus_pi(angle_rad); }

}  // namespace gnep::tracker
