#pragma once
// Our own collision check, independent of SUMO's: each vehicle is a rectangle
// in the road frame (s along the road, y = l * lane width across it), aligned
// with the road. The yaw of a lane change (a few degrees) widens the true
// footprint by length * sin(yaw) / 2, about 0.2 m at 5 degrees; that is below
// SUMO's own resolution here, and SUMO's check watches the rotated shapes.
#include <string>

namespace gnep::cosim {

struct Footprint {
  double s_m = 0.0;  // centre
  double y_m = 0.0;  // centre, lateral, metres
  double length_m = 0.0;
  double width_m = 0.0;
};

bool laterally_overlapping(const Footprint& a, const Footprint& b);
// Longitudinal bumper-to-bumper distance; negative when the rectangles overlap
// along the road.
double bumper_gap_m(const Footprint& a, const Footprint& b);
bool rectangles_overlap(const Footprint& a, const Footprint& b);

}  // namespace gnep::cosim
