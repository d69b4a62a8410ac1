// The search before issue 11 (bnb-classic): sequences one by one, a DenseQp
// copied per child. Kept selectable so that bench_planner and a run can
// compare it with the shared-work search of branch_and_bound.cpp on the same
// machine in one session; to be removed once that one has been proven in
// closed loop.
#include "gnep/planner/branch_and_bound.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "condensed_qp.h"
#include "gnep/core/thread_clock.h"
#include "lane_sequences.h"
#include "search_limits.h"

namespace gnep::planner {

namespace {

using detail::CondensedLongitudinal;
using detail::LaneSequence;

// One (neighbour, step) of lateral overlap: the ego must be behind
// (s_k - eps_3 <= behind_limit) or ahead (s_k + eps_3 >= ahead_limit).
struct Disjunction {
  int neighbour = 0;
  int k = 0;
  double behind_limit = 0.0;
  double ahead_limit = 0.0;
  Side hint = Side::kNone;
};

class Search {
 public:
  Search(const MpcProblem& pb, const SolverOptions& s, const WarmStart* warm) : pb_(pb), limits_(s), warm_(warm) {}

  MpcSolution run() {
    MpcSolution sol;
    if (reject_invalid(pb_, sol.info)) return sol;
    cond_ = detail::condense(pb_);
    sequences_ = detail::admissible_lane_sequences(pb_);
    read_hints();
    DenseQp root(cond_.H, cond_.g);
    detail::add_base_constraints(cond_, pb_, root);
    if (root.solve() != QpStatus::kOptimal) {
      limits_.root_failed();
      sol.info.message = "the collision-free root QP failed";
      return finish(sol);
    }
    ++qp_solves_;
    const double root_value = root.objective() + cond_.constant;
    for (int index : sequence_order()) {
      const LaneSequence& seq = sequences_[index];
      const double crude_bound = seq.lateral_cost + root_value;
      if (stopped()) {
        open_bound_ = std::min(open_bound_, crude_bound);
        continue;
      }
      if (crude_bound >= prune_threshold()) {
        pruned_bound_ = std::min(pruned_bound_, crude_bound);
        continue;
      }
      search_sequence(index, root);
    }
    return finish(sol);
  }

 private:
  // Hints from the warm start, by neighbour id.
  void read_hints() {
    const int T = pb_.params.horizon_steps;
    hints_.assign(pb_.neighbours.size(), std::vector<Side>(T + 1, Side::kNone));
    if (!warm_) return;
    for (size_t j = 0; j < pb_.neighbours.size(); ++j)
      for (size_t w = 0; w < warm_->neighbour_ids.size() && w < warm_->sides.size(); ++w) {
        if (warm_->neighbour_ids[w] != pb_.neighbours[j].id) continue;
        for (int k = 0; k <= T && k < static_cast<int>(warm_->sides[w].size()); ++k) hints_[j][k] = warm_->sides[w][k];
      }
  }

  // Cheapest lateral cost first; the warm start's sequence before all.
  std::vector<int> sequence_order() const {
    std::vector<int> order(sequences_.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return sequences_[a].lateral_cost < sequences_[b].lateral_cost; });
    if (warm_) {
      auto it = std::find_if(order.begin(), order.end(), [&](int i) { return sequences_[i].u_l == warm_->u_l; });
      if (it != order.end()) std::rotate(order.begin(), it, it + 1);
    }
    return order;
  }

  double prune_threshold() const { return limits_.prune_threshold(incumbent_); }

  bool stopped() { return limits_.stopped(nodes_); }

  void search_sequence(int index, const DenseQp& root) {
    const LaneSequence& seq = sequences_[index];
    const int T = pb_.params.horizon_steps;
    std::vector<Disjunction> disj;
    for (size_t j = 0; j < pb_.neighbours.size(); ++j) {
      const NeighbourTrajectory& nb = pb_.neighbours[j];
      const ObstacleGeometry g = obstacle_geometry(pb_, static_cast<int>(j));
      for (int k = 1; k <= T; ++k) {
        if (std::abs(seq.l[k] - nb.l_lane[k]) >= g.half_band_lane) continue;
        const int jj = static_cast<int>(j);
        disj.push_back({jj, k, nb.s_m[k] - collision_reach(pb_, jj, k, GapSide::kBehind),
                        nb.s_m[k] + collision_reach(pb_, jj, k, GapSide::kAhead), hints_[j][k]});
      }
    }
    DenseQp node = root;
    for (int k = 0; k < T; ++k)
      if (seq.change[k] != 0) detail::add_lane_change_speed_row(cond_, pb_, k, seq.change[k], node);
    std::vector<Side> decided(disj.size(), Side::kNone);
    Context ctx{index, seq.lateral_cost + cond_.constant, disj, decided};
    explore(std::move(node), ctx, -kInf);
  }

  struct Context {
    int sequence;
    double offset;  // lateral cost + constant of the condensed objective
    const std::vector<Disjunction>& disj;
    std::vector<Side>& decided;
  };

