#include "gnep/cosim/output/plan_log.h"

#include <iomanip>

#include "gnep/cosim/output/atomic_file.h"

namespace gnep::cosim {

IntentionLog::IntentionLog() { rows_ << std::setprecision(10) << "plan_time_s,vehicle,k,time_s,s_m,l_lanes\n"; }

void IntentionLog::record(const std::vector<SharedIntention>& intentions) {
  for (const auto& intention : intentions) {
    auto last = last_plan_time_s_.find(intention.id);
    if (last != last_plan_time_s_.end() && last->second == intention.plan_time_s) continue;
    last_plan_time_s_[intention.id] = intention.plan_time_s;
    for (std::size_t k = 0; k < intention.poses.size(); ++k) {
      rows_ << intention.plan_time_s << ',' << intention.id << ',' << k << ','
            << intention.plan_time_s + static_cast<double>(k) * intention.dt_s << ',' << intention.poses[k].s_m << ','
            << intention.poses[k].l_lanes << '\n';
    }
  }
}

void IntentionLog::write(const std::filesystem::path& file) const { write_file_atomically(file, rows_.str()); }

void write_cost_history(const std::filesystem::path& file, const std::vector<CostSample>& costs) {
  std::ostringstream out;
  out << std::setprecision(10) << "time_s,vehicle,cost\n";
  for (const auto& c : costs) out << c.time_s << ',' << c.id << ',' << c.cost << '\n';
  write_file_atomically(file, out.str());
}

}  // namespace gnep::cosim
