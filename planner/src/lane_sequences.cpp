#include "lane_sequences.h"

#include <cstdlib>

namespace gnep::planner::detail {

namespace {

struct Enumerator {
  const MpcProblem& pb;
  Eigen::Matrix2d A;  // lateral block of the discrete model
  Eigen::Vector2d B;
  std::vector<LaneSequence> out;
  LaneSequence current;

  explicit Enumerator(const MpcProblem& p) : pb(p) {
    const LinearModel d = discretize_zoh(p.params.model, p.params.dt_s);
    A = d.A.block<2, 2>(kL, kL);
    B = d.B.block<2, 1>(kL, kUl);
  }

  void run() {
    const int T = pb.params.horizon_steps;
    current.u_l.assign(T, 0);
    current.change.assign(T, 0);
    current.l.assign(T + 1, 0.0);
    visit(0, Eigen::Vector2d(pb.x0(kL), pb.x0(kLdot)), pb.previous_lane_command);
  }

  void visit(int k, const Eigen::Vector2d& lat, int prev) {
    const int T = pb.params.horizon_steps;
    current.l[k] = lat(0);
    if (k == T) {
      out.push_back(current);
      finish_cost(out.back());
      return;
    }
    const double bound = 1.0 + pb.params.lane_tolerance;
    for (int u = 0; u < pb.params.num_lanes; ++u) {
      const double du = u - prev, l = lat(0);
      if (du + l - prev > bound || prev - du - l > bound) continue;  // (9a), (9b)
      if (pb.hold_lane && u != prev) continue;
      current.u_l[k] = u;
      current.change[k] = std::abs(u - prev);
      visit(k + 1, A * lat + B * u, u);
    }
  }

  void finish_cost(LaneSequence& s) const {
    const CostWeights& q = pb.params.weights;
    const double lref = pb.params.reference_lane;
    const int T = pb.params.horizon_steps;
    double J = 0.0;
    for (int k = 0; k < T; ++k)
      J += q.lane * ((s.l[k] - lref) * (s.l[k] - lref) + (s.u_l[k] - lref) * (s.u_l[k] - lref));
    J += q.terminal_lane * (s.l[T] - lref) * (s.l[T] - lref);
    s.lateral_cost = J;
  }
};

}  // namespace

std::vector<LaneSequence> admissible_lane_sequences(const MpcProblem& problem) {
  Enumerator e(problem);
  e.run();
  return std::move(e.out);
}

}  // namespace gnep::planner::detail
