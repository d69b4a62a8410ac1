#pragma once
// Puts a scenario's vehicles into SUMO: the CAVs in a column on their start
// lane (CAV 1, the ego, rearmost at s = 0) and the impeding vehicle ahead,
// then hands the CAVs to the controller or to SUMO's own models.
#include "gnep/cosim/loop/controller.h"
#include "gnep/cosim/loop/scenario.h"
#include "gnep/cosim/sumo/road_frame.h"
#include "gnep/cosim/sumo/sumo_connection.h"
#include "gnep/cosim/sumo/traffic_snapshot.h"

namespace gnep::cosim {

// Checks what the scenario names against the loaded files before anything
// is spawned: road_edge an edge of the net, cav_type and impeding_vehicle.type
// vehicle types, start speeds within the types' maxSpeed and the lanes' speed
// limits, cav_spacing_m at least the gap SUMO needs to insert the column.
// Throws core::InputError naming the scenario file and the field.
void check_against_net(const Scenario& scenario, SumoConnection& sumo);

// Checks the scenario against the loaded net; throws core::InputError naming the
// scenario file and field when a vehicle would start or end off the road.
void check_fits_road(const Scenario& scenario, const RoadFrame& road, double cav_length_m);

// Adds every vehicle, steps SUMO once so they depart, subscribes to them and
// configures who drives the CAVs. Returns what the controller needs to know.
ControlSetup spawn_scenario(SumoConnection& sumo, const RoadFrame& road, const Scenario& scenario,
                            bool controller_takes_over, unsigned long long seed, TrafficReader& reader);

}  // namespace gnep::cosim
