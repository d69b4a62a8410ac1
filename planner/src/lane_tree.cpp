#include "lane_tree.h"

#include <algorithm>
#include <cstdlib>

namespace gnep::planner::detail {

void LaneTree::build(const MpcProblem& pb, const LinearModel& model, const std::vector<int>* hint) {
  // The same arithmetic as admissible_lane_sequences(), so both see the same
  // lane positions to the last bit.
  const Eigen::Matrix2d A = model.A.block<2, 2>(kL, kL);
  const Eigen::Vector2d B = model.B.block<2, 1>(kL, kUl);
  nodes_.clear();
  LaneTreeNode root;
  root.command = pb.previous_lane_command;
  root.l = pb.x0(kL);
  root.l_dot = pb.x0(kLdot);
  nodes_.push_back(root);
  // Breadth first: a node's children are appended next to each other, after it.
  for (int i = 0; i < num_nodes(); ++i) expand(i, pb, A, B);
  finish(pb, hint);
}

// Appends the children of node i.
void LaneTree::expand(int i, const MpcProblem& pb, const Eigen::Matrix2d& A, const Eigen::Vector2d& B) {
  const MpcParams& p = pb.params;
  const double lref = p.reference_lane;
  const int depth = nodes_[static_cast<size_t>(i)].depth, command = nodes_[static_cast<size_t>(i)].command;
  const double l = nodes_[static_cast<size_t>(i)].l, l_dot = nodes_[static_cast<size_t>(i)].l_dot;
  const double cost = nodes_[static_cast<size_t>(i)].prefix_cost;
  if (depth == p.horizon_steps) {
    nodes_[static_cast<size_t>(i)].prefix_cost += p.weights.terminal_lane * (l - lref) * (l - lref);
    return;
  }
  const double bound = 1.0 + p.lane_tolerance;
  const int first = num_nodes();
  const Eigen::Vector2d drift = A * Eigen::Vector2d(l, l_dot);
  for (int u = 0; u < p.num_lanes; ++u) {
    const double du = u - command;
    if (du + l - command > bound || command - du - l > bound) continue;  // (9a), (9b)
    if (pb.hold_lane && u != command) continue;
    const Eigen::Vector2d next = drift + B * u;
    LaneTreeNode& c = nodes_.emplace_back();
    c.depth = depth + 1;
    c.parent = i;
    c.command = u;
    c.change = std::abs(u - command);
    c.l = next(0);
    c.l_dot = next(1);
    c.prefix_cost = cost + p.weights.lane * ((l - lref) * (l - lref) + (u - lref) * (u - lref));
  }
  LaneTreeNode& parent = nodes_[static_cast<size_t>(i)];
  parent.first_child = first;
  parent.num_children = num_nodes() - first;
}

void LaneTree::finish(const MpcProblem& pb, const std::vector<int>* hint) {
  const int T = pb.params.horizon_steps;
  mark_hint(T, hint);
  order_.resize(nodes_.size());
  auto before = [&](int a, int b) {
    const LaneTreeNode &x = nodes_[static_cast<size_t>(a)], &y = nodes_[static_cast<size_t>(b)];
    if (x.on_hint != y.on_hint) return x.on_hint;
    return x.best_leaf_cost < y.best_leaf_cost;
  };
  // Children come after their parent: a reverse pass sees them first.
  for (int i = num_nodes() - 1; i >= 0; --i) {
    LaneTreeNode& n = nodes_[static_cast<size_t>(i)];
    if (n.depth == T) {
      n.best_leaf_cost = n.prefix_cost;
      continue;
    }
    n.best_leaf_cost = std::numeric_limits<double>::infinity();
    int* c = order_.data() + n.first_child;
    for (int j = 0; j < n.num_children; ++j) {
      c[j] = n.first_child + j;
      n.best_leaf_cost = std::min(n.best_leaf_cost, nodes_[static_cast<size_t>(c[j])].best_leaf_cost);
      for (int m = j; m > 0 && before(c[m], c[m - 1]); --m) std::swap(c[m], c[m - 1]);  // at most num_lanes
    }
  }
}

// Marks the nodes on the hinted sequence's path (as far as it is admissible).
void LaneTree::mark_hint(int T, const std::vector<int>* hint) {
  if (!hint || static_cast<int>(hint->size()) != T) return;
  nodes_[0].on_hint = true;
  for (int on = 0; nodes_[static_cast<size_t>(on)].depth < T;) {
    const LaneTreeNode& n = nodes_[static_cast<size_t>(on)];
    const int want = (*hint)[static_cast<size_t>(n.depth)];
    int next = -1;
    for (int c = 0; c < n.num_children; ++c)
      if (nodes_[static_cast<size_t>(n.first_child + c)].command == want) next = n.first_child + c;
    if (next < 0) return;
    nodes_[static_cast<size_t>(next)].on_hint = true;
    on = next;
  }
}

void LaneTree::commands(int leaf, std::vector<int>* u_l) const {
  const int T = node(leaf).depth;
  u_l->assign(static_cast<size_t>(T), 0);
  for (int i = leaf; node(i).parent >= 0; i = node(i).parent)
    (*u_l)[static_cast<size_t>(node(i).depth - 1)] = node(i).command;
}

}  // namespace gnep::planner::detail
