#pragma once
// The road frame of the planner: s (m along the road from the scenario's
// origin) and l (lane units: 0 = centre of the right lane, 1 = centre of the
// left lane). Conversions go through SUMO's own lane geometry (convertRoad,
// convert2D), so they hold on curved roads too: l is the projection of a
// point onto the segment between the two lane centres at the same s.
#include <string>

#include "gnep/core/road_pose.h"
#include "gnep/cosim/sumo/sumo_connection.h"

namespace gnep::cosim {

using core::RoadPose;

class RoadFrame {
 public:
  // origin_lane_pos_m: the SUMO lane position that is s = 0 in the road frame.
  RoadFrame(SumoConnection& sumo, std::string edge_id, double origin_lane_pos_m);

  // Throws std::runtime_error when the point is not on the frame's edge.
  RoadPose to_road(PointXY point) const;
  PointXY to_xy(RoadPose pose) const;
  // Direction of the road at s, radians counter-clockwise from +x.
  double heading_rad(double s_m) const;
  // Distance between the two lane centres at s (m): the metres of one lane
  // unit of l there.
  double lane_width_m(double s_m) const;
  double length_m() const { return edge_length_m_ - origin_lane_pos_m_; }
  const std::string& edge_id() const { return edge_id_; }

 private:
  double clamp_lane_pos(double lane_pos_m) const;

  SumoConnection& sumo_;
  std::string edge_id_;
  double origin_lane_pos_m_;
  double edge_length_m_;
};

// SUMO's navigational angle (degrees, 0 = north, clockwise) <-> radians
// counter-clockwise from +x.
double sumo_angle_to_heading_rad(double angle_deg);
double heading_rad_to_sumo_angle(double heading_rad);

}  // namespace gnep::cosim
