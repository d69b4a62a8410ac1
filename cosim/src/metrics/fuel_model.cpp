#include "gnep/cosim/metrics/fuel_model.h"

namespace gnep::cosim {

void FuelIntegrator::add_sample(double speed_mps, double accel_mps2, double dt_s) {
  total_g_ += fuel_rate_g_per_s(params_, speed_mps, accel_mps2) * dt_s;
}

}  // namespace gnep::cosim
