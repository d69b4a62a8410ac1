#include "gnep/tracker/road_frame.h"

#include <cmath>
#include <stdexcept>

namespace gnep::tracker {

StraightRoad::StraightRoad(CartesianPoint origin, double heading_rad, double lane_width_m)
    : origin_(origin),
      heading_rad_(heading_rad),
      lane_width_m_(lane_width_m),
      cos_heading_(std::cos(heading_rad)),
      sin_heading_(std::sin(heading_rad)) {
  if (!(lane_width_m > 0.0)) {
    throw std::invalid_argument("StraightRoad: lane_width_m must be > 0");
  }
}

RoadPoint StraightRoad::to_road(CartesianPoint point) const {
  const double dx = point.x - origin_.x;
  const double dy = point.y - origin_.y;
  const double along_m = dx * cos_heading_ + dy * sin_heading_;
  const double left_m = -dx * sin_heading_ + dy * cos_heading_;
  return {along_m, left_m / lane_width_m_};
}

CartesianPoint StraightRoad::to_cartesian(RoadPoint point) const {
  const double left_m = point.lane * lane_width_m_;
  return {origin_.x + point.s_m * cos_heading_ - left_m * sin_heading_,
          origin_.y + point.s_m * sin_heading_ + left_m * cos_heading_};
}

}  // namespace gnep::tracker
