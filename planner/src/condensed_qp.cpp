#include "condensed_qp.h"

#include "horizon_response.h"

namespace gnep::planner::detail {

namespace {

// Adds w (a + r'y)^2 to the objective (r a row over y).
void add_square(CondensedLongitudinal& c, double w, double a, const Eigen::VectorXd& r) {
  if (w == 0.0) return;
  c.H.noalias() += 2.0 * w * r * r.transpose();
  c.g += 2.0 * w * a * r;
  c.constant += w * a * a;
}

}  // namespace

CondensedLongitudinal condense(const MpcProblem& pb) {
  const MpcParams& p = pb.params;
  const int T = p.horizon_steps, n = T + 3;
  const HorizonResponse resp(pb);
  CondensedLongitudinal c;
  c.T = T;
  c.H = Eigen::MatrixXd::Zero(n, n);
  c.g = Eigen::VectorXd::Zero(n);
  c.S = Eigen::MatrixXd::Zero(T + 1, T);
  c.V = Eigen::MatrixXd::Zero(T + 1, T);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(T + 1, T);
  c.s_free.resize(T + 1);
  c.v_free.resize(T + 1);
  Eigen::VectorXd a_free(T + 1);
  for (int k = 0; k <= T; ++k) {
    c.s_free(k) = resp.free[k](kS);
    c.v_free(k) = resp.free[k](kV);
    a_free(k) = resp.free[k](kA);
    for (int j = 0; j < k; ++j) {
      c.S(k, j) = resp.gain(k, j, kS, kUa);
      c.V(k, j) = resp.gain(k, j, kV, kUa);
      A(k, j) = resp.gain(k, j, kA, kUa);
    }
  }
  auto row = [&](const Eigen::MatrixXd& M, int k) {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
    r.head(T) = M.row(k).transpose();
    return r;
  };
  const CostWeights& q = p.weights;
  for (int k = 0; k < T; ++k) {
    add_square(c, q.speed, c.v_free(k) - pb.v_ref_mps, row(c.V, k));
    add_square(c, q.accel, a_free(k), row(A, k));
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e(k) = 1.0;
    add_square(c, q.accel, 0.0, e);  // u_a,k^2
  }
  add_square(c, q.terminal_position, c.s_free(T) - pb.s_ref_m, row(c.S, T));
  add_square(c, q.terminal_speed, c.v_free(T) - pb.v_ref_mps, row(c.V, T));
  add_square(c, q.terminal_accel, a_free(T), row(A, T));
  const SlackWeights& w = p.slack_weights;
  const double lin[kNumSlacks] = {w.lane_speed, w.speed_bound, w.collision};
  for (int i = 0; i < kNumSlacks; ++i) {
    c.g(c.slack(i)) += lin[i];
    c.H(c.slack(i), c.slack(i)) += 2.0 * w.quadratic;
  }
  return c;
}

void add_base_constraints(const CondensedLongitudinal& c, const MpcProblem& pb, DenseQp& qp) {
  const MpcParams& p = pb.params;
  const int T = c.T, n = c.num_variables();
  Eigen::VectorXd r(n);
  for (int k = 0; k < T; ++k) {
    r.setZero();
    r(k) = 1.0;
    qp.add_constraint(r, p.u_a_min_mps2);
    qp.add_constraint(-r, -p.u_a_max_mps2);
  }
  for (int k = 1; k <= T; ++k) {  // v_min - eps_2 <= v_k <= v_max + eps_2
    r.setZero();
    r.head(T) = c.V.row(k).transpose();
    r(c.slack(kSlackSpeedBound)) = 1.0;
    qp.add_constraint(r, p.v_min_mps - c.v_free(k));
    r.head(T) = -c.V.row(k).transpose();
    qp.add_constraint(r, c.v_free(k) - p.v_max_mps);
  }
  for (int i = 0; i < kNumSlacks; ++i) {
    r.setZero();
    r(c.slack(i)) = 1.0;
    qp.add_constraint(r, 0.0);
  }
  const double vlow = p.lane_change_min_speed_mps, gamma = p.lane_change_speed_tolerance;
  for (int k = 0; k < T; ++k) {  // (10) with Delta u = 0: v_k + eps_1 >= -gamma v_low
    r.setZero();
    r.head(T) = c.V.row(k).transpose();
    r(c.slack(kSlackLaneSpeed)) = 1.0;
    qp.add_constraint(r, -gamma * vlow - c.v_free(k));
  }
}

void add_lane_change_speed_row(const CondensedLongitudinal& c, const MpcProblem& pb, int k,
                               int change, DenseQp& qp) {
  const MpcParams& p = pb.params;
  Eigen::VectorXd r = Eigen::VectorXd::Zero(c.num_variables());
  r.head(c.T) = c.V.row(k).transpose();
  r(c.slack(kSlackLaneSpeed)) = 1.0;
  qp.add_constraint(r, p.lane_change_min_speed_mps * (change - p.lane_change_speed_tolerance) -
                           c.v_free(k));
}

void add_side_row(const CondensedLongitudinal& c, int k, bool behind, double limit_m,
                  DenseQp& qp) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(c.num_variables());
  r(c.slack(kSlackCollision)) = 1.0;
  if (behind) {  // -s_k + eps_3 >= -limit
    r.head(c.T) = -c.S.row(k).transpose();
    qp.add_constraint(r, c.s_free(k) - limit_m);
  } else {  // s_k + eps_3 >= limit
    r.head(c.T) = c.S.row(k).transpose();
    qp.add_constraint(r, limit_m - c.s_free(k));
  }
}

}  // namespace gnep::planner::detail