  void explore(DenseQp qp, Context& ctx, double parent_bound) {
    if (stopped()) {
      open_bound_ = std::min(open_bound_, parent_bound);
      return;
    }
    ++nodes_;
    ++qp_solves_;
    const QpStatus st = qp.solve(prune_threshold() - ctx.offset);
    if (limits_.node_failed(st)) return;
    const double bound = qp.objective() + ctx.offset;
    if (st == QpStatus::kCutoff || bound >= prune_threshold()) {
      pruned_bound_ = std::min(pruned_bound_, bound);
      return;
    }
    const Eigen::VectorXd& y = qp.x();
    const double eps3 = y(cond_.slack(kSlackCollision));
    int branch = -1;
    double worst = 0.0;
    for (size_t i = 0; i < ctx.disj.size(); ++i) {
      if (ctx.decided[i] != Side::kNone) continue;
      const Disjunction& d = ctx.disj[i];
      const double s = cond_.position(y, d.k);
      const double v = std::min(s - eps3 - d.behind_limit, d.ahead_limit - s - eps3);
      if (v > 1e-9 * (1.0 + std::abs(d.ahead_limit)) && v > worst) {
        worst = v;
        branch = static_cast<int>(i);
      }
    }
    if (branch < 0) {
      record_incumbent(bound, y, ctx);
      return;
    }
    const Disjunction& d = ctx.disj[branch];
    const double s = cond_.position(y, d.k);
    Side first = d.hint;
    if (first == Side::kNone)
      first = (s - eps3 - d.behind_limit) < (d.ahead_limit - s - eps3) ? Side::kBehind : Side::kAhead;
    const Side second = first == Side::kBehind ? Side::kAhead : Side::kBehind;
    for (Side side : {first, second}) {
      if (bound >= prune_threshold()) {
        pruned_bound_ = std::min(pruned_bound_, bound);
        return;
      }
      const bool behind = side == Side::kBehind;
      // The first child copies the node; the last one takes it over.
      DenseQp child = side == first ? DenseQp(qp) : DenseQp(std::move(qp));
      detail::add_side_row(cond_, d.k, behind, behind ? d.behind_limit : d.ahead_limit, child);
      ctx.decided[branch] = side;
      explore(std::move(child), ctx, bound);
      ctx.decided[branch] = Side::kNone;
    }
  }

  void record_incumbent(double value, const Eigen::VectorXd& y, const Context& ctx) {
    if (value >= incumbent_) return;
    incumbent_ = value;
    best_y_ = y;
    best_sequence_ = ctx.sequence;
    const int T = pb_.params.horizon_steps;
    best_sides_.assign(pb_.neighbours.size(), std::vector<Side>(T + 1, Side::kNone));
    const double eps3 = y(cond_.slack(kSlackCollision));
    for (size_t i = 0; i < ctx.disj.size(); ++i) {
      const Disjunction& d = ctx.disj[i];
      Side side = ctx.decided[i];
      if (side == Side::kNone) {
        const double s = cond_.position(y, d.k);
        side = (s - eps3 - d.behind_limit) <= (d.ahead_limit - s - eps3) ? Side::kBehind : Side::kAhead;
      }
      best_sides_[d.neighbour][d.k] = side;
    }
  }

  MpcSolution finish(MpcSolution& sol) {
    detail::SearchLimits::Outcome o;
    o.found = best_sequence_ >= 0;
    o.no_lane_sequence = sequences_.empty();
    o.nodes = nodes_;
    o.qp_solves = qp_solves_;
    o.incumbent = incumbent_;
    o.least_other_bound = std::min(pruned_bound_, open_bound_);
    limits_.report(o, &sol.info);
    if (o.found) {
      const int T = pb_.params.horizon_steps;
      sol.u_a.assign(best_y_.data(), best_y_.data() + T);
      sol.u_l = sequences_[best_sequence_].u_l;
      for (int i = 0; i < kNumSlacks; ++i) sol.slacks[i] = best_y_(cond_.slack(i));
      sol.states = simulate(pb_, sol.u_a, sol.u_l);
      sol.sides = best_sides_;
    }
    sol.info.solve_time_s = limits_.elapsed();
    reject_non_finite(sol.info);
    return sol;
  }

  const MpcProblem& pb_;
  detail::SearchLimits limits_;
  const WarmStart* warm_;
  CondensedLongitudinal cond_;
  std::vector<LaneSequence> sequences_;
  std::vector<std::vector<Side>> hints_;
  double incumbent_ = kInf;
  Eigen::VectorXd best_y_;
  int best_sequence_ = -1;
  std::vector<std::vector<Side>> best_sides_;
  double pruned_bound_ = kInf;
  double open_bound_ = kInf;
  int64_t nodes_ = 0, qp_solves_ = 0;
};

}  // namespace

MpcSolution ClassicBranchAndBoundSolver::solve(const MpcProblem& problem, const WarmStart* warm) {
  const double cpu = settings_.measure_cpu_time ? core::thread_cpu_seconds() : 0.0;
  MpcSolution sol = Search(problem, settings_, warm).run();
  if (settings_.measure_cpu_time) sol.info.cpu_time_s = core::thread_cpu_seconds() - cpu;
  return sol;
}

}  // namespace gnep::planner
