#pragma once
// What the MPC planners leave behind besides trajectories: the closed-loop
// cost of every CAV at every planning step (closed_loop_cost.csv, the paper's
// Fig. 4) and, when asked, every intention shared over V2V (intentions.csv,
// Fig. 6). Both written once, atomically.
#include <filesystem>
#include <map>
#include <sstream>
#include <vector>

#include "gnep/cosim/loop/controller.h"

namespace gnep::cosim {

class IntentionLog {
 public:
  IntentionLog();
  // Records the intentions not recorded yet (a new planning step).
  void record(const std::vector<SharedIntention>& intentions);
  void write(const std::filesystem::path& file) const;

 private:
  std::ostringstream rows_;
  std::map<std::string, double> last_plan_time_s_;
};

void write_cost_history(const std::filesystem::path& file, const std::vector<CostSample>& costs);

}  // namespace gnep::cosim
