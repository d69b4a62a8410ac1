// The car emulator's plant: model (20) with the acceleration lag, a
// steering-angle state integrated from the NMPC's steering rate, noise.
#include "gnep/vil/car_sim/car_plant.h"

#include <cmath>

#include <gtest/gtest.h>

#include "gnep/tracker/sil_tracker.h"

namespace gnep::vil::car_sim {
namespace {

CarPlantOptions noise_free() {
  CarPlantOptions options;
  options.noise_covariance.setZero();
  return options;
}

// Already accelerating at u (a(0) = u, so the lag has nothing to do): the
// distance is u t^2 / 2, to RK4's accuracy.
TEST(CarSimPlant, ConstantAccelerationFromRestGivesTheAnalyticDistance) {
  const double u = 1.5;
  tracker::VehicleState start;
  start.x = 20.0;
  start.y = -4.8;
  start.a = u;
  CarPlant plant(noise_free(), start, 1);
  for (int i = 0; i < 500; ++i) plant.step(u, 0.0);  // 5 s at 100 Hz
  const double t = 5.0;
  EXPECT_EQ(plant.steps(), 500u);
  EXPECT_NEAR(plant.state().x - 20.0, 0.5 * u * t * t, 1e-9);
  EXPECT_NEAR(plant.state().v, u * t, 1e-9);
  EXPECT_NEAR(plant.state().y, -4.8, 1e-12);
  EXPECT_NEAR(plant.state().theta, 0.0, 1e-12);
}

// From rest with a(0) = 0 the first-order lag (20d) gives
// a = u (1 - e^{-t/tau}), v = u (t - tau (1 - e^{-t/tau})),
// s = u (t^2/2 - tau t + tau^2 (1 - e^{-t/tau})).
TEST(CarSimPlant, AccelerationLagFromRestMatchesTheClosedForm) {
  const CarPlantOptions options = noise_free();
  const double u = 2.0;
  const double tau = options.model.tau_s;
  CarPlant plant(options, {}, 1);
  for (int i = 0; i < 400; ++i) plant.step(u, 0.0);
  const double t = 4.0;
  const double e = std::exp(-t / tau);
  EXPECT_NEAR(plant.state().a, u * (1.0 - e), 1e-9);
  EXPECT_NEAR(plant.state().v, u * (t - tau * (1.0 - e)), 1e-8);
  EXPECT_NEAR(plant.state().x, u * (0.5 * t * t - tau * t + tau * tau * (1.0 - e)), 1e-8);
}

TEST(CarSimPlant, SteeringIntegratesTheRateAndStopsAtTheLimits) {
  const CarPlantOptions options = noise_free();
  CarPlant plant(options, {0.0, 0.0, 10.0, 0.0, 0.0}, 1);
  for (int i = 0; i < 10; ++i) plant.step(0.0, 0.2);  // 0.1 s at 0.2 rad/s
  EXPECT_NEAR(plant.steering_rad(), 0.02, 1e-12);
  EXPECT_GT(plant.state().theta, 0.0);  // turning left
  EXPECT_GT(plant.state().y, 0.0);
  for (int i = 0; i < 1000; ++i) plant.step(0.0, 0.5);
  EXPECT_DOUBLE_EQ(plant.steering_rad(), options.steering_max_rad);
  for (int i = 0; i < 1000; ++i) plant.step(0.0, -0.5);
  EXPECT_DOUBLE_EQ(plant.steering_rad(), options.steering_min_rad);
  const tracker::NmpcState m = plant.measured();
  EXPECT_DOUBLE_EQ(m.steering_rad, options.steering_min_rad);
  EXPECT_DOUBLE_EQ(m.heading_rad, plant.state().theta);
  EXPECT_DOUBLE_EQ(m.speed_mps, plant.state().v);
}

TEST(CarSimPlant, NoiseIsSeededAndScaledToTheStep) {
  // Per-step covariance: the SiL one (per 0.1 s) times step / 0.1.
  EXPECT_TRUE(plant_noise_covariance(0.01).isApprox(tracker::default_noise_covariance() * 0.1));
  const tracker::VehicleState start{0.0, 0.0, 10.0, 0.0, 0.0};
  CarPlant a(CarPlantOptions{}, start, 7), b(CarPlantOptions{}, start, 7), c(CarPlantOptions{}, start, 8);
  for (int i = 0; i < 100; ++i) {
    a.step(0.0, 0.0);
    b.step(0.0, 0.0);
    c.step(0.0, 0.0);
  }
  EXPECT_EQ(a.state().x, b.state().x);
  EXPECT_EQ(a.state().y, b.state().y);
  EXPECT_NE(a.state().y, c.state().y);
  // Small: y after 1 s has a standard deviation of about 0.01 m (plus what
  // heading noise adds); far from the noise-free 0.
  EXPECT_NE(a.state().y, 0.0);
  EXPECT_LT(std::abs(a.state().y), 0.2);
  EXPECT_NEAR(a.state().x, 10.0, 0.2);
}

TEST(CarSimPlant, NeverReverses) {
  CarPlant plant(CarPlantOptions{}, {}, 3);
  for (int i = 0; i < 200; ++i) plant.step(-2.0, 0.0);
  EXPECT_GE(plant.state().v, 0.0);
}

TEST(CarSimPlant, RejectsBadOptions) {
  CarPlantOptions options;
  options.step_s = 0.0;
  EXPECT_THROW(CarPlant(options, {}, 1), std::invalid_argument);
  options = CarPlantOptions{};
  options.steering_min_rad = 0.6;
  EXPECT_THROW(CarPlant(options, {}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace gnep::vil::car_sim
