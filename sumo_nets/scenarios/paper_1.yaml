# Sub-scenario 1 of the paper's Table I: speed preferences (17, 14, 11, 8) m/s of
# CAVs 1-4 (CAV 1 is the ego, rearmost). Fields: see README.md in this folder;
# every field left out takes the default given there.
name: paper_1
description: "Table I sub-scenario 1: four CAVs 15 m apart at rest, impeding vehicle at 200 m, max 5 m/s"
net_file: ../two_lane/two_lane.net.xml
additional_files: [../two_lane/vtypes.add.xml]
speed_preferences_mps: [17, 14, 11, 8]
cav_spacing_m: 15
cav_start_speed_mps: 0
travel_distance_m: 600
impeding_vehicle:
  start_m: 200
  max_speed_mps: 5
