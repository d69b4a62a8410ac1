// Exhaustive-enumeration oracle for tiny MIQPs (tests only): every assignment
// of the integer variables is visited, depth first in variable order; a
// partial assignment is abandoned only when bound propagation over the rows
// proves it infeasible (never on cost). Each complete assignment leaves a
// strictly convex QP in the continuous variables, solved exactly.
// Knows nothing of the MPC's structure: it works on any Miqp whose QPs are
// strictly convex once the integers are fixed.
#pragma once

#include <memory>
#include <vector>

#include "gnep/planner/miqp.h"
#include "gnep/planner/solver.h"

namespace gnep::planner {

// node_limit caps the complete assignments (leaves) visited.
MiqpResult solve_by_enumeration(const Miqp& miqp, const SolverOptions& settings = {});

// One leaf of the enumeration on its own: the MIQP with every integer
// variable fixed, solved as the oracle solves its leaves (equalities and
// fixed variables eliminated by a null-space basis, the dense dual
// active-set QP on the rest). For checking another solver's decisions at
// given integer values; built once per MIQP, then solve() per assignment.
class FixedIntegerQp {
 public:
  explicit FixedIntegerQp(const Miqp& miqp);
  ~FixedIntegerQp();
  FixedIntegerQp(FixedIntegerQp&&) noexcept;
  FixedIntegerQp& operator=(FixedIntegerQp&&) noexcept;

  // `values`: one entry per variable; the integer variables' entries are the
  // assignment, the others are ignored. Status Optimal (objective and x),
  // Infeasible (a row over fixed variables alone fails, or the QP has no
  // point) or NumericalError.
  MiqpResult solve(const std::vector<double>& values) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gnep::planner
