#include "lane_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "gnep/planner/instance_generator.h"
#include "lane_sequences.h"

namespace gnep::planner::detail {
namespace {

TEST(planner_lane_tree, ItsLeavesAreTheAdmissibleSequencesWithTheirLateralCosts) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    MpcParams p;
    p.horizon_steps = 4 + trial;
    const MpcProblem pb = random_scenario_problem(rng, p);
    LaneTree tree;
    tree.build(pb, discretize_zoh(p.model, p.dt_s), nullptr);
    std::vector<std::pair<std::vector<int>, double>> leaves;
    for (int i = 0; i < tree.num_nodes(); ++i) {
      if (tree.node(i).depth != p.horizon_steps) continue;
      std::vector<int> u;
      tree.commands(i, &u);
      leaves.push_back({u, tree.node(i).prefix_cost});
    }
    std::vector<std::pair<std::vector<int>, double>> expected;
    for (const LaneSequence& s : admissible_lane_sequences(pb)) expected.push_back({s.u_l, s.lateral_cost});
    std::sort(leaves.begin(), leaves.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(leaves, expected) << "T = " << p.horizon_steps;  // costs to the last bit
    EXPECT_EQ(tree.node(0).best_leaf_cost,
              std::min_element(expected.begin(), expected.end(), [](const auto& a, const auto& b) {
                return a.second < b.second;
              })->second);
  }
}

TEST(planner_lane_tree, TheHintedSequenceComesFirstThenTheCheapest) {
  std::mt19937_64 rng(6);
  const MpcProblem pb = random_scenario_problem(rng, MpcParams{});
  const std::vector<LaneSequence> all = admissible_lane_sequences(pb);
  ASSERT_GT(all.size(), 2u);
  const std::vector<int> hint = all[all.size() / 2].u_l;
  LaneTree tree;
  tree.build(pb, discretize_zoh(pb.params.model, pb.params.dt_s), &hint);
  int t = 0;
  while (tree.node(t).depth < pb.params.horizon_steps) {
    const LaneTreeNode& n = tree.node(t);
    for (int i = 2; i < n.num_children; ++i) {  // after the hinted child: cheapest first
      EXPECT_LE(tree.node(tree.child(n, i - 1)).best_leaf_cost, tree.node(tree.child(n, i)).best_leaf_cost);
    }
    t = tree.child(n, 0);
    ASSERT_TRUE(tree.node(t).on_hint);
  }
  std::vector<int> first;
  tree.commands(t, &first);
  EXPECT_EQ(first, hint);
}

}  // namespace
}  // namespace gnep::planner::detail
