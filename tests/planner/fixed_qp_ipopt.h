#pragma once
// The continuous QP of a MIQP with its integer variables fixed, solved by
// Ipopt through its C++ interface (TNLP): an interior-point method on the
// Big-M MIQP itself, sharing nothing with our branch-and-bound (its
// condensing, its QP core, its tree) or with the enumeration oracle's leaf QP.
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "gnep/planner/miqp.h"

namespace gnep::planner::testing {

class FixedIntegerTnlp final : public Ipopt::TNLP {
 public:
  FixedIntegerTnlp(const Miqp& m, const std::vector<double>& values) : m_(m), lower_(m.var_lower), upper_(m.var_upper) {
    for (int i = 0; i < m.num_variables(); ++i)
      if (m.variable_types[i] != VariableType::kContinuous) lower_[i] = upper_[i] = std::round(values[i]);
    jac_ = merged(m.rows);
    hess_ = merged(m.hessian);
  }
  double objective() const { return objective_; }
  const std::vector<double>& x() const { return x_; }
  bool solved() const { return solved_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = m_.num_variables();
    m = m_.num_rows();
    nnz_jac = static_cast<Ipopt::Index>(jac_.size());
    nnz_h = static_cast<Ipopt::Index>(hess_.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      xl[i] = finite(lower_[i]);
      xu[i] = finite(upper_[i]);
    }
    for (Ipopt::Index r = 0; r < m; ++r) {
      gl[r] = finite(m_.row_lower[r]);
      gu[r] = finite(m_.row_upper[r]);
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                          bool, Ipopt::Number*) override {
    for (Ipopt::Index i = 0; i < n; ++i) x[i] = std::clamp(0.0, lower_[i], upper_[i]);
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = m_.objective(std::vector<double>(x, x + n));
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    for (Ipopt::Index i = 0; i < n; ++i) g[i] = m_.linear[i];
    for (const auto& [rc, v] : hess_) {
      g[rc.first] += v * x[rc.second];
      if (rc.first != rc.second) g[rc.second] += v * x[rc.first];
    }
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    for (Ipopt::Index r = 0; r < m; ++r) g[r] = 0.0;
    for (const auto& [rc, v] : jac_) g[rc.first] += v * x[rc.second];
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* row,
                  Ipopt::Index* col, Ipopt::Number* values) override {
    size_t i = 0;
    for (const auto& [rc, v] : jac_) {
      if (values)
        values[i] = v;
      else {
        row[i] = rc.first;
        col[i] = rc.second;
      }
      ++i;
    }
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index, const Ipopt::Number*,
              bool, Ipopt::Index, Ipopt::Index* row, Ipopt::Index* col, Ipopt::Number* values) override {
    size_t i = 0;
    for (const auto& [rc, v] : hess_) {
      if (values)
        values[i] = obj_factor * v;
      else {
        row[i] = rc.first;
        col[i] = rc.second;
      }
      ++i;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number f, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solved_ = status == Ipopt::SUCCESS;
    x_.assign(x, x + n);
    objective_ = f;
  }

 private:
  static double finite(double v) { return std::isinf(v) ? (v > 0 ? 1e20 : -1e20) : v; }
  // Duplicates summed, as the Miqp defines them.
  static std::vector<std::pair<std::pair<int, int>, double>> merged(const std::vector<Triplet>& t) {
    std::map<std::pair<int, int>, double> sum;
    for (const Triplet& e : t) sum[{e.row, e.col}] += e.value;
    return {sum.begin(), sum.end()};
  }

  const Miqp& m_;
  std::vector<double> lower_, upper_;
  std::vector<std::pair<std::pair<int, int>, double>> jac_, hess_;
  double objective_ = 0.0;
  std::vector<double> x_;
  bool solved_ = false;
};

// Optimum of the QP at the given integer values (one entry per variable, the
// integer ones read); NaN when Ipopt does not converge. Two defaults of Ipopt
// are off: it relaxes bounds by 1e-8 (the slack prices of (5a), up to 1e5,
// turn that into an objective 1e-3 too low), and it scales the problem by its
// largest gradients (those prices again), which leaves objectives near zero
// 2e-6 off; unscaled at tol 1e-10 it agrees with the exact optimum to ~1e-10.
inline double ipopt_fixed_integer_optimum(const Miqp& m, const std::vector<double>& values) {
  Ipopt::SmartPtr<FixedIntegerTnlp> nlp = new FixedIntegerTnlp(m, values);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetIntegerValue("max_iter", 3000);
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("nlp_scaling_method", "none");
  if (app->Initialize() != Ipopt::Solve_Succeeded) return std::nan("");
  app->OptimizeTNLP(nlp);
  return nlp->solved() ? nlp->objective() : std::nan("");
}

}  // namespace gnep::planner::testing
