# Issue 15's mixed-traffic scenario: 16 CAVs among human drivers. Flows of
# 600 veh/h on each lane (1200 veh/h over the two lanes) run for the warm-up;
# then 32 vehicles enter in slots alternating between the lanes, 15 m apart
# along the road, half of them CAVs (which slots, and each CAV's desired speed,
# drawn from the run's seed). Fields: see README.md in this folder.
name: mixed_16
description: "16 CAVs at 50 % penetration in 1200 veh/h of Krauss/LC2013 traffic, no impeding vehicle"
net_file: ../two_lane/two_lane.net.xml
additional_files: [../two_lane/vtypes.add.xml]
travel_distance_m: 600
impeding_vehicle: {enabled: false}
max_time_s: 300
traffic:
  warmup_s: 150
  flows:
    - {lane: 0, vehicles_per_hour: 600}
    - {lane: 1, vehicles_per_hour: 600}
  mixed_insertion:
    cavs: 16
    cav_penetration: 0.5
