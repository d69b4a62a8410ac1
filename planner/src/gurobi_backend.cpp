// Gurobi backend on the Big-M MIQP (C API). Compiled only where CMake finds
// Gurobi; NOT compiled or tested on the project machines (no Gurobi there).
#include "gnep/planner/gurobi_backend.h"

#include <chrono>
#include <cmath>

extern "C" {
#include <gurobi_c.h>
}

namespace gnep::planner {

bool gurobi_available() { return true; }

MiqpResult solve_with_gurobi(const Miqp& m, const SolverOptions& s) {
  const auto start = std::chrono::steady_clock::now();
  MiqpResult res;
  GRBenv* env = nullptr;
  GRBmodel* model = nullptr;
  auto fail = [&](const char* what) {
    res.info.status = SolveStatus::kNumericalError;
    res.info.message = std::string("Gurobi: ") + what + (env ? std::string(": ") + GRBgeterrormsg(env) : "");
  };
  if (GRBloadenv(&env, nullptr) != 0) {
    fail("cannot start an environment");
    return res;
  }
  GRBsetintparam(env, "OutputFlag", s.verbosity > 0 ? 1 : 0);
  if (std::isfinite(s.time_limit_s)) GRBsetdblparam(env, "TimeLimit", s.time_limit_s);
  GRBsetdblparam(env, "MIPGap", s.relative_gap);
  GRBsetdblparam(env, "MIPGapAbs", s.absolute_gap);
  const int n = m.num_variables();
  std::vector<char> types(static_cast<size_t>(n));
  std::vector<double> lb(m.var_lower), ub(m.var_upper);
  for (int i = 0; i < n; ++i) {
    types[i] = m.variable_types[i] == VariableType::kContinuous ? GRB_CONTINUOUS
               : m.variable_types[i] == VariableType::kBinary   ? GRB_BINARY
                                                                : GRB_INTEGER;
    if (std::isinf(lb[i])) lb[i] = -GRB_INFINITY;
    if (std::isinf(ub[i])) ub[i] = GRB_INFINITY;
  }
  std::vector<double> obj(m.linear);
  bool ok = GRBnewmodel(env, &model, "gnep", n, obj.data(), lb.data(), ub.data(), types.data(), nullptr) == 0;
  ok = ok && GRBsetdblattr(model, "ObjCon", m.constant) == 0;
  for (const Triplet& t : m.hessian) {  // 0.5 x'Hx from the lower triangle
    int r = t.row, c = t.col;
    double v = t.row == t.col ? 0.5 * t.value : t.value;
    ok = ok && GRBaddqpterms(model, 1, &r, &c, &v) == 0;
  }
  std::vector<std::vector<int>> idx(static_cast<size_t>(m.num_rows()));
  std::vector<std::vector<double>> val(static_cast<size_t>(m.num_rows()));
  for (const Triplet& t : m.rows) {
    idx[t.row].push_back(t.col);
    val[t.row].push_back(t.value);
  }
  for (int r = 0; r < m.num_rows() && ok; ++r) {
    const int nz = static_cast<int>(idx[r].size());
    const double lo = m.row_lower[r], up = m.row_upper[r];
    if (lo == up)
      ok = GRBaddconstr(model, nz, idx[r].data(), val[r].data(), GRB_EQUAL, lo, nullptr) == 0;
    else {
      if (!std::isinf(lo))
        ok = GRBaddconstr(model, nz, idx[r].data(), val[r].data(), GRB_GREATER_EQUAL, lo, nullptr) == 0;
      if (ok && !std::isinf(up))
        ok = GRBaddconstr(model, nz, idx[r].data(), val[r].data(), GRB_LESS_EQUAL, up, nullptr) == 0;
    }
  }
  if (!ok || GRBoptimize(model) != 0) {
    fail("model build or optimize failed");
  } else {
    int status = 0, count = 0;
    GRBgetintattr(model, "Status", &status);
    GRBgetintattr(model, "SolCount", &count);
    if (count > 0) {
      res.x.resize(static_cast<size_t>(n));
      GRBgetdblattrarray(model, "X", 0, n, res.x.data());
      res.info.objective = m.objective(res.x);
      GRBgetdblattr(model, "ObjBound", &res.info.bound);
      res.info.gap = std::max(0.0, res.info.objective - res.info.bound) / std::max(1.0, std::abs(res.info.objective));
    }
    double nodes = 0;
    GRBgetdblattr(model, "NodeCount", &nodes);
    res.info.nodes = static_cast<int64_t>(nodes);
    if (status == GRB_OPTIMAL)
      res.info.status = SolveStatus::kOptimal;
    else if (status == GRB_INFEASIBLE)
      res.info.status = SolveStatus::kInfeasible;
    else if (status == GRB_TIME_LIMIT)
      res.info.status = count > 0 ? SolveStatus::kTimeLimitWithIncumbent : SolveStatus::kTimeLimitNoIncumbent;
    else if (status == GRB_NODE_LIMIT)
      res.info.status = count > 0 ? SolveStatus::kNodeLimitWithIncumbent : SolveStatus::kNodeLimitNoIncumbent;
    else
      fail("unexpected status");
  }
  if (model) GRBfreemodel(model);
  GRBfreeenv(env);
  res.info.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace gnep::planner
