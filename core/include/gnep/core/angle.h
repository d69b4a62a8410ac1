// Angle wrapping, one function per range in use, each named by the end of
// [-pi, pi] it leaves out. They differ only at the ends and in rounding, but
// each caller's figures depend on its own, so none replaces another here.
#pragma once

#include <cmath>

namespace gnep::core {

inline constexpr double kPi = 3.14159265358979323846;

// [-pi, pi): +pi maps to -pi.
inline double wrap_rad_excl_plus_pi(double angle_rad) {
  double wrapped = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

// (-pi, pi]: -pi maps to +pi.
inline double wrap_rad_excl_minus_pi(double angle_rad) {
  double wrapped = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (wrapped <= 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

// [-pi, pi], both ends possible: the IEEE remainder, exact (no rounding from
// shifting by pi first).
inline double wrap_rad_closed(double angle_rad) { return std::remainder(angle_rad, 2.0 * kPi); }

}  // namespace gnep::core
