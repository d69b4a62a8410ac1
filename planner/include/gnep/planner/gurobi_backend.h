// Optional Gurobi backend on the Big-M MIQP (the paper's solver). Compiled
// only where CMake finds Gurobi (GNEP_HAVE_GUROBI); elsewhere it returns
// SolveStatus::kBackendUnavailable.
#pragma once

#include "gnep/planner/miqp.h"
#include "gnep/planner/solver.h"

namespace gnep::planner {

bool gurobi_available();
MiqpResult solve_with_gurobi(const Miqp& miqp, const SolverOptions& settings = {});

}  // namespace gnep::planner
