// Internal: the admissible lane-command sequences of lane_sequences.h as a
// prefix tree. A node at depth k has fixed the commands u_0..u_{k-1}, hence
// the lane position l_0..l_k and every lateral-overlap indicator up to step
// k, so sequences with a common prefix share the search work of that prefix
// (its QP rows, its ordering decisions, its QP iterations).
#pragma once

#include <limits>
#include <vector>

#include "gnep/planner/mpc_problem.h"

namespace gnep::planner::detail {

struct LaneTreeNode {
  int depth = 0;  // k
  int parent = -1;
  int command = 0;              // u_{k-1}; at the root the command applied until now
  int change = 0;               // |u_{k-1} - u_{k-2}|: (10) applies at step k-1
  double l = 0.0, l_dot = 0.0;  // lateral state at step k
  // Lane terms of (2a) over steps < k (with the terminal term at k = T), and
  // the smallest full lateral cost of a sequence below (inf: none).
  double prefix_cost = 0.0;
  double best_leaf_cost = std::numeric_limits<double>::infinity();
  int first_child = 0, num_children = 0;  // a range of child_order()
  bool on_hint = false;                   // on the path of the hinted sequence
};

class LaneTree {
 public:
  // Rebuilds the tree (reusing its storage). `hint`: a sequence whose path is
  // visited first (e.g. the previous plan's, shifted); may be null.
  void build(const MpcProblem& problem, const LinearModel& model, const std::vector<int>* hint);

  const LaneTreeNode& node(int i) const { return nodes_[static_cast<size_t>(i)]; }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  // Children in search order: the hinted one first, then by best_leaf_cost.
  int child(const LaneTreeNode& n, int i) const { return order_[static_cast<size_t>(n.first_child + i)]; }
  // u_0..u_{T-1} of the sequence that ends at `leaf`.
  void commands(int leaf, std::vector<int>* u_l) const;

 private:
  void expand(int index, const MpcProblem& problem, const Eigen::Matrix2d& A, const Eigen::Vector2d& B);
  void finish(const MpcProblem& problem, const std::vector<int>* hint);
  void mark_hint(int T, const std::vector<int>* hint);

  std::vector<LaneTreeNode> nodes_;
  std::vector<int> order_;
};

}  // namespace gnep::planner::detail
