#pragma once
// Our own collision check, independent of SUMO's: each vehicle is a rectangle
// in the road frame (s along the road, y = l * lane width across it), turned
// by its yaw relative to the road (a lane change at low speed reaches 0.2 rad,
// which swings a corner 0.5 m sideways). Overlap is decided by the separating
// axis test. The gap figures are along the road, bumper to bumper.
#include <string>

namespace gnep::cosim {

struct Footprint {
  double s_m = 0.0;  // centre
  double y_m = 0.0;  // centre, lateral, metres
  double length_m = 0.0;
  double width_m = 0.0;
  double yaw_rad = 0.0;  // relative to the road, counter-clockwise
};

bool laterally_overlapping(const Footprint& a, const Footprint& b);
// Longitudinal bumper-to-bumper distance; negative when the rectangles overlap
// along the road.
double bumper_gap_m(const Footprint& a, const Footprint& b);
// Whether the two turned rectangles overlap.
bool rectangles_overlap(const Footprint& a, const Footprint& b);

}  // namespace gnep::cosim
