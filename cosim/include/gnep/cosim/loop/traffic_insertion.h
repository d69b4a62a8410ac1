#pragma once
// How the scenario's own vehicles (CAVs, impeding vehicle, the humans of an
// insertion pattern) enter a road that already carries background traffic:
// the flows run for the warm-up time, then the stretch of road where the
// scenario puts its vehicles is cleared of the flows' vehicles (SUMO would
// not insert into an occupied place, and a vehicle put there by force would
// collide), and every remaining flow vehicle is tracked.
#include <string>

#include "gnep/cosim/loop/scenario.h"
#include "gnep/cosim/sumo/sumo_connection.h"
#include "gnep/cosim/sumo/traffic_snapshot.h"

namespace gnep::cosim {

// Steps SUMO until scenario.traffic.warmup_s of simulated time have passed.
void warm_up_traffic(SumoConnection& sumo, const Scenario& scenario);

// A stretch of road-frame s, on every lane.
struct RoadStretch {
  double from_s_m = 0.0;
  double to_s_m = 0.0;
};

// Removes every vehicle whose body overlaps the stretch (s of the road frame
// whose origin is at SUMO lane position road_origin_m). Returns how many.
int clear_stretch(SumoConnection& sumo, double road_origin_m, RoadStretch stretch);

// Tracks, as background traffic, every vehicle in the net nobody tracks yet.
void track_present_traffic(SumoConnection& sumo, TrafficReader& reader);

}  // namespace gnep::cosim
