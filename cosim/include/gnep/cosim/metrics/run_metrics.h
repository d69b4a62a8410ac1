#pragma once
// The figures of one run, recorded step by step: per CAV the energy by the
// fuel model (17) and by SUMO's emission model, its travel time over the
// scenario's distance, its smallest bumper-to-bumper gap to any laterally
// overlapping vehicle; and collisions, from SUMO and from our rectangle check.
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "gnep/cosim/loop/controller.h"
#include "gnep/cosim/metrics/fuel_model.h"
#include "gnep/cosim/sumo/sumo_connection.h"
#include "gnep/cosim/sumo/traffic_snapshot.h"

namespace gnep::cosim {

struct CavMetrics {
  double speed_preference_mps = 0.0;  // drawn from the seed in a mixed pattern
  double start_s_m = 0.0;
  double end_s_m = 0.0;
  double energy_g = 0.0;
  double energy_sumo_g = 0.0;
  bool reached_end = false;
  double travel_time_s = std::numeric_limits<double>::quiet_NaN();
  double min_gap_m = std::numeric_limits<double>::infinity();
};

struct CollisionEvent {
  double time_s = 0.0;
  std::string first;
  std::string second;
  std::string source;  // "sumo" or "geometric"
};

class RunMetrics {
 public:
  RunMetrics(const std::vector<CavSpec>& cavs, FuelModelParams fuel, double lane_width_m);

  // The first snapshot after the vehicles departed: the clock of travel times starts here.
  void start(const TrafficSnapshot& initial);
  // A step of dt_s ended at snapshot.time_s.
  void record_step(const TrafficSnapshot& snapshot, double dt_s, const std::vector<SumoCollision>& sumo);

  bool all_reached_end() const;
  const std::map<std::string, CavMetrics>& cavs() const { return cavs_; }
  const std::vector<CollisionEvent>& collisions() const { return events_; }
  int collision_count(const std::string& source) const;
  double start_time_s() const { return start_time_s_; }

 private:
  using Pair = std::pair<std::string, std::string>;
  void record_cav(const VehicleState& cav, const TrafficSnapshot& snapshot, double dt_s);
  void record_geometric_collisions(const TrafficSnapshot& snapshot);
  void record_sumo_collisions(double time_s, const std::vector<SumoCollision>& sumo);
  // Adds an event when the pair was not already colliding in the previous step.
  void note_collision(double time_s, Pair pair, const std::string& source, std::set<Pair>& now);

  FuelModelParams fuel_;
  double lane_width_m_;
  double start_time_s_ = 0.0;
  std::map<std::string, CavMetrics> cavs_;
  std::map<std::string, double> last_s_m_;
  std::set<Pair> colliding_sumo_, colliding_geometric_;
  std::vector<CollisionEvent> events_;
};

}  // namespace gnep::cosim
