#pragma once
// The `sumo` reference planner: SUMO's own car-following (Krauss) and lane
// change (LC2013) models drive the CAVs, each with its speed preference as
// its desired (maximum) speed. None of the paper's tables has this row.
#include "gnep/cosim/loop/controller.h"

namespace gnep::cosim {

class SumoController final : public CavController {
 public:
  std::string name() const override { return "sumo"; }
  bool takes_over_cavs() const override { return false; }
  void start(const ControlSetup&) override {}
  std::vector<CavPoseCommand> advance(const TrafficSnapshot&, double) override { return {}; }
};

}  // namespace gnep::cosim
