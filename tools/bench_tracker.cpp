// bench_tracker: timing of the tracker library (not a test).
//
//  1. The car-side NMPC (18) in a closed-loop run with lane changes: a
//     synthetic planner sends plans at 10 Hz, the car side (lane-change logic,
//     trajectory generator, NMPC) runs at 10 Hz, and the SiL model (20) with a
//     steering-angle state plays the car. Reports the distribution of the
//     Ipopt solve times (target: p99 <= 20 ms) and iterations.
//  2. The SiL tracker's cost per vehicle step (one Step() of 0.1 s: 10 RK4
//     sub-steps with the steering law, plus noise).
//
// Usage: bench_tracker [closed_loop_seconds (default 60)]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "gnep/tracker/car_side_tracker.h"
#include "gnep/tracker/kinematic_model.h"
#include "gnep/tracker/sil_tracker.h"

namespace {

using namespace gnep::tracker;
using Clock = std::chrono::steady_clock;

constexpr double kPeriod = 0.1;
constexpr double kSpeed = 17.0;

// Left at 4 s, back right at 20 s, and so on every 16 s.
double CommandedLane(double t) { return t >= 4.0 && std::fmod(t - 4.0, 32.0) < 16.0 ? 1.0 : 0.0; }

LanePlan SyntheticPlan(double s, double t) {
  LanePlan plan;
  for (int k = 0; k <= 12; ++k) {
    const double command = CommandedLane(t + 0.4 * k);
    plan.s_m.push_back(s + kSpeed * 0.4 * k);
    plan.speed_mps.push_back(kSpeed);
    plan.lane.push_back(command);
    if (k < 12) plan.lane_command.push_back(command);
  }
  return plan;
}

double Percentile(std::vector<double> sorted, double p) {
  std::sort(sorted.begin(), sorted.end());
  const std::size_t index = static_cast<std::size_t>(std::ceil(p * sorted.size())) - 1;
  return sorted[std::min(index, sorted.size() - 1)];
}

void BenchNmpc(double duration_s) {
  const StraightRoad road({0.0, 0.0}, 0.0, 3.2);
  CarSideTracker car_side({}, road);
  const KinematicModelParameters model;
  VehicleState car{0.0, 0.0, kSpeed, 0.0, 0.0};
  double steer = 0.0;
  std::vector<double> times_ms;
  std::vector<int> iterations;
  int failed = 0;
  // From the commanded lane, 6 to 12 s after each switch (the car leaves
  // about 3 s before the next switch: the logic looks 8 plan steps ahead).
  double max_lane_error = 0.0;
  for (int p = 0; p * kPeriod < duration_s; ++p) {
    const double t = p * kPeriod;
    car_side.SetPlan(SyntheticPlan(car.x, t), t);
    const CarCommand cmd = car_side.Update({car.x, car.y, car.theta, car.v, steer}, t);
    times_ms.push_back(1e3 * cmd.solve_time_s);
    iterations.push_back(car_side.nmpc().solution().iterations);
    if (!cmd.converged) ++failed;
    for (int k = 0; k < 10; ++k) {
      steer += cmd.steering_rate_radps * kPeriod / 10;
      car = Rk4Step(model, car, {cmd.acceleration_mps2, steer}, kPeriod / 10);
    }
    const double lane = road.ToRoad({car.x, car.y}).lane;
    const double since_switch = std::fmod(std::max(0.0, t - 4.0), 16.0);
    if (t > 4.0 && since_switch > 6.0 && since_switch < 12.0)
      max_lane_error = std::max(max_lane_error, std::abs(lane - CommandedLane(t)));
  }
  double mean_ms = 0.0, mean_iterations = 0.0;
  for (std::size_t i = 0; i < times_ms.size(); ++i) {
    mean_ms += times_ms[i];
    mean_iterations += iterations[i];
  }
  mean_ms /= times_ms.size();
  mean_iterations /= times_ms.size();
  const double p99 = Percentile(times_ms, 0.99);
  std::printf(
      "NMPC closed loop: %.0f s at 10 Hz, lane changes every 16 s, %zu solves, %d not converged\n",
      duration_s, times_ms.size(), failed);
  std::printf(
      "  solve time [ms]: first (cold) %.2f  mean %.2f  p50 %.2f  p90 %.2f  p99 %.2f  max %.2f"
      "  (target p99 <= 20: %s)\n",
      times_ms.front(), mean_ms, Percentile(times_ms, 0.5), Percentile(times_ms, 0.9), p99,
      *std::max_element(times_ms.begin(), times_ms.end()), p99 <= 20.0 ? "met" : "MISSED");
  std::printf("  Ipopt iterations: mean %.2f  max %d\n", mean_iterations,
              *std::max_element(iterations.begin(), iterations.end()));
  std::printf("  lane error 6-12 s after each switch: max %.4f lane\n", max_lane_error);
}

void BenchSil() {
  constexpr int kVehicles = 4;
  constexpr int kSteps = 50000;
  const StraightRoad road({0.0, 0.0}, 0.0, 3.2);
  std::vector<SilTracker> trackers;
  for (int v = 0; v < kVehicles; ++v) {
    trackers.emplace_back(SilTrackerOptions{}, VehicleState{15.0 * v, 0.0, 10.0, 0.0, 0.0},
                          100 + v);
  }
  const auto start = Clock::now();
  for (int i = 0; i < kSteps; ++i) {
    const double lane_command = (i / 100) % 2;  // a lane change every 10 s
    for (SilTracker& tracker : trackers) {
      tracker.Step({0.0, lane_command}, RoadGeometry::OnStraightRoad(road, tracker.state()),
                   kPeriod);
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const double ns_per_step = 1e9 * seconds / (static_cast<double>(kSteps) * kVehicles);
  const int substeps = SilTrackerOptions{}.substeps;
  std::printf("SiL tracker: %d vehicles x %d steps of 0.1 s (%d RK4 sub-steps each, noise on)\n",
              kVehicles, kSteps, substeps);
  std::printf("  %.0f ns per vehicle step (%.0f ns per sub-step); checksum %.3f\n", ns_per_step,
              ns_per_step / substeps, trackers[0].x() + trackers[3].y());
}

}  // namespace

int main(int argc, char** argv) {
  const double duration_s = argc > 1 ? std::atof(argv[1]) : 60.0;
  if (!(duration_s > 0.0)) {
    std::fprintf(stderr, "bench_tracker: closed_loop_seconds: expected a positive number\n");
    return 2;
  }
  BenchNmpc(duration_s);
  BenchSil();
  return 0;
}
