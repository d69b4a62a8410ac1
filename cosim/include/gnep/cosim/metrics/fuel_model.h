#pragma once
// The fuel model (17) as the metrics use it. The model itself (parameters,
// tractive acceleration, fuel rate) is gnep/core/fuel_model.h, shared with
// the car emulator's OBD-II stream; cosim names it here and adds the
// integrator of the step loop.
#include "gnep/core/fuel_model.h"

namespace gnep::cosim {

using core::fuel_rate_g_per_s;
using core::FuelModelParams;
using core::tractive_acceleration;

// Integrates (17) over a trajectory sampled every dt_s (rectangle rule on the
// samples, which is how the step loop sees the closed loop).
class FuelIntegrator {
 public:
  explicit FuelIntegrator(FuelModelParams params) : params_(params) {}
  void add_sample(double speed_mps, double accel_mps2, double dt_s);
  double total_g() const { return total_g_; }

 private:
  FuelModelParams params_;
  double total_g_ = 0.0;
};

}  // namespace gnep::cosim
