// A position in the road frame of the planner: s (m along the road from the
// scenario's origin) and l (lane units: 0 = centre of the right lane, 1 =
// centre of the left lane, positive to the left of the direction of travel).
#pragma once

namespace gnep::core {

struct RoadPose {
  double s_m = 0.0;
  double l_lanes = 0.0;
};

}  // namespace gnep::core
