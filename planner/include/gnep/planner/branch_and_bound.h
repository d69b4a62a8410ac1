// The default solver: an exact branch-and-bound for the Big-M MIQP of
// build_big_m_miqp(), exploiting its structure (DESIGN.md, "Notes on its
// structure"):
//
// 1. Lane sequences. Only the sequences admissible under (9) are enumerated
//    (none, one change at step k, change and back, ...). A sequence fixes the
//    lateral trajectory, the lateral cost, every lambda of (11a) and which
//    steps must respect (10) at v_low.
// 2. Orderings. What remains is, per neighbour and step of lateral overlap,
//    the ego behind (11b) or ahead (11c). We branch per step, not per interval
//    of overlap: with hard constraints a flip between consecutive overlapping
//    steps would need a relative displacement of 2L + 2d (16 m with the
//    defaults) in one 0.4 s step, far more than the 17 m/s * 0.4 s = 6.8 m the
//    speed bound allows, so one choice per interval would do; but the
//    collision slack eps_3 of (5a) makes a flip feasible at a price, so the
//    interval argument does not hold for the MIQP we must match. Per-step
//    branching stays cheap: a flip node's relaxation prices the flip (it
//    contains the dynamics and the bounds) and is pruned at once.
// 3. Each node is a strictly convex QP in y = [u_a, eps] solved by the dual
//    active-set method, warm-started from its parent (the child adds one row).
//    Only disjunctions the relaxed solution violates are branched on; when it
//    violates none the node is solved.
// 4. Bounds: a sequence's lateral cost plus the collision-free longitudinal
//    optimum orders the sequences and prunes them without a QP; every QP stops
//    as soon as its (monotone) dual objective passes the incumbent.
// 5. Incumbents: the warm start (the previous plan shifted in time) steers the
//    first dive, so the first leaf is usually the previous decision.
#pragma once

#include "gnep/planner/solver.h"

namespace gnep::planner {

class BranchAndBoundSolver final : public MpcSolver {
 public:
  explicit BranchAndBoundSolver(SolverSettings settings = {}) : settings_(settings) {}
  std::string name() const override { return "bnb"; }
  MpcSolution solve(const MpcProblem& problem, const WarmStart* warm = nullptr) override;

 private:
  SolverSettings settings_;
};

}  // namespace gnep::planner
