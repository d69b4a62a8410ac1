#include "lane_sequences.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <set>

#include "gnep/planner/instance_generator.h"

namespace gnep::planner::detail {
namespace {

// (9a) and (9b) as the paper writes them, with Delta u_k = u_k - u_{k-1} and
// l_k from model (8) (u_a does not move l), plus the lane range.
bool satisfies_9(const MpcProblem& pb, const std::vector<int>& u_l) {
  const int T = pb.params.horizon_steps;
  const std::vector<State> x = simulate(pb, std::vector<double>(T, 0.0), u_l);
  const double bound = 1.0 + pb.params.lane_tolerance;
  int prev = pb.previous_lane_command;
  for (int k = 0; k < T; ++k) {
    if (u_l[k] < 0 || u_l[k] >= pb.params.num_lanes) return false;
    const double du = u_l[k] - prev, l = x[k](kL);
    if (du + l - prev > bound || prev - du - l > bound) return false;
    prev = u_l[k];
  }
  return true;
}

// Every one of num_lanes^T command sequences, filtered by (9).
std::set<std::vector<int>> brute_force(const MpcProblem& pb) {
  const int T = pb.params.horizon_steps, n = pb.params.num_lanes;
  std::set<std::vector<int>> out;
  std::vector<int> u(T, 0);
  for (;;) {
    if (satisfies_9(pb, u)) out.insert(u);
    int i = 0;
    while (i < T && ++u[i] == n) u[i++] = 0;
    if (i == T) return out;
  }
}

TEST(planner_lane_sequences, TheSequencesAreExactlyThoseOfABruteForceEnumeration) {
  std::mt19937_64 rng(31);
  size_t total = 0, rejected = 0;
  for (int lanes = 1; lanes <= 3; ++lanes)
    for (int T = 1; T <= 8; ++T)
      for (int trial = 0; trial < 4; ++trial) {
        MpcProblem pb;
        pb.params.num_lanes = lanes;
        pb.params.horizon_steps = T;
        // Anywhere across the road, moving sideways or not, after any command.
        pb.x0(kL) = std::uniform_real_distribution<double>(-0.2, lanes - 0.8)(rng);
        pb.x0(kLdot) = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
        pb.previous_lane_command = std::uniform_int_distribution<int>(0, lanes - 1)(rng);
        const std::set<std::vector<int>> expected = brute_force(pb);
        const std::vector<LaneSequence> got = admissible_lane_sequences(pb);
        std::set<std::vector<int>> got_set;
        for (const LaneSequence& s : got) got_set.insert(s.u_l);
        EXPECT_EQ(got_set.size(), got.size()) << "a sequence listed twice";
        EXPECT_EQ(got_set, expected) << lanes << " lanes, T " << T << ", l0 " << pb.x0(kL) << ", u_-1 "
                                     << pb.previous_lane_command;
        total += expected.size();
        rejected += static_cast<size_t>(std::pow(lanes, T)) - expected.size();
      }
  // The comparison means something only if (9) both admitted and refused.
  EXPECT_GT(total, 0u);
  EXPECT_GT(rejected, 0u);
}

TEST(planner_lane_sequences, EachSequenceCarriesItsLanePathChangesAndLateralCost) {
  std::mt19937_64 rng(32);
  for (int trial = 0; trial < 10; ++trial) {
    MpcParams p;
    p.horizon_steps = 5 + trial;
    p.reference_lane = trial % 2;  // the lateral cost is about l_ref, not about lane 0
    const MpcProblem pb = random_scenario_problem(rng, p);
    // The lane terms of (2a) alone: tracking_cost with every other weight 0.
    MpcProblem lateral_only = pb;
    CostWeights& q = lateral_only.params.weights;
    q.speed = q.accel = q.terminal_position = q.terminal_speed = q.terminal_accel = 0.0;
    const int T = p.horizon_steps;
    const std::vector<LaneSequence> all = admissible_lane_sequences(pb);
    ASSERT_FALSE(all.empty());
    for (const LaneSequence& s : all) {
      ASSERT_EQ(s.u_l.size(), static_cast<size_t>(T));
      ASSERT_EQ(s.l.size(), static_cast<size_t>(T) + 1);
      ASSERT_EQ(s.change.size(), static_cast<size_t>(T));
      EXPECT_TRUE(satisfies_9(pb, s.u_l));
      const std::vector<double> u_a(T, 0.0);
      const std::vector<State> x = simulate(pb, u_a, s.u_l);
      int prev = pb.previous_lane_command;
      for (int k = 0; k <= T; ++k) {
        EXPECT_NEAR(s.l[k], x[k](kL), 1e-12) << "k " << k;
        if (k == T) break;
        EXPECT_EQ(s.change[k], std::abs(s.u_l[k] - prev)) << "k " << k;
        prev = s.u_l[k];
      }
      const double J = tracking_cost(lateral_only, x, u_a, s.u_l);
      EXPECT_NEAR(s.lateral_cost, J, 1e-12 * (1.0 + J));
    }
  }
}

TEST(planner_lane_sequences, ATighterToleranceAdmitsASubset) {
  // delta_l of (9) only relaxes the constraint: fewer sequences with a smaller
  // one, every one of them still admitted by the larger.
  std::mt19937_64 rng(33);
  for (int trial = 0; trial < 10; ++trial) {
    MpcParams p;
    p.horizon_steps = 12;
    const MpcProblem loose = random_scenario_problem(rng, p);
    MpcProblem tight = loose;
    tight.params.lane_tolerance = 0.0;
    std::set<std::vector<int>> a, b;
    for (const LaneSequence& s : admissible_lane_sequences(loose)) a.insert(s.u_l);
    for (const LaneSequence& s : admissible_lane_sequences(tight)) b.insert(s.u_l);
    for (const auto& u : b) EXPECT_TRUE(a.count(u)) << "admitted with delta_l = 0 only";
    EXPECT_LE(b.size(), a.size());
  }
}

}  // namespace
}  // namespace gnep::planner::detail
