// The vehicle constants the planner's model and the tracker's plant share:
// one home, so that the two cannot drift apart.
#pragma once

namespace gnep::core {

// Wheelbase L (m): the Mazda CX-7, the paper's ViL car, 2.75 m by the
// manufacturer's specification. The tracker's bicycle model (20) and its
// NMPC use it (the paper splits it L_m = L_p = L / 2).
inline constexpr double kDefaultWheelbase_m = 2.75;

// Powertrain lag tau of (6) and (20d) (s). The paper gives no value; 0.5 s is
// our choice, a typical first-order lag of passenger-car acceleration
// tracking (0.3-0.6 s). The planner's model (6) and the tracked plant (20d)
// start from the same value, so that they differ only by noise and the
// lateral model.
inline constexpr double kDefaultPowertrainLag_s = 0.5;

}  // namespace gnep::core
