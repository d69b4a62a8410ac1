#include "gnep/cosim/output/trajectory_log.h"

#include <iomanip>

#include "gnep/cosim/output/atomic_file.h"

namespace gnep::cosim {

const char* TrajectoryLog::header() {
  return "time_s,vehicle,role,s_m,l_lanes,x_m,y_m,speed_mps,accel_mps2,heading_rel_road_rad,"
         "lane_index,sumo_fuel_mg_per_s\n";
}

TrajectoryLog::TrajectoryLog() { rows_ << std::setprecision(10) << header(); }

void TrajectoryLog::record(const TrafficSnapshot& snapshot) {
  for (const auto& v : snapshot.vehicles) {
    rows_ << snapshot.time_s << ',' << v.id << ',' << role_name(v.role) << ',' << v.pose.s_m << ',' << v.pose.l_lanes
          << ',' << v.centre.x_m << ',' << v.centre.y_m << ',' << v.speed_mps << ',' << v.accel_mps2 << ','
          << v.heading_rel_road_rad << ',' << v.lane_index << ',' << v.sumo_fuel_mg_per_s << '\n';
  }
}

void TrajectoryLog::write(const std::filesystem::path& file) const { write_file_atomically(file, rows_.str()); }

}  // namespace gnep::cosim
