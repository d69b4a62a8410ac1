#include "gnep/cosim/metrics/geometric_collision.h"

#include <algorithm>
#include <cmath>

namespace gnep::cosim {

bool laterally_overlapping(const Footprint& a, const Footprint& b) {
  return std::abs(a.y_m - b.y_m) < 0.5 * (a.width_m + b.width_m);
}

double bumper_gap_m(const Footprint& a, const Footprint& b) {
  return std::abs(a.s_m - b.s_m) - 0.5 * (a.length_m + b.length_m);
}

namespace {

struct Corners {
  double x[4], y[4];
};

Corners corners(const Footprint& f) {
  const double c = std::cos(f.yaw_rad), s = std::sin(f.yaw_rad);
  const double hl = 0.5 * f.length_m, hw = 0.5 * f.width_m;
  const double dx[4] = {hl, hl, -hl, -hl}, dy[4] = {hw, -hw, -hw, hw};
  Corners out{};
  for (int i = 0; i < 4; ++i) {
    out.x[i] = f.s_m + c * dx[i] - s * dy[i];
    out.y[i] = f.y_m + s * dx[i] + c * dy[i];
  }
  return out;
}

// Whether the projections of both rectangles on the axis (ax, ay) are apart.
bool separated_along(const Corners& a, const Corners& b, double ax, double ay) {
  double a_lo = INFINITY, a_hi = -INFINITY, b_lo = INFINITY, b_hi = -INFINITY;
  for (int i = 0; i < 4; ++i) {
    const double pa = a.x[i] * ax + a.y[i] * ay, pb = b.x[i] * ax + b.y[i] * ay;
    a_lo = std::min(a_lo, pa), a_hi = std::max(a_hi, pa);
    b_lo = std::min(b_lo, pb), b_hi = std::max(b_hi, pb);
  }
  return a_hi <= b_lo || b_hi <= a_lo;
}

}  // namespace

bool rectangles_overlap(const Footprint& a, const Footprint& b) {
  const Corners ca = corners(a), cb = corners(b);
  // Two rectangles are apart iff one of their four edge directions separates them.
  for (double yaw : {a.yaw_rad, b.yaw_rad}) {
    if (separated_along(ca, cb, std::cos(yaw), std::sin(yaw))) return false;
    if (separated_along(ca, cb, -std::sin(yaw), std::cos(yaw))) return false;
  }
  return true;
}

}  // namespace gnep::cosim
