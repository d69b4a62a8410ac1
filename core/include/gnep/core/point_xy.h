// A point in a plane frame in metres: the SUMO net's x/y (after its
// netOffset, what Vehicle::moveToXY takes), or a tangent plane of it.
#pragma once

namespace gnep::core {

struct PointXY {
  double x_m = 0.0;
  double y_m = 0.0;
};

}  // namespace gnep::core
