#include "gnep/tracker/road_frame.h"

#include <cmath>
#include <stdexcept>

namespace gnep::tracker {

StraightRoad::StraightRoad(core::PointXY origin, double heading_rad, double lane_width_m)
    : origin_(origin),
      heading_rad_(heading_rad),
      lane_width_m_(lane_width_m),
      cos_heading_(std::cos(heading_rad)),
      sin_heading_(std::sin(heading_rad)) {
  if (!(lane_width_m > 0.0)) {
    throw std::invalid_argument("StraightRoad: lane_width_m must be > 0");
  }
}

core::RoadPose StraightRoad::to_road(core::PointXY point) const {
  const double dx = point.x_m - origin_.x_m;
  const double dy = point.y_m - origin_.y_m;
  const double along_m = dx * cos_heading_ + dy * sin_heading_;
  const double left_m = -dx * sin_heading_ + dy * cos_heading_;
  return {along_m, left_m / lane_width_m_};
}

core::PointXY StraightRoad::to_cartesian(core::RoadPose pose) const {
  const double left_m = pose.l_lanes * lane_width_m_;
  return {origin_.x_m + pose.s_m * cos_heading_ - left_m * sin_heading_,
          origin_.y_m + pose.s_m * sin_heading_ + left_m * cos_heading_};
}

}  // namespace gnep::tracker
