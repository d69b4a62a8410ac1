#include "cosim/geometric_collision.hpp"

#include <cmath>

namespace gnep::cosim {

bool laterally_overlapping(const Footprint& a, const Footprint& b) {
  return std::abs(a.y_m - b.y_m) < 0.5 * (a.width_m + b.width_m);
}

double bumper_gap_m(const Footprint& a, const Footprint& b) {
  return std::abs(a.s_m - b.s_m) - 0.5 * (a.length_m + b.length_m);
}

bool rectangles_overlap(const Footprint& a, const Footprint& b) {
  return laterally_overlapping(a, b) && bumper_gap_m(a, b) < 0.0;
}

}  // namespace gnep::cosim
