// Internal: the condensed longitudinal QP (condensed_qp.h) solved by the dual
// active-set method of Goldfarb and Idnani, as DenseQp (dense_qp.h), but made
// for the branch-and-bound's hot path:
//  - nothing is allocated once the workspace has its size: it is sized per
//    problem shape and reused across nodes and solves; rows live in a pool
//    with stack discipline (a child's rows are its parent's plus a few), and
//    the iterate is saved and restored through snapshots, so a child starts
//    from its parent's factorisation and active set without a copy of the rows;
//  - rows are typed (a bound on u_k, or a speed or position row of step k,
//    plus at most one slack), so the slacks of all rows come from one O(T)
//    pass over the trajectory instead of a dense product, and a row's
//    products with J touch only its nonzeros;
//  - plane rotations use sqrt(a^2 + b^2), not hypot: the entries are far
//    from overflow, and hypot's care costs as much as the rotation itself;
//  - H's inverse factor J0 = L^-T is computed once per shape.
// Every active-set change is a rank-one update of J and R (plane rotations),
// never a refactorisation.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <limits>
#include <vector>

#include "condensed_qp.h"
#include "gnep/planner/dense_qp.h"

namespace gnep::planner::detail {

enum class RowKind : int8_t {
  kSlackOnly,  // eps >= rhs
  kCommand,    // sign u_k (+ eps) >= rhs
  kSpeed,      // sign V_k u (+ eps) >= rhs: the input-driven part of v_k
  kPosition,   // sign S_k u (+ eps) >= rhs: the input-driven part of s_k
};

struct QpRow {
  RowKind kind = RowKind::kSlackOnly;
  int k = 0;
  double sign = 1.0;
  int slack = -1;  // index of the eps with coefficient +1; -1: none
  double rhs = 0.0;
};

class LongitudinalQp {
 public:
  struct Snapshot {
    Eigen::MatrixXd J, R;
    Eigen::VectorXd x, u;
    Eigen::VectorXi active;
    std::vector<double> traj_s, traj_v;
    std::vector<char> is_active;
    int q = 0, m = 0;
    double f = 0.0;
  };

  // Sizes the workspace for a shape and factors its H.
  void set_shape(const LongitudinalShape& shape, DenseQpSettings settings = {});
  bool convex() const { return convex_; }

  // The unconstrained optimum of 0.5 y'Hy + g'y; no rows.
  void start(const Eigen::VectorXd& g);
  // Appends a row (not yet enforced: the next solve() enforces it).
  void add_row(const QpRow& row);
  int num_rows() const { return m_; }

  // Resumes the iterations until every row holds or the objective reaches
  // `cutoff` (same statuses as DenseQp).
  QpStatus solve(double cutoff = std::numeric_limits<double>::infinity());

  double objective() const { return f_; }
  const Eigen::VectorXd& y() const { return x_; }
  // S_k u and V_k u at the iterate (valid after solve() returned Optimal).
  double position_part(int k) const { return traj_s_[static_cast<size_t>(k)]; }
  double speed_part(int k) const { return traj_v_[static_cast<size_t>(k)]; }

  void save(Snapshot* s) const;
  // Back to a saved iterate; rows added since are dropped.
  void restore(const Snapshot& s);

 private:
  struct StoredRow {
    RowKind kind;
    int k;
    int slack;
    double sign_n;   // sign / ||row||
    double slack_n;  // 1 / ||row|| when there is a slack
    double rhs_n;    // rhs / ||row||
    double tol;      // violation tolerance
  };

  void update_trajectory();
  double value(const StoredRow& r) const;  // normalised row value minus rhs at x
  double dot(const StoredRow& r, const Eigen::VectorXd& v) const;
  void transposed_product(const StoredRow& r);  // d = J' n
  int most_violated();
  bool add_active(int p);
  void drop_active(int position);
  void rotate_columns(int a, int b, double c, double s);

  DenseQpSettings settings_;
  int T_ = 0, n_ = 0;
  bool convex_ = false;
  Eigen::Matrix3d lon_A_;  // [s, v, a] block of the discrete model
  Eigen::Vector3d lon_B_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> S_, V_;
  std::vector<double> s_norm2_, v_norm2_;
  Eigen::MatrixXd H_, J0_;
  Eigen::VectorXd g_;

  std::vector<StoredRow> rows_;
  std::vector<char> is_active_;
  int m_ = 0;
  Eigen::MatrixXd J_, R_;
  Eigen::VectorXd x_, u_;
  Eigen::VectorXi active_;
  std::vector<double> traj_s_, traj_v_;
  int q_ = 0;
  double f_ = 0.0;
  Eigen::VectorXd d_, z_, r_, hx_;  // scratch
};

}  // namespace gnep::planner::detail
