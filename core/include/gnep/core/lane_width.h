// The lane width every module assumes unless it is told the road's own.
#pragma once

namespace gnep::core {

// SUMO's default lane width (netconvert --default.lanewidth, 3.2 m), which
// sumo_nets/two_lane uses for both lanes. The planner converts vehicle widths
// to lane units with it, the SiL tracker lateral displacement, the car
// emulator its road; all of them must agree with the net the run loads.
inline constexpr double kDefaultLaneWidth_m = 3.2;

}  // namespace gnep::core
