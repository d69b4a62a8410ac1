// The Ipopt backend's own choices: the slacks' bounds (18f) left implied,
// and the budgets that end a solve with a typed status.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "gnep/tracker/nmpc.h"

namespace gnep::tracker {
namespace {

std::vector<ReferencePose> straight_reference(double speed, double y) {
  std::vector<ReferencePose> ref;
  for (int i = 0; i <= 11; ++i) ref.push_back({speed * 0.5 * i, y, 0.0, speed});
  return ref;
}

NmpcOptions ipopt_options(bool explicit_slack_bounds) {
  NmpcOptions options;
  options.backend = NmpcBackend::kIpopt;
  options.ipopt.explicit_slack_bounds = explicit_slack_bounds;
  options.ipopt.max_cpu_time_s = 10.0;  // iteration counts, not the clock, are compared
  return options;
}

// Warm-started solves whose reference jumps sideways every tick (as a
// replanned reference does): with (18f) stated as bounds the slacks sit at a
// degenerate bound (zero slack, zero multiplier) and every solve crawls
// towards it; left implied, the same solutions come in fewer iterations.
TEST(TrackerNmpcIpopt, ImpliedSlackBoundsSameSolutionsFewerIterations) {
  Nmpc with_bounds(ipopt_options(true));
  Nmpc implied(ipopt_options(false));
  int iterations_with = 0, iterations_implied = 0;
  for (int tick = 0; tick < 30; ++tick) {
    const double y = tick % 2 == 0 ? 0.3 : -0.3;
    const NmpcState state{1.5 * tick, 0.0, 0.0, 15.0, 0.0};
    const std::vector<ReferencePose> ref = straight_reference(15.0, y);
    for (ReferencePose& pose : const_cast<std::vector<ReferencePose>&>(ref)) pose.x += state.x;
    const NmpcSolution& a = with_bounds.solve(state, ref, 0.1);
    const NmpcSolution& b = implied.solve(state, ref, 0.1);
    ASSERT_EQ(a.status, NmpcStatus::kOptimal) << "tick " << tick;
    ASSERT_EQ(b.status, NmpcStatus::kOptimal) << "tick " << tick;
    EXPECT_NEAR(a.controls[0].acceleration_mps2, b.controls[0].acceleration_mps2, 1e-3);
    EXPECT_NEAR(a.controls[0].steering_rate_radps, b.controls[0].steering_rate_radps, 3e-4);
    EXPECT_GE(b.steering_slack, -1e-9);  // implied, and so it holds
    EXPECT_GE(b.acceleration_slack, -1e-9);
    iterations_with += a.iterations;
    iterations_implied += b.iterations;
  }
  std::printf("iterations over 30 solves: %d with the bounds, %d implied\n", iterations_with, iterations_implied);
  EXPECT_LT(iterations_implied, iterations_with);
}

TEST(TrackerNmpcIpopt, BudgetsEndASolveWithTheirStatus) {
  const NmpcState state{0.0, 0.5, 0.05, 14.0, 0.0};
  const std::vector<ReferencePose> ref = straight_reference(15.0, 0.0);
  NmpcOptions options = ipopt_options(false);
  options.ipopt.max_iterations = 1;
  Nmpc few(options);
  const NmpcSolution& a = few.solve(state, ref, 0.0);
  EXPECT_EQ(a.status, NmpcStatus::kIterationLimit);
  EXPECT_EQ(a.iterations, 1);
  EXPECT_TRUE(std::isfinite(a.controls[0].steering_rate_radps));
  options = ipopt_options(false);
  options.ipopt.max_cpu_time_s = 1e-9;
  Nmpc quick(options);
  const NmpcSolution& b = quick.solve(state, ref, 0.0);
  EXPECT_EQ(b.status, NmpcStatus::kTimeLimit);
  EXPECT_TRUE(std::isfinite(b.controls[0].steering_rate_radps));
}

}  // namespace
}  // namespace gnep::tracker
