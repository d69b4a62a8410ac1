#include "horizon_response.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "gnep/planner/instance_generator.h"

namespace gnep::planner::detail {
namespace {

// Model (8) stepped one sample at a time (simulate) is the reference; the
// affine map must agree with it to rounding. Rounding grows with |x| (s reaches
// a few hundred metres), hence the relative scale.
bool close(double a, double b) { return std::abs(a - b) <= 1e-12 * (1.0 + std::abs(b)); }

TEST(planner_horizon_response, TheAffineMapReproducesASimulatedTrajectoryOfModel8) {
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 30; ++trial) {
    MpcParams p;
    p.horizon_steps = 1 + trial;
    p.dt_s = std::uniform_real_distribution<double>(0.05, 1.0)(rng);
    const MpcProblem pb = random_scenario_problem(rng, p);
    const int T = p.horizon_steps;
    std::vector<double> u_a(T);
    std::vector<int> u_l(T);
    for (int k = 0; k < T; ++k) {
      u_a[k] = std::uniform_real_distribution<double>(p.u_a_min_mps2, p.u_a_max_mps2)(rng);
      u_l[k] = std::uniform_int_distribution<int>(0, p.num_lanes - 1)(rng);
    }
    const std::vector<State> x = simulate(pb, u_a, u_l);
    const HorizonResponse h(pb);
    ASSERT_EQ(h.free.size(), static_cast<size_t>(T) + 1);
    ASSERT_EQ(h.markov.size(), static_cast<size_t>(T));
    for (int k = 0; k <= T; ++k)
      for (int c = 0; c < kStateDim; ++c) {
        double xk = h.free[k](c);
        for (int j = 0; j < T; ++j) xk += h.gain(k, j, c, kUa) * u_a[j] + h.gain(k, j, c, kUl) * u_l[j];
        EXPECT_TRUE(close(xk, x[k](c))) << "T " << T << " k " << k << " component " << c << ": map " << xk
                                        << ", simulated " << x[k](c);
      }
  }
}

TEST(planner_horizon_response, AnInputMovesOnlyTheStatesAfterIt) {
  std::mt19937_64 rng(22);
  MpcParams p;
  p.horizon_steps = 12;
  const MpcProblem pb = random_scenario_problem(rng, p);
  const HorizonResponse h(pb);
  const int T = p.horizon_steps;
  const std::vector<State> base = simulate(pb, std::vector<double>(T, 0.0), std::vector<int>(T, 0));
  for (int j = 0; j < T; ++j) {
    std::vector<double> u_a(T, 0.0);
    u_a[j] = 1.0;  // a unit impulse in u_a at step j: x_k - free_k is the gain
    const std::vector<State> x = simulate(pb, u_a, std::vector<int>(T, 0));
    for (int k = 0; k <= T; ++k)
      for (int c = 0; c < kStateDim; ++c) {
        const double response = x[k](c) - base[k](c);
        if (k <= j) {
          EXPECT_EQ(h.gain(k, j, c, kUa), 0.0) << "k " << k << " j " << j;
        }
        EXPECT_NEAR(h.gain(k, j, c, kUa), response, 1e-12 * (1.0 + std::abs(base[k](c))))
            << "k " << k << " j " << j << " component " << c;
      }
  }
}

TEST(planner_horizon_response, RangeIsTheTightIntervalOverTheInputBox) {
  std::mt19937_64 rng(23);
  MpcParams p;
  p.horizon_steps = 15;
  const MpcProblem pb = random_scenario_problem(rng, p);
  const HorizonResponse h(pb);
  const int T = p.horizon_steps;
  struct Case {
    int input;
    double lo, hi;
  };
  for (const Case cs : {Case{kUa, p.u_a_min_mps2, p.u_a_max_mps2}, Case{kUl, 0.0, 1.0}}) {
    for (int k = 0; k <= T; ++k)
      for (int c = 0; c < kStateDim; ++c) {
        double mn = 0, mx = 0;
        h.range(k, c, cs.input, cs.lo, cs.hi, &mn, &mx);
        ASSERT_LE(mn, mx);
        const double tol = 1e-12 * (1.0 + std::abs(mn) + std::abs(mx));
        // The extremes are attained by inputs at a bound of the box ...
        for (const bool want_max : {false, true}) {
          std::vector<double> u(T, 0.0);
          for (int j = 0; j < k; ++j) {
            const double g = h.markov[k - 1 - j](c, cs.input);
            u[j] = (g > 0) == want_max ? cs.hi : cs.lo;
          }
          double xk = h.free[k](c);
          for (int j = 0; j < T; ++j) xk += h.gain(k, j, c, cs.input) * u[j];
          EXPECT_NEAR(xk, want_max ? mx : mn, tol) << "k " << k << " component " << c;
        }
        // ... and no input inside it leaves the interval.
        for (int draw = 0; draw < 20; ++draw) {
          double xk = h.free[k](c);
          for (int j = 0; j < T; ++j)
            xk += h.gain(k, j, c, cs.input) * std::uniform_real_distribution<double>(cs.lo, cs.hi)(rng);
          EXPECT_GE(xk, mn - tol);
          EXPECT_LE(xk, mx + tol);
        }
      }
  }
}

}  // namespace
}  // namespace gnep::planner::detail
