#pragma once
// trajectories.csv: one row per vehicle per SUMO step, kept in memory and
// written once at the end (a run of 300 s with 5 vehicles is 15 000 rows).
#include <filesystem>
#include <sstream>
#include <string>

#include "gnep/cosim/sumo/traffic_snapshot.h"

namespace gnep::cosim {

class TrajectoryLog {
 public:
  TrajectoryLog();
  void record(const TrafficSnapshot& snapshot);
  void write(const std::filesystem::path& file) const;
  static const char* header();

 private:
  std::ostringstream rows_;
};

}  // namespace gnep::cosim
