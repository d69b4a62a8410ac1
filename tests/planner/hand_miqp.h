#pragma once
// A hand-sized MIQP shared by the solver tests:
//   min (x - 0.3)^2 + (y - 2.6)^2 + z,  x continuous, y integer in [0, 4],
//   z binary, subject to x + y <= 3 + 2 z.
// z = 0: y = 3 forces x <= 0 -> (0, 3): 0.09 + 0.16 = 0.25; y = 2, x = 0.3:
// 0.36. z = 1: y = 3, x = 0.3: 0.16 + 1. Optimum 0.25 at (0, 3, 0).
#include "gnep/planner/miqp.h"

namespace gnep::planner::testing {

inline Miqp hand_miqp() {
  Miqp m;
  m.add_variable("x", VariableType::kContinuous, -10, 10);
  m.add_variable("y", VariableType::kInteger, 0, 4);
  m.add_variable("z", VariableType::kBinary, 0, 1);
  m.hessian = {{0, 0, 2.0}, {1, 1, 2.0}};
  m.linear = {-0.6, -5.2, 1.0};
  m.constant = 0.09 + 6.76;
  const int r = m.add_row("cap", -kInf, 3.0);
  m.rows = {{r, 0, 1.0}, {r, 1, 1.0}, {r, 2, -2.0}};
  return m;
}

}  // namespace gnep::planner::testing
