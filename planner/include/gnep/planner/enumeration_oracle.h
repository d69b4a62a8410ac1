// Exhaustive-enumeration oracle for tiny MIQPs (tests only): every assignment
// of the integer variables is visited, depth first in variable order; a
// partial assignment is abandoned only when bound propagation over the rows
// proves it infeasible (never on cost). Each complete assignment leaves a
// strictly convex QP in the continuous variables, solved exactly.
// Knows nothing of the MPC's structure: it works on any Miqp whose QPs are
// strictly convex once the integers are fixed.
#pragma once

#include "gnep/planner/miqp.h"
#include "gnep/planner/solver.h"

namespace gnep::planner {

// node_limit caps the complete assignments (leaves) visited.
MiqpResult solve_by_enumeration(const Miqp& miqp, const SolverSettings& settings = {});

}  // namespace gnep::planner
