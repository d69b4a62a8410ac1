// Reference backend: Bonmin (COIN-OR) through its C++ TMINLP interface, on the
// Big-M MIQP, algorithm B-BB only (NLP-based branch-and-bound with Ipopt).
// B-QG/B-Hyb are not offered: they give wrong answers on this problem.
// Exact derivatives: constant Jacobian and constant Hessian (it is a QP).
#pragma once

#include <string>

#include "gnep/planner/miqp.h"
#include "gnep/planner/solver.h"

namespace gnep::planner {

struct BonminOptions {
  // bonmin.node_comparison: best-bound proves optimality with fewest nodes.
  std::string node_comparison = "best-bound";
  // bonmin.variable_selection: most-fractional (no reliability or strong
  // branching, which misbehave here).
  std::string variable_selection = "most-fractional";
  // Ipopt tolerance (relative). Tight, so the optimum agrees to 1e-6.
  double ipopt_tol = 1e-9;
  double integer_tolerance = 1e-8;
  // Re-solve the QP at the rounded integers of the B-BB solution (Ipopt,
  // tolerance polish_tol, no bound relaxation) and report that point: B-BB's
  // own point carries Big-M slop of M * integer_tolerance.
  bool polish = true;
  double polish_tol = 1e-10;
};

MiqpResult solve_with_bonmin(const Miqp& miqp, const SolverOptions& settings = {}, const BonminOptions& options = {});

}  // namespace gnep::planner
