#include "gnep/core/fuel_model.h"

#include <algorithm>

namespace gnep::core {

double tractive_acceleration(const FuelModelParams& params, double speed_mps, double accel_mps2) {
  return accel_mps2 + params.beta_per_m * speed_mps * speed_mps + params.rolling_resistance * params.gravity_mps2;
}

double fuel_rate_g_per_s(const FuelModelParams& params, double speed_mps, double accel_mps2) {
  const double u_t = tractive_acceleration(params, speed_mps, accel_mps2);
  if (u_t <= 0.0) return 0.0;
  return params.p0_g_per_s + params.p1_g_s2_per_m2 * std::min(u_t, params.u_max_mps2) * speed_mps;
}

}  // namespace gnep::core
